// The CPU halves of the temporal route (lesson 08): the lattice order, the reset causes, the config.
import { describe, it, expect } from 'vitest';
import { PerspectiveCamera } from 'three/webgpu';
import { latticeOffset, latticeSize, BAYER, subpixelOffset, subpixelPeriod } from '../examples/webgpu-weather-volume-clouds/temporal/jitter.js';
import { resetCause } from '../examples/webgpu-weather-volume-clouds/temporal/resetCauses.js';
import { validateCloudParams, TEMPORAL_DEFAULTS, NODE_DEFAULTS } from '../examples/webgpu-weather-volume-clouds/config/index.js';
import { clouds, structureKey } from '../examples/webgpu-weather-volume-clouds/CloudsNode.js';

describe('lattice order', () => {
  for (const s of [2, 4]) {
    it(`visits every pixel of a ${s}×${s} block once every ${s * s} frames`, () => {
      const seen = new Set();
      for (let k = 0; k < s * s; k++) seen.add(latticeOffset(k, s).join());
      expect(seen.size).toBe(s * s);
      expect(latticeOffset(s * s + 3, s)).toEqual(latticeOffset(3, s));
      expect(BAYER[s].flat().sort((a, b) => a - b)).toEqual([...Array(s * s).keys()]);
    });
  }
  it('consecutive frames land apart in the block (Bayer order), and the lattice covers the image', () => {
    for (let k = 0; k < 15; k++) { const a = latticeOffset(k, 4), b = latticeOffset(k + 1, 4); expect(Math.hypot(a[0] - b[0], a[1] - b[1])).toBeGreaterThanOrEqual(Math.SQRT2 - 1e-9); }
    expect(latticeSize(1920, 1080, 4)).toEqual([480, 270]);
    expect(latticeSize(321, 181, 4)).toEqual([81, 46]);
    expect(() => latticeOffset(0, 3)).toThrow(/scale/);
  });
});

describe('sub-pixel ray positions (temporal.pixelJitter)', () => {
  it('auto jitters the sparse route only, once per visit of a pixel', () => {
    expect(subpixelPeriod({ route: 'sparse', scale: 4, pixelJitter: 'auto' })).toBe(16);
    expect(subpixelPeriod({ route: 'sparse', scale: 2, pixelJitter: 'auto' })).toBe(4);
    expect(subpixelPeriod({ route: 'full', pixelJitter: 'auto' })).toBeNull();
    expect(subpixelPeriod({ route: 'reduced', scale: 4, pixelJitter: 'auto' })).toBeNull();
    expect(subpixelPeriod({ route: 'full', pixelJitter: 'stratified' })).toBe(1);
    expect(subpixelPeriod({ route: 'sparse', scale: 4, pixelJitter: 'centre' })).toBeNull();
    expect(subpixelPeriod(undefined)).toBeNull();
    // One pixel keeps its position for its block's s² frames, then moves.
    expect(subpixelOffset(3, 16)).toEqual(subpixelOffset(15, 16));
    expect(subpixelOffset(16, 16)).not.toEqual(subpixelOffset(15, 16));
    expect(subpixelOffset(0, 1)).toEqual([0.125, 0.125]);
  });
  it("every 16 visits of a pixel are the 4×4 stratified rule: one in each cell, mean at the centre", () => {
    const cells = new Set(); let mx = 0, my = 0;
    for (let m = 0; m < 16; m++) {
      const [x, y] = subpixelOffset(m * 16, 16);
      expect(x).toBeGreaterThanOrEqual(0); expect(x).toBeLessThan(1); expect(y).toBeGreaterThanOrEqual(0); expect(y).toBeLessThan(1);
      cells.add(`${Math.floor(x * 4)},${Math.floor(y * 4)}`); mx += x / 16; my += y / 16;
    }
    expect(cells.size).toBe(16);
    expect(mx).toBeCloseTo(0.5, 12); expect(my).toBeCloseTo(0.5, 12);
    // Consecutive visits land apart (Bayer order): the first two are ≥ √2 cells = 0.35 px apart.
    const [a, b] = [subpixelOffset(0, 16), subpixelOffset(16, 16)];
    expect(Math.hypot(a[0] - b[0], a[1] - b[1])).toBeGreaterThan(0.35);
  });
  it('is a validated temporal field: auto by default, a wrong value named', () => {
    expect(TEMPORAL_DEFAULTS.pixelJitter).toBe('auto');
    const bad = validateCloudParams({ temporal: { route: 'sparse', pixelJitter: 'halton' } });
    expect(bad.ok).toBe(false);
    expect(bad.errors.map((e) => e.path).join()).toMatch(/temporal\.pixelJitter/);
  });
});

describe('history reset causes', () => {
  const t = TEMPORAL_DEFAULTS;
  const base = { eye: [0, 500, 0], forward: [1, 0, 0], sun: [0, 1, 0], time: 0, coverage: 1, width: 64, height: 32, structure: 's', weather: 0 };
  const rot = (deg) => [Math.cos(deg * Math.PI / 180), 0, Math.sin(deg * Math.PI / 180)];
  it('ordinary motion is not a reset; each named cause is', () => {
    expect(resetCause(null, base, t)).toBe('first-frame');
    expect(resetCause(base, { ...base, eye: [50, 500, 0], forward: rot(2), time: 1 / 60 }, t)).toBe(null);
    expect(resetCause(base, { ...base, width: 65 }, t)).toBe('resize');
    expect(resetCause(base, { ...base, structure: 'x' }, t)).toBe('tier-change');
    expect(resetCause(base, { ...base, eye: [501, 500, 0] }, t)).toBe('teleport');
    expect(resetCause(base, { ...base, forward: rot(31) }, t)).toBe('camera-cut');
    expect(resetCause(base, { ...base, sun: [Math.sin(0.1), Math.cos(0.1), 0] }, t)).toBe('sun-jump');
    expect(resetCause({ ...base, irradiance: [3, 3, 3] }, { ...base, irradiance: [3, 3, 2] }, t)).toBe('sun-jump');   // a step of the light
    expect(resetCause({ ...base, irradiance: [3, 3, 3] }, { ...base, irradiance: [3, 3, 2.9] }, t)).toBe(null);     // a slow change blends
    expect(resetCause(base, { ...base, time: 11 }, t)).toBe('weather-jump');
    expect(resetCause(base, { ...base, coverage: 1.1 }, t)).toBe('weather-jump');
    expect(resetCause(base, { ...base, weather: 1 }, t)).toBe('weather-jump');
  });
});

describe('temporal params', () => {
  it('clouds() defaults to route "auto" at ¼ (sparse for a slab sky, lesson 10); reference quality keeps full and refuses the others', () => {
    expect(validateCloudParams({}).normalized.temporal).toMatchObject({ route: 'auto', scale: 4 });
    expect(validateCloudParams({ quality: 'reference' }).normalized.temporal.route).toBe('full');
    const bad = validateCloudParams({ quality: 'reference', temporal: { route: 'sparse' } });
    expect(bad.ok).toBe(false);
    expect(bad.errors[0]).toMatchObject({ path: 'temporal.route', code: 'approximation-in-reference' });
  });
  it('bad temporal fields are errors naming the field', () => {
    for (const [t, path] of [[{ route: 'half' }, 'temporal.route'], [{ scale: 3 }, 'temporal.scale'], [{ responseTime: 0 }, 'temporal.responseTime'], [{ clipGamma: -1 }, 'temporal.clipGamma'], [{ upsample: 'nearest' }, 'temporal.upsample'], [{ historyFilter: 'bilinear' }, 'temporal.historyFilter'], [{ clipPixels: 'none' }, 'temporal.clipPixels'], [{ bogus: 1 }, 'temporal.bogus']]) {
      const r = validateCloudParams({ temporal: t });
      expect(r.ok, JSON.stringify(t)).toBe(false);
      expect(r.errors.map((e) => e.path)).toContain(path);
    }
  });
  it('route, block size and variants are compiled in; tolerances and thresholds are not', () => {
    const p = validateCloudParams({}).normalized, key = structureKey(p);
    expect(structureKey({ ...p, temporal: { ...p.temporal, responseTime: 9, clipGamma: 3, depthTolerance: 0.3, teleportDistance: 1 } })).toBe(key);
    for (const change of [{ route: 'reduced' }, { scale: 2 }, { upsample: 'bilinear' }, { reprojection: false }, { historyFilter: 'lanczos3' }, { clipPixels: 'all' }]) expect(structureKey({ ...p, temporal: { ...p.temporal, ...change } })).not.toBe(key);
  });
  it('a route change rebuilds once; tunables are uniforms; resetHistory names its cause', () => {
    const sky = clouds(null, new PerspectiveCamera(60, 2, 1, 1e5), {});
    sky.setSize(64, 32);
    expect(sky.history.uniforms.lattice.value.toArray()).toEqual([16, 8]);
    sky.setParams({ temporal: { route: 'sparse', scale: 4, clipGamma: 2 } });
    expect(sky.info.builds).toBe(1);
    expect(sky.history.uniforms.clipGamma.value).toBe(2);
    sky.setParams({ temporal: { route: 'sparse', scale: 2 } });
    expect(sky.info.builds).toBe(2);
    expect(sky.history.uniforms.lattice.value.toArray()).toEqual([32, 16]);
    expect([sky.radianceTarget.image.width, sky.radianceTarget.image.height]).toEqual([32, 16]);
    sky.setParams({ temporal: { route: 'full' } });
    expect(sky.history).toBe(null);
    expect(sky.outputTarget).toBe(sky.radianceTarget);
    expect([sky.radianceTarget.image.width, sky.radianceTarget.image.height]).toEqual([64, 32]);
    sky.dispose();
  });
});

describe('per-layer motion in the reprojection (temporal.layerMotion)', () => {
  const layered = (temporal = {}) => ({ temporal: { route: 'sparse', scale: 4, ...temporal }, medium: { density: { ...structuredClone(NODE_DEFAULTS.medium.density), advection: [20, 0, 0],
    layers: [{ preset: 'cumulus', base: 800, top: 1600, motion: { weather: [30, -10] } }, { preset: 'stratocumulus', channel: 'g', base: 2600, top: 2900 }] } } });
  it("each layer's band and its drift relative to the air over the clock step, on the shell's horizontal axes", () => {
    const sky = clouds(null, new PerspectiveCamera(60, 2, 1, 1e5), layered());
    const h = sky.history, u = h.uniforms;
    h._setLayerShifts(0.5);
    expect(u.layerBand[0].value.toArray()).toEqual([800, 1600]);
    expect(u.layerShift[0].value.toArray()).toEqual([-15, 0, 5]);        // slab up y: map u → x, map v → z
    expect(u.layerBand[1].value.toArray()).toEqual([2600, 2900]);
    expect(u.layerShift[1].value.toArray()).toEqual([0, 0, 0]);
    expect(u.layerBand[2].value.toArray()).toEqual([0, -1]);             // no third layer: an empty band
    sky.dispose();
  });
  it('layerMotion false keeps the common advection only (the wrong variant); it is a uniform, not a rebuild', () => {
    const sky = clouds(null, new PerspectiveCamera(60, 2, 1, 1e5), layered());
    sky.setParams({ ...layered({ layerMotion: false }) });
    expect(sky.info.builds).toBe(1);
    sky.history._setLayerShifts(0.5);
    expect(sky.history.uniforms.layerShift[0].value.toArray()).toEqual([0, 0, 0]);
    expect(validateCloudParams({ temporal: { layerMotion: 'yes' } }).errors.map((e) => e.path)).toContain('temporal.layerMotion');
    sky.dispose();
  });
});

describe('the resolve kernel takes only normalized compiled-in choices', async () => {
  const { buildResolveKernel } = await import('../examples/webgpu-weather-volume-clouds/temporal/resolveKernel.js');
  const t = validateCloudParams({ temporal: { route: 'sparse' } }).normalized.temporal;
  it('the shipped clip is on the pixels marched this frame', () => expect(TEMPORAL_DEFAULTS.clipPixels).toBe('fresh'));
  for (const [k, bad] of [['clipPixels', undefined], ['clipPixels', 'some'], ['historyFilter', undefined], ['historyFilter', 'bilinear']]) {
    it(`temporal.${k} = ${bad} is refused with the field named`, () => {
      expect(() => buildResolveKernel({ state: { uniforms: {} }, temporal: { ...t, [k]: bad }, u: {}, textures: {}, depthTexture: null })).toThrow(`temporal.${k}`);
    });
  }
});
