import { describe, it, expect } from 'vitest';
import { MULTIPLE_SCATTERING_FIT, SKY_LIGHT_FIT, COLUMN_STEPS } from '../examples/webgpu-weather-volume-clouds/config/presets.js';
import {
  validateCloudConfig,
  QUALITY_PRESETS,
  CLOUD_CONFIG_DEFAULTS,
  canonicalJSON,
  resolveRelativePath,
} from '../examples/webgpu-weather-volume-clouds/config/index.js';

/** A valid baseline config (fresh copy each call). */
function baseline() {
  return {
    camera: { position: [0, -2000, 500], target: [0, 0, 1000], up: [0, 0, 2], fovXDeg: 40, width: 64, height: 32, near: 0.1, far: 1e6 },
    sun: { directionToSun: [0, 3, 4], irradiance: 3 },
    medium: {
      density: { kind: 'box', value: 1, boundsMin: [-500, -500, 500], boundsMax: [500, 500, 1500] },
      betaS: 0.005,
      betaA: 0.001,
      phase: { kind: 'hg', g: 0.8 },
    },
  };
}

/** Normalized march of the reference preset (every field is always present). */
const REFERENCE_MARCH = {
  primarySteps: 128,
  lightSteps: 32,
  subpixel: 4,
  offset: 'fixed',
  lightOffset: 'fixed',
  frameIndex: 0,
  adaptive: false,
  maxStepStretch: 4,
  emptyDensity: 1e-3,
  earlyExit: false,
  radianceBudget: 1e-4,
  thickSteps: 'split',
  maxStepOpticalDepth: 0.1,
  maxSubsteps: 32,
  emptySpaceSkipping: 'altitudeIntervals',
  maxLightDistance: 20000,
  maxDistance: 1e6, // the baseline camera's far plane
  macrocells: { texelsPerCell: 1, altitudeSlices: 8, windowTexels: 2 },
};

/** @param {any} r @param {string} path @param {string} code */
function expectError(r, path, code) {
  expect(r.ok).toBe(false);
  expect(r.normalized).toBeNull();
  const hit = r.errors.find((e) => e.path === path && e.code === code);
  expect(hit, `expected ${path}/${code}, got ${JSON.stringify(r.errors)}`).toBeTruthy();
  expect(hit.message.startsWith(path)).toBe(true);
}

describe('validateCloudConfig: baseline', () => {
  it('passes and normalizes', () => {
    const r = validateCloudConfig(baseline());
    expect(r.errors).toEqual([]);
    expect(r.warnings).toEqual([]);
    expect(r.ok).toBe(true);
    const n = r.normalized;
    expect(Object.keys(n)).toEqual(['camera', 'sun', 'sky', 'medium', 'lighting', 'shadow', 'quality', 'march', 'temporal', 'output', 'background', 'debug']);
    expect(n.camera.up).toEqual([0, 0, 1]);
    expect(n.camera.fovXDeg).toBe(40);
    const expectedY = (2 * Math.atan(Math.tan((20 * Math.PI) / 180) * 0.5) * 180) / Math.PI;
    expect(n.camera.fovYDeg).toBeCloseTo(expectedY, 12);
    expect(n.sun.directionToSun[0]).toBe(0);
    expect(n.sun.directionToSun[1]).toBeCloseTo(0.6, 15);
    expect(n.sun.directionToSun[2]).toBeCloseTo(0.8, 15);
    expect(n.sun.irradiance).toEqual([3, 3, 3]);
    expect(n.medium.betaS).toEqual([0.005, 0.005, 0.005]);
    expect(n.medium.betaA).toEqual([0.001, 0.001, 0.001]);
    expect(n.medium.phase).toEqual({ kind: 'hg', g: 0.8 });
    expect(n.quality).toBe('reference');
    expect(n.march).toEqual(REFERENCE_MARCH);
    expect(n.lighting).toEqual({
      columnSteps: COLUMN_STEPS,
      multipleScattering: { enabled: false, ...MULTIPLE_SCATTERING_FIT },
      powder: { enabled: false, strength: 1 },
      skyLight: { enabled: false, ...SKY_LIGHT_FIT },
    });
    expect(n.sky).toEqual({ radiance: [0, 0, 0], groundAlbedo: 0 });
    expect(n.output).toEqual({ toneMapping: 'agx', exposure: 1 });
    expect(n.background).toEqual([0, 0, 0]);
  });

  it('derives fovX from fovY', () => {
    const c = baseline();
    delete c.camera.fovXDeg;
    c.camera.fovYDeg = 30;
    const r = validateCloudConfig(c);
    expect(r.ok).toBe(true);
    const tx = Math.tan((r.normalized.camera.fovXDeg * Math.PI) / 360);
    const ty = Math.tan((30 * Math.PI) / 360);
    expect(ty).toBeCloseTo((tx * 32) / 64, 14);
  });

  it('is idempotent and warning-free on its own output', () => {
    const r1 = validateCloudConfig(baseline());
    const r2 = validateCloudConfig(r1.normalized);
    expect(r2.ok).toBe(true);
    expect(r2.warnings).toEqual([]);
    expect(r2.normalized).toEqual(r1.normalized);
    expect(canonicalJSON(r2.normalized)).toBe(canonicalJSON(r1.normalized));
  });

  it('accepts consistent fovX + fovY', () => {
    const n = validateCloudConfig(baseline()).normalized;
    const c = baseline();
    c.camera.fovYDeg = n.camera.fovYDeg * (1 + 1e-12);
    expect(validateCloudConfig(c).ok).toBe(true);
  });

  it('normalizes isotropic, dual lobe, grid with baseDir, march and output overrides', () => {
    const c = baseline();
    c.medium.phase = { kind: 'isotropic' };
    expect(validateCloudConfig(c).normalized.medium.phase).toEqual({ kind: 'hg', g: 0 });
    c.medium.phase = { kind: 'dualLobe', g1: 0.8, g2: -0.3, w1: 0.7, w2: 0.3 };
    expect(validateCloudConfig(c).normalized.medium.phase).toEqual({ kind: 'dualLobe', g1: 0.8, g2: -0.3, w1: 0.7, w2: 0.3 });
    delete c.medium.phase;
    expect(validateCloudConfig(c).normalized.medium.phase).toEqual({ kind: 'hg', g: 0 });
    c.medium.density = { kind: 'grid', file: './sub/../blob.f32', dims: [32, 32, 16], boundsMin: [0, 0, 0], boundsMax: [1, 1, 1] };
    expect(validateCloudConfig(c).normalized.medium.density.file).toBe('./sub/../blob.f32');
    const g = validateCloudConfig(c, { baseDir: '/repo/validation/fixtures/' }).normalized.medium.density;
    expect(g).toEqual({ kind: 'grid', file: '/repo/validation/fixtures/blob.f32', dims: [32, 32, 16], boundsMin: [0, 0, 0], boundsMax: [1, 1, 1] });
    c.medium.density.file = '/abs/x.f32';
    expect(validateCloudConfig(c, { baseDir: '/repo' }).normalized.medium.density.file).toBe('/abs/x.f32');
    c.march = { primarySteps: 256 };
    c.output = { toneMapping: 'none' };
    c.background = 0.5;
    const n = validateCloudConfig(c).normalized;
    expect(n.march).toEqual({ ...REFERENCE_MARCH, primarySteps: 256 });
    expect(n.output).toEqual({ toneMapping: 'none', exposure: 1 });
    expect(n.background).toEqual([0.5, 0.5, 0.5]);
  });

  it('resolveRelativePath collapses segments', () => {
    expect(resolveRelativePath('/a/b', '../c/./d.f32')).toBe('/a/c/d.f32');
    expect(resolveRelativePath('/a', '../../x')).toBe('/x');
    expect(resolveRelativePath('rel/dir', '../../../x')).toBe('../x');
  });

  it('exports presets and defaults', () => {
    const { frameIndex, macrocells, maxDistance, lightOffset, ...presetMarch } = REFERENCE_MARCH;
    expect(lightOffset).toBe('fixed');   // follows offset (the preset sets none)
    expect(macrocells).toEqual({ texelsPerCell: 1, altitudeSlices: 8, windowTexels: 2 });
    expect(maxDistance).toBe(1e6);
    expect(frameIndex).toBe(0);
    expect(QUALITY_PRESETS.reference).toEqual({
      ...presetMarch,
      lighting: {
        columnSteps: COLUMN_STEPS, multipleScattering: { enabled: false, ...MULTIPLE_SCATTERING_FIT }, powder: { enabled: false, strength: 1 }, skyLight: { enabled: false, ...SKY_LIGHT_FIT },
      },
    });
    const fitted = { ...QUALITY_PRESETS.reference.lighting, multipleScattering: { ...MULTIPLE_SCATTERING_FIT, enabled: true }, skyLight: { ...SKY_LIGHT_FIT, enabled: true } };
    expect(QUALITY_PRESETS.high).toEqual({
      ...QUALITY_PRESETS.reference,
      subpixel: 1,
      primarySteps: 96,
      lightSteps: 6,
      offset: 'blueNoise',
      adaptive: true,
      earlyExit: true,
      maxStepOpticalDepth: 0.2,
      maxSubsteps: 4,
      lighting: { ...fitted, columnSteps: 4 }, // lesson 10: three column samples left the thick view at 2.7 %
    });
    expect(QUALITY_PRESETS.default).toEqual({
      ...QUALITY_PRESETS.reference,
      subpixel: 1,
      primarySteps: 64,
      lightSteps: 4,
      offset: 'blueNoise',
      lightOffset: 'fixed', // the frame bench measured it with midpoint light samples
      adaptive: true,
      earlyExit: true,
      maxStepOpticalDepth: 0.25,
      maxSubsteps: 4,
      lighting: fitted, // three column samples per band, as high (lesson 10)
    });
    expect(Object.isFrozen(QUALITY_PRESETS.high)).toBe(true);
    expect(CLOUD_CONFIG_DEFAULTS.quality).toBe('reference');
    expect(Object.isFrozen(QUALITY_PRESETS.reference)).toBe(true);
  });

  it('vacuum is a warning, not an error', () => {
    const c = baseline();
    c.medium.betaS = 0;
    c.medium.betaA = [0, 0, 0];
    const r = validateCloudConfig(c);
    expect(r.ok).toBe(true);
    expect(r.warnings.map((w) => w.code)).toEqual(['vacuum']);
  });

  it('canonicalJSON sorts keys', () => {
    expect(canonicalJSON({ b: 1, a: [{ d: 2, c: undefined }, null] })).toBe('{"a":[{"d":2},null],"b":1}');
  });
});

describe('validateCloudConfig: bad inputs give exact path + code', () => {
  /** @type {[string, (c: any) => void, string, string][]} */
  const cases = [
    ['NaN betaS', (c) => (c.medium.betaS = NaN), 'medium.betaS', 'not-finite'],
    ['chromatic extinction', (c) => (c.medium.betaA = [0, 0, 0.001]), 'medium.betaA', 'chromatic-extinction'],
    ['NaN betaS channel', (c) => (c.medium.betaS = [0.1, NaN, 0.1]), 'medium.betaS[1]', 'not-finite'],
    ['negative betaA', (c) => (c.medium.betaA = [0, -0.001, 0]), 'medium.betaA[1]', 'negative'],
    ['negative betaA scalar', (c) => (c.medium.betaA = -1), 'medium.betaA', 'negative'],
    ['betaS wrong length', (c) => (c.medium.betaS = [1, 2]), 'medium.betaS', 'bad-length'],
    ['boundsMax[2] == boundsMin[2]', (c) => (c.medium.density.boundsMax[2] = 500), 'medium.density.boundsMax[2]', 'bad-order'],
    ['boundsMax[0] < boundsMin[0]', (c) => (c.medium.density.boundsMax[0] = -600), 'medium.density.boundsMax[0]', 'bad-order'],
    ['zero-length directionToSun', (c) => (c.sun.directionToSun = [0, 0, 0]), 'sun.directionToSun', 'zero-length'],
    ['width 64.5', (c) => (c.camera.width = 64.5), 'camera.width', 'not-positive-integer'],
    ['width 5000', (c) => (c.camera.width = 5000), 'camera.width', 'out-of-range'],
    ['height string', (c) => (c.camera.height = '64'), 'camera.height', 'not-number'],
    ['dual-lobe weights 0.7 + 0.4', (c) => (c.medium.phase = { kind: 'dualLobe', g1: 0.8, g2: -0.3, w1: 0.7, w2: 0.4 }), 'medium.phase.w1', 'weights-sum'],
    ['dual-lobe g2 forward', (c) => (c.medium.phase = { kind: 'dualLobe', g1: 0.8, g2: 0.3, w1: 0.7, w2: 0.3 }), 'medium.phase.g2', 'out-of-range'],
    ['hg g = 1', (c) => (c.medium.phase = { kind: 'hg', g: 1 }), 'medium.phase.g', 'out-of-range'],
    ['phase kind', (c) => (c.medium.phase = { kind: 'mie' }), 'medium.phase.kind', 'bad-enum'],
    ['fovX and fovY inconsistent', (c) => (c.camera.fovYDeg = 40), 'camera.fovYDeg', 'conflict'],
    ['no fov', (c) => delete c.camera.fovXDeg, 'camera.fovXDeg', 'required'],
    ['fov 180', (c) => (c.camera.fovXDeg = 180), 'camera.fovXDeg', 'out-of-range'],
    ['far == near', (c) => (c.camera.far = 0.1), 'camera.far', 'bad-order'],
    ['far < near', (c) => (c.camera.far = 0.01), 'camera.far', 'bad-order'],
    ['near 0', (c) => (c.camera.near = 0), 'camera.near', 'not-positive'],
    ['subpixel 2 with reference', (c) => (c.march = { subpixel: 2 }), 'march.subpixel', 'out-of-range'],
    ['lightSteps 0', (c) => (c.march = { lightSteps: 0 }), 'march.lightSteps', 'not-positive-integer'],
    ['target == position', (c) => (c.camera.target = [0, -2000, 500]), 'camera.target', 'zero-length'],
    ['up parallel', (c) => (c.camera.up = [0, 2000, 500]), 'camera.up', 'parallel'],
    ['up zero', (c) => (c.camera.up = [0, 0, 0]), 'camera.up', 'zero-length'],
    ['position length 2', (c) => (c.camera.position = [0, 0]), 'camera.position', 'bad-length'],
    ['camera missing', (c) => delete c.camera, 'camera', 'required'],
    ['density kind', (c) => (c.medium.density.kind = 'noise'), 'medium.density.kind', 'bad-enum'],
    ['grid dims', (c) => (c.medium.density = { kind: 'grid', file: 'a.f32', dims: [32, 0, 2000], boundsMin: [0, 0, 0], boundsMax: [1, 1, 1] }), 'medium.density.dims[1]', 'not-positive-integer'],
    ['grid dims too big', (c) => (c.medium.density = { kind: 'grid', file: 'a.f32', dims: [32, 1, 2000], boundsMin: [0, 0, 0], boundsMax: [1, 1, 1] }), 'medium.density.dims[2]', 'out-of-range'],
    ['grid file empty', (c) => (c.medium.density = { kind: 'grid', file: '', dims: [1, 1, 1], boundsMin: [0, 0, 0], boundsMax: [1, 1, 1] }), 'medium.density.file', 'empty'],
    ['quality enum', (c) => (c.quality = 'extreme'), 'quality', 'bad-enum'],
    ['toneMapping enum', (c) => (c.output = { toneMapping: 'reinhard' }), 'output.toneMapping', 'bad-enum'],
    ['exposure 0', (c) => (c.output = { exposure: 0 }), 'output.exposure', 'not-positive'],
    ['background negative', (c) => (c.background = [0, -1, 0]), 'background[1]', 'negative'],
    ['irradiance Infinity', (c) => (c.sun.irradiance = [1, 1, Infinity]), 'sun.irradiance[2]', 'not-finite'],
  ];
  for (const [name, mutate, path, code] of cases) {
    it(name, () => {
      const c = baseline();
      mutate(c);
      expectError(validateCloudConfig(c), path, code);
    });
  }

  it('top-of-layer message names the base', () => {
    const c = baseline();
    c.medium.density.boundsMax[2] = 400;
    const e = validateCloudConfig(c).errors.find((x) => x.path === 'medium.density.boundsMax[2]');
    expect(e.message).toMatch(/^medium\.density\.boundsMax\[2\]: top must be above base \(boundsMin\[2\]/);
  });

  it('width message reads as a sentence', () => {
    const c = baseline();
    c.camera.width = 64.5;
    expect(validateCloudConfig(c).errors[0].message).toMatch(/^camera\.width: must be a positive integer/);
  });

  it('march.maxSubsteps below 2 is refused by name (a substep takes its sun slope from its neighbours)', () => {
    for (const n of [1, 0]) {
      const c = baseline();
      c.march = { ...(c.march ?? {}), maxSubsteps: n };
      const r = validateCloudConfig(c);
      expect(r.ok).toBe(false);
      expect(r.errors.map((e) => e.path)).toContain('march.maxSubsteps');
    }
    const c = baseline();
    c.march = { ...(c.march ?? {}), maxSubsteps: 2 };
    expect(validateCloudConfig(c).ok).toBe(true);
  });

  it('collects all errors, not just the first', () => {
    const c = baseline();
    c.camera.width = 64.5;
    c.medium.betaS = NaN;
    c.sun.directionToSun = [0, 0, 0];
    c.camera.far = 0.01;
    const r = validateCloudConfig(c);
    expect(r.errors.map((e) => e.path).sort()).toEqual(['camera.far', 'camera.width', 'medium.betaS', 'sun.directionToSun']);
  });

  it('unknown keys are errors with their path and a did-you-mean', () => {
    const c = baseline();
    c.camera.zoom = 2;
    c.shadows = { mode: 'map' };
    c.medium.phase.g2 = 0.1;
    const r = validateCloudConfig(c);
    expect(r.ok).toBe(false);
    expect(r.errors.map((w) => [w.path, w.code])).toEqual([
      ['shadows', 'unknown-key'],
      ['camera.zoom', 'unknown-key'],
      ['medium.phase.g2', 'unknown-key'],
    ]);
    expect(r.errors[0].message).toMatch(/did you mean "shadow"\?/);
    expect(r.errors[2].message).toMatch(/did you mean "g"\?/);
    expect(r.errors[1].message).not.toMatch(/did you mean/);
  });

  it('never throws on junk roots', () => {
    const cyclic = baseline();
    cyclic.camera.self = cyclic;
    cyclic.self = cyclic;
    for (const v of [null, undefined, 0, 'x', [], [1, 2], cyclic, Object.create(null), { camera: [] }, { medium: { density: null } }]) {
      const r = validateCloudConfig(v);
      expect(Array.isArray(r.errors)).toBe(true);
      expect(Array.isArray(r.warnings)).toBe(true);
    }
    expect(validateCloudConfig(null).errors[0].code).toBe('not-object');
  });
});
