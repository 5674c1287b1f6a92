// CloudCapabilityError: the capability gate refuses anything but three's WebGPU backend with a typed
// error naming what is missing (the browser gate "stress" checks three's real WebGL2 fallback too).
import { describe, it, expect } from 'vitest';
import { assertWebGPUBackend, CloudCapabilityError, CloudDeviceLostError, watchDeviceLoss, deviceLostError } from '../examples/webgpu-weather-volume-clouds/capability.js';

const fake = (backend, features = ['float32-filterable']) => ({ backend, hasFeature: (f) => features.includes(f) });

describe('capability gate', () => {
  it('refuses the WebGL2 backend (isWebGPUBackend undefined) and a missing backend, naming the capability', () => {
    for (const r of [fake({ isWebGLBackend: true }), fake(null), fake(undefined)]) {
      let err = null;
      try { assertWebGPUBackend(r); } catch (e) { err = e; }
      expect(err).toBeInstanceOf(CloudCapabilityError);
      expect(err.capability).toBe('webgpu-backend');
      expect(err.name).toBe('CloudCapabilityError');
    }
  });
  it('refuses an adapter without float32-filterable and accepts one with it', () => {
    expect(() => assertWebGPUBackend(fake({ isWebGPUBackend: true }, []))).toThrow(/float32-filterable/);
    const ok = fake({ isWebGPUBackend: true });
    expect(assertWebGPUBackend(ok)).toBe(ok);
  });
});

describe('device loss', () => {
  it("three's onDeviceLost and the device's lost promise both become one CloudDeviceLostError", async () => {
    let resolveLost;
    const lost = new Promise((r) => { resolveLost = r; });
    const seen = [], appHandler = [];
    const r = { backend: { device: { lost } }, onDeviceLost: (info) => appHandler.push(info) };
    watchDeviceLoss(r, (e) => seen.push(e));
    watchDeviceLoss(r, (e) => seen.push(e));                    // watched once; a second caller's callback is added
    expect(deviceLostError(r)).toBe(null);
    r.onDeviceLost({ api: 'WebGPU', message: 'GPU reset', reason: 'unknown' });
    resolveLost({ reason: 'unknown', message: 'GPU reset' });
    await lost;
    const e = deviceLostError(r);
    expect(e).toBeInstanceOf(CloudDeviceLostError);
    expect(e.reason).toBe('unknown');
    expect(e.message).toMatch(/create new ones/);
    expect(seen.length).toBe(2);                                 // each caller told once, of the one loss
    expect(seen[0]).toBe(seen[1]);
    expect(appHandler.length).toBe(1);                           // the app's own handler still ran
  });
  it('a destroyed device (three ignores that reason) is recorded from the lost promise', async () => {
    const lost = Promise.resolve({ reason: 'destroyed', message: '' });
    const r = { backend: { device: { lost } } };
    watchDeviceLoss(r);
    await lost; await Promise.resolve();
    expect(deviceLostError(r)?.reason).toBe('destroyed');
  });
});
