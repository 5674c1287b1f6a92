import { describe, it, expect } from 'vitest';
import { readFileSync } from 'node:fs';
import { encodeRadianceExr } from '../validation/exr.js';
import { makeBundle, validateBundle, sha256 } from '../validation/bundle.js';
import { makeBlob } from '../validation/fixtures/make-blob.js';
import { loadConfigFile } from '../validation/fixtures.js';

// Reads the uncompressed EXR scanline block for image row y (EXR: y = 0 is the top row) and returns
// its R and A channels (channels are stored alphabetically: A, B, G, R).
function scanline(bytes, width, height, y) {
  const dv = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  let o = 8;                                         // magic + version
  while (bytes[o] !== 0) { while (bytes[o] !== 0) o++; o++; while (bytes[o] !== 0) o++; o++; o += 4 + dv.getInt32(o, true); }
  o++;                                               // end of header
  const block = Number(dv.getBigUint64(o + 8 * y, true));
  expect(dv.getInt32(block, true)).toBe(y);
  const data = block + 8, plane = width * 4;
  const ch = (k) => Array.from({ length: width }, (_, x) => dv.getFloat32(data + k * plane + 4 * x, true));
  return { A: ch(0), R: ch(3) };
}

describe('radiance.exr', () => {
  it('is float32 RGBA with rgb = L, a = 1 − T and row 0 at the top', async () => {
    const w = 3, h = 2, a = new Float32Array(w * h * 4);
    for (let y = 0; y < h; y++) for (let x = 0; x < w; x++) { const i = 4 * (y * w + x); a.set([x + 10 * y, 0, 0, 0.25 + 0.5 * y], i); }
    const bytes = await encodeRadianceExr(a, w, h);
    expect(scanline(bytes, w, h, 0)).toEqual({ R: [0, 1, 2], A: [0.75, 0.75, 0.75] });
    expect(scanline(bytes, w, h, 1)).toEqual({ R: [10, 11, 12], A: [0.25, 0.25, 0.25] });
  });
});

describe('evidence bundle v2', () => {
  const { id, config } = loadConfigFile('validation/fixtures/layer-below.json');
  const n = config.camera.width * config.camera.height;
  const render = { radiance: new Float32Array(4 * n).fill(0.5), counters: new Float32Array(n).fill(100), preview: new Float32Array(4 * n).fill(0.2) };
  const adapter = { vendor: 'test', architecture: 'test', device: '', description: '', features: ['timestamp-query'], revision: '185' };
  const gates = [{ id: 'g', metric: 'm', value: 0.001, threshold: 0.005, pass: true }];

  it('a complete bundle validates, with a class for every number', () => {
    const b = makeBundle({ fixtureId: id, config, adapter, render, gates });
    expect(validateBundle(b)).toEqual({ ok: true, errors: [] });
    expect(b.counters.densityFetchesPerPixel).toBe(100);
  });
  it('a missing field, a wrong revision, an unclassified number and a NaN are rejected', () => {
    const b = makeBundle({ fixtureId: id, config, adapter, render, gates });
    const noCounters = structuredClone(b); delete noCounters.counters;
    expect(validateBundle(noCounters).ok).toBe(false);
    const rev = structuredClone(b); rev.three.revision = '186';
    expect(validateBundle(rev).ok).toBe(false);
    const extra = structuredClone(b); extra.counters.mysteryNumber = 3; extra.numberClasses = { ...extra.numberClasses }; delete extra.numberClasses.counters;
    expect(validateBundle(extra).errors.some((e) => e.includes('counters.mysteryNumber'))).toBe(true);
    const nan = structuredClone(b); nan.gates[0].value = NaN;
    expect(validateBundle(nan).ok).toBe(false);
  });
  it('the fixture hash covers grid content, not the path', () => {
    const a = makeBundle({ fixtureId: id, config, adapter, render, gates });
    const c2 = structuredClone(config); c2.sun.irradiance = [1, 1, 1];
    expect(makeBundle({ fixtureId: id, config: c2, adapter, render, gates }).fixture.configSha256).not.toBe(a.fixture.configSha256);
  });
});

describe('shipped assets', () => {
  it('blob32.f32 is exactly what its generator makes, and the manifest hash matches', () => {
    const bytes = readFileSync(new URL('../validation/fixtures/blob32.f32', import.meta.url));
    expect(Buffer.compare(bytes, Buffer.from(makeBlob().buffer))).toBe(0);
    const manifest = JSON.parse(readFileSync(new URL('../examples/webgpu-weather-volume-clouds/assets.manifest.json', import.meta.url), 'utf8'));
    expect(manifest.assets[0].sha256).toBe(sha256(bytes));
  });
});
