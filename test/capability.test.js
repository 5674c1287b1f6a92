// CloudCapabilityError: the capability gate refuses anything but three's WebGPU backend with a typed
// error naming what is missing (the browser gate "stress" checks three's real WebGL2 fallback too).
import { describe, it, expect } from 'vitest';
import { assertWebGPUBackend, CloudCapabilityError } from '../examples/webgpu-weather-volume-clouds/capability.js';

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
