import { describe, it, expect } from 'vitest';
import { validateCloudConfig, canonicalJSON, QUALITY_PRESETS, PHASE_KINDS, DENSITY_KINDS } from '../examples/webgpu-weather-volume-clouds/config/index.js';
import { MULTIPLE_SCATTERING_FIT, SKY_LIGHT_FIT } from '../examples/webgpu-weather-volume-clouds/config/presets.js';

/** A valid two-layer slab weather config (fresh copy each call). Layers given out of altitude order. */
function weatherBaseline() {
  return {
    camera: { position: [0, -20000, 500], target: [0, 0, 2000], fovXDeg: 60, width: 64, height: 32, near: 0.1, far: 1e6 },
    sun: { directionToSun: [0, 3, 4], irradiance: 3 },
    medium: {
      density: {
        kind: 'weather',
        shell: { kind: 'slab', up: 'z' },
        weatherMap: { file: 'weather.f32', size: [64, 64], format: 'rgba32float', origin: [-16000, -16000], extent: [32000, 32000] },
        layers: [
          { channel: 'g', base: 5000, top: 8000, shapeScale: 6000, detailScale: 1200, cloudType: 0.1 },
          { channel: 'r', base: 1500, top: 2600, shapeScale: 4000, detailScale: 800, erosion: 0.6 },
        ],
        advection: [10, 0, 0],
        time: 0,
      },
      betaS: 0.02,
      betaA: 0,
      phase: { kind: 'hg', g: 0.6 },
    },
  };
}

/** A sphere-shell config: three layers, two of them touching. */
function sphereConfig() {
  const c = weatherBaseline();
  c.medium.density.shell = { kind: 'sphere', planetRadius: 6360000, planetCenter: [0, 0, -6360000] };
  c.medium.density.layers = [
    { channel: 'b', base: 2600, top: 4000, shapeScale: 3000, detailScale: 600 },
    { channel: 'r', base: 1500, top: 2600, shapeScale: 4000, detailScale: 800 },
    { channel: 'a', base: 7000, top: 9000, shapeScale: 8000, detailScale: 900, motion: { weather: [3, 4] } },
  ];
  return c;
}

/** @param {any} r @param {string} path @param {string} code */
function expectError(r, path, code) {
  expect(r.ok).toBe(false);
  expect(r.normalized).toBeNull();
  const hit = r.errors.find((e) => e.path === path && e.code === code);
  expect(hit, `expected ${path}/${code}, got ${JSON.stringify(r.errors)}`).toBeTruthy();
  expect(hit.message.startsWith(path)).toBe(true);
  return hit;
}

/** @param {any} r1 */
function expectIdempotent(r1) {
  const r2 = validateCloudConfig(r1.normalized);
  expect(r2.errors).toEqual([]);
  expect(r2.warnings).toEqual([]);
  expect(r2.normalized).toStrictEqual(r1.normalized);
  expect(canonicalJSON(r2.normalized)).toBe(canonicalJSON(r1.normalized));
}

const L = 'medium.density.layers';

describe('weather density: good configs', () => {
  it('exports the new kinds', () => {
    expect(DENSITY_KINDS).toContain('weather');
    expect(PHASE_KINDS).toContain('cornetteShanks');
  });

  it('normalizes a 2-layer slab config: sorted layers, defaults filled, bands', () => {
    const r = validateCloudConfig(weatherBaseline(), { baseDir: '/data/scene' });
    expect(r.errors).toEqual([]);
    expect(r.warnings).toEqual([]);
    expect(r.ok).toBe(true);
    const d = r.normalized.medium.density;
    expect(Object.keys(d)).toEqual(['kind', 'shell', 'weatherMap', 'layers', 'advection', 'time', 'coverageScale', 'noise', 'bands']);
    expect(d.shell).toEqual({ kind: 'slab', up: 'z' });
    expect(d.weatherMap).toEqual({ file: '/data/scene/weather.f32', size: [64, 64], format: 'rgba32float', origin: [-16000, -16000], extent: [32000, 32000] });
    expect(d.layers.map((l) => [l.index, l.channel, l.base, l.top])).toEqual([
      [1, 'r', 1500, 2600],
      [0, 'g', 5000, 8000],
    ]);
    expect(d.layers[0]).toEqual({
      index: 1,
      channel: 'r',
      base: 1500,
      top: 2600,
      profile: { rampUp: 0.15, rampDown: 0.35 },
      cloudType: 0.5,
      coverage: 1,
      precipitation: 0,
      anvilBias: 0,
      densityScale: 1,
      shapeScale: 4000,
      detailScale: 800,
      erosion: 0.6,
      motion: { weather: [0, 0], shape: [0, 0, 0], detail: [0, 0, 0], turbulence: [0, 0, 0] },
      turbulence: { amplitude: 0, scale: 500 },
    });
    expect(Object.keys(d.layers[1])).toEqual(Object.keys(d.layers[0]));
    expect(d.layers[1].erosion).toBe(0.5);
    expect(d.layers[1].cloudType).toBe(0.1);
    expect(d.advection).toEqual([10, 0, 0]);
    expect(d.time).toBe(0);
    expect(d.noise).toEqual({ shape: { size: 64, seed: 17, octaves: 3 }, detail: { size: 32, seed: 29, octaves: 3 } });
    expect(d.bands).toEqual([
      [1500, 2600],
      [5000, 8000],
    ]);
    expect(d).not.toHaveProperty('boundsMin');
    expectIdempotent(r);
  });

  it('fills shell, format, origin, advection, time and noise when omitted', () => {
    const c = weatherBaseline();
    const den = c.medium.density;
    delete den.shell;
    delete den.weatherMap.format;
    delete den.weatherMap.origin;
    delete den.advection;
    delete den.time;
    const r = validateCloudConfig(c);
    expect(r.errors).toEqual([]);
    const d = r.normalized.medium.density;
    expect(d.shell).toEqual({ kind: 'slab', up: 'z' });
    expect(d.weatherMap.format).toBe('rgba32float');
    expect(d.weatherMap.origin).toEqual([0, 0]);
    expect(d.weatherMap.file).toBe('weather.f32');
    expect(d.advection).toEqual([0, 0, 0]);
    expect(d.time).toBe(0);
    expectIdempotent(r);
  });

  it('accepts a Y-up slab regardless of camera.up', () => {
    const c = weatherBaseline();
    c.medium.density.shell = { kind: 'slab', up: 'y' };
    const r = validateCloudConfig(c);
    expect(r.ok).toBe(true);
    expect(r.normalized.medium.density.shell).toEqual({ kind: 'slab', up: 'y' });
  });

  it('normalizes a sphere config and merges touching layers into one band', () => {
    const r = validateCloudConfig(sphereConfig());
    expect(r.errors).toEqual([]);
    expect(r.warnings).toEqual([]);
    const d = r.normalized.medium.density;
    expect(d.shell).toEqual({ kind: 'sphere', planetRadius: 6360000, planetCenter: [0, 0, -6360000], up: 'z' });
    expect(d.layers.map((l) => [l.index, l.channel])).toEqual([
      [1, 'r'],
      [0, 'b'],
      [2, 'a'],
    ]);
    expect(d.layers[2].motion).toEqual({ weather: [3, 4], shape: [0, 0, 0], detail: [0, 0, 0], turbulence: [0, 0, 0] });
    expect(d.bands).toEqual([
      [1500, 4000],
      [7000, 9000],
    ]);
    expectIdempotent(r);
  });

  it('sphere planetCenter defaults to [0, 0, -planetRadius]', () => {
    const c = sphereConfig();
    c.medium.density.shell = { kind: 'sphere', planetRadius: 1e6 };
    expect(validateCloudConfig(c).normalized.medium.density.shell).toEqual({ kind: 'sphere', planetRadius: 1e6, planetCenter: [0, 0, -1e6], up: 'z' });
    // a Y-up planet puts its surface at the origin of a Y-up world and projects the map along y
    c.medium.density.shell = { kind: 'sphere', planetRadius: 1e6, up: 'y' };
    expect(validateCloudConfig(c).normalized.medium.density.shell).toEqual({ kind: 'sphere', planetRadius: 1e6, planetCenter: [0, -1e6, 0], up: 'y' });
  });

  it('merges layers that touch within 1e-9 m', () => {
    const c = weatherBaseline();
    c.medium.density.layers[0].base = 2600 + 5e-10;
    const d = validateCloudConfig(c).normalized.medium.density;
    expect(d.bands).toEqual([[1500, 8000]]);
  });

  it('ignores a stale bands value and recomputes it', () => {
    const c = weatherBaseline();
    c.medium.density.bands = [[0, 1]];
    const r = validateCloudConfig(c);
    expect(r.warnings).toEqual([]);
    expect(r.normalized.medium.density.bands).toEqual([
      [1500, 2600],
      [5000, 8000],
    ]);
  });

  it('keeps explicit layer indices (re-validation of normalized output)', () => {
    const n = validateCloudConfig(weatherBaseline()).normalized;
    const again = validateCloudConfig(n).normalized.medium.density.layers;
    expect(again.map((l) => l.index)).toEqual([1, 0]);
  });

  it('normalizes cornetteShanks, lighting and march in a non-reference tier', () => {
    const c = weatherBaseline();
    c.medium.phase = { kind: 'cornetteShanks', g: 0.8 };
    c.quality = 'high';
    c.lighting = { multipleScattering: { enabled: true, octaves: 4 }, powder: { enabled: true, strength: 0.7 } };
    c.march = { frameIndex: 7, maxStepStretch: 8, emptySpaceSkipping: 'none' };
    const r = validateCloudConfig(c);
    expect(r.errors).toEqual([]);
    const n = r.normalized;
    expect(Object.keys(n)).toEqual(['camera', 'sun', 'sky', 'medium', 'lighting', 'shadow', 'quality', 'march', 'temporal', 'output', 'background', 'debug']);
    expect(n.medium.phase).toEqual({ kind: 'cornetteShanks', g: 0.8 });
    expect(n.lighting).toEqual({
      columnSteps: QUALITY_PRESETS.high.lighting.columnSteps,
      multipleScattering: { ...MULTIPLE_SCATTERING_FIT, enabled: true, octaves: 4 },
      powder: { enabled: true, strength: 0.7 },
      skyLight: { ...SKY_LIGHT_FIT, enabled: true },
    });
    expect(n.sky).toEqual({ radiance: [0, 0, 0], groundAlbedo: 0 });
    expect(n.march).toEqual({
      primarySteps: 96,
      lightSteps: 6,
      subpixel: 1,
      offset: 'blueNoise',
      lightOffset: 'blueNoise',
      frameIndex: 7,
      adaptive: true,
      maxStepStretch: 8,
      emptyDensity: 1e-3,
      earlyExit: true,
      radianceBudget: 1e-4,
      thickSteps: 'split',
      maxStepOpticalDepth: 0.2,
      maxSubsteps: 4,
      emptySpaceSkipping: 'none',
      maxLightDistance: 20000,
      maxDistance: n.camera.far,
      macrocells: { texelsPerCell: 1, altitudeSlices: 8, windowTexels: 2 },
    });
    expectIdempotent(r);
  });

  it('default tier takes its march from the preset', () => {
    const c = weatherBaseline();
    c.quality = 'default';
    const m = validateCloudConfig(c).normalized.march;
    const { lighting, ...preset } = QUALITY_PRESETS.default;
    expect(lighting.multipleScattering.enabled).toBe(true);
    expect(validateCloudConfig(c).normalized.lighting).toEqual(lighting);   // the tier lights with its preset
    expect(m).toEqual({ ...preset, frameIndex: 0, maxDistance: c.camera.far, macrocells: { texelsPerCell: 1, altitudeSlices: 8, windowTexels: 2 } });
    expect(m.primarySteps).toBe(64);
  });

  it('reference quality writes float32 radiance, so the half-float overflow refusal is the real-time tiers\' only', () => {
    const c = weatherBaseline();
    c.sun.irradiance = 1361; c.medium.phase = { kind: 'hg', g: 0.95 };
    expect(validateCloudConfig(c).ok).toBe(true);
    c.quality = 'default';
    expect(validateCloudConfig(c).errors.map((e) => e.path)).toContain('sun.irradiance');
  });

  it('reference quality accepts a blue-noise offset (jitter gate)', () => {
    const c = weatherBaseline();
    c.march = { offset: 'blueNoise', frameIndex: 3 };
    const r = validateCloudConfig(c);
    expect(r.errors).toEqual([]);
    expect(r.normalized.march.offset).toBe('blueNoise');
    expect(r.normalized.march.subpixel).toBe(4);
  });
});

describe('weather density: bad inputs give exact path + code', () => {
  /** @type {[string, (c: any) => void, string, string][]} */
  const cases = [
    ['format rgba8unorm', (c) => (c.medium.density.weatherMap.format = 'rgba8unorm'), 'medium.density.weatherMap.format', 'bad-enum'],
    ['size [64.5, 64]', (c) => (c.medium.density.weatherMap.size = [64.5, 64]), 'medium.density.weatherMap.size[0]', 'not-positive-integer'],
    ['size 4097', (c) => (c.medium.density.weatherMap.size = [64, 4097]), 'medium.density.weatherMap.size[1]', 'out-of-range'],
    ['size length 3', (c) => (c.medium.density.weatherMap.size = [64, 64, 1]), 'medium.density.weatherMap.size', 'bad-length'],
    ['extent [0, 1000]', (c) => (c.medium.density.weatherMap.extent = [0, 1000]), 'medium.density.weatherMap.extent[0]', 'not-positive'],
    ['weather file missing', (c) => delete c.medium.density.weatherMap.file, 'medium.density.weatherMap.file', 'required'],
    ['procedural map 128×64 (the generator makes square maps)', (c) => { delete c.medium.density.weatherMap.file; c.medium.density.weatherMap.procedural = { seed: 3 }; c.medium.density.weatherMap.size = [128, 64]; }, 'medium.density.weatherMap.size', 'not-square'],
    ['weather file empty', (c) => (c.medium.density.weatherMap.file = ''), 'medium.density.weatherMap.file', 'empty'],
    ['overlapping layers', (c) => (c.medium.density.layers[1].top = 5500), `${L}[1].base`, 'overlap'],
    ['layer inside another', (c) => (c.medium.density.layers[1] = { channel: 'r', base: 6000, top: 7000, shapeScale: 1, detailScale: 1 }), `${L}[1].base`, 'overlap'],
    ['top == base', (c) => (c.medium.density.layers[0].top = 5000), `${L}[0].top`, 'bad-order'],
    ['top < base', (c) => (c.medium.density.layers[1].top = 1000), `${L}[1].top`, 'bad-order'],
    ['negative base', (c) => (c.medium.density.layers[1].base = -1), `${L}[1].base`, 'negative'],
    ['negative shapeScale', (c) => (c.medium.density.layers[0].shapeScale = -4000), `${L}[0].shapeScale`, 'negative'],
    ['zero detailScale', (c) => (c.medium.density.layers[0].detailScale = 0), `${L}[0].detailScale`, 'not-positive'],
    ['missing shapeScale', (c) => delete c.medium.density.layers[1].shapeScale, `${L}[1].shapeScale`, 'required'],
    ['NaN erosion', (c) => (c.medium.density.layers[1].erosion = NaN), `${L}[1].erosion`, 'not-finite'],
    ['NaN advection[2]', (c) => (c.medium.density.advection[2] = NaN), 'medium.density.advection[2]', 'not-finite'],
    ['NaN time', (c) => (c.medium.density.time = NaN), 'medium.density.time', 'not-finite'],
    ['negative time', (c) => (c.medium.density.time = -1), 'medium.density.time', 'negative'],
    ['NaN origin', (c) => (c.medium.density.weatherMap.origin[1] = NaN), 'medium.density.weatherMap.origin[1]', 'not-finite'],
    ['NaN base', (c) => (c.medium.density.layers[0].base = NaN), `${L}[0].base`, 'not-finite'],
    ['5 layers', (c) => (c.medium.density.layers = [0, 1, 2, 3, 4].map((i) => ({ channel: 'r', base: i * 1000, top: i * 1000 + 500, shapeScale: 1, detailScale: 1 }))), L, 'bad-length'],
    ['0 layers', (c) => (c.medium.density.layers = []), L, 'bad-length'],
    ['layers missing', (c) => delete c.medium.density.layers, L, 'required'],
    ['duplicate channel', (c) => (c.medium.density.layers[1].channel = 'g'), `${L}[1].channel`, 'duplicate'],
    ['bad channel', (c) => (c.medium.density.layers[1].channel = 'x'), `${L}[1].channel`, 'bad-enum'],
    ['motion.shape |v| = 80', (c) => (c.medium.density.layers[0].motion = { shape: [0, 80, 0] }), `${L}[0].motion.shape`, 'out-of-range'],
    ['motion.weather |v| > 50', (c) => (c.medium.density.layers[0].motion = { weather: [40, 40] }), `${L}[0].motion.weather`, 'out-of-range'],
    ['advection |v| > 200', (c) => (c.medium.density.advection = [150, 150, 0]), 'medium.density.advection', 'out-of-range'],
    ['cloudType 1.5', (c) => (c.medium.density.layers[0].cloudType = 1.5), `${L}[0].cloudType`, 'out-of-range'],
    ['coverage -0.1', (c) => (c.medium.density.layers[0].coverage = -0.1), `${L}[0].coverage`, 'out-of-range'],
    ['densityScale 0', (c) => (c.medium.density.layers[0].densityScale = 0), `${L}[0].densityScale`, 'not-positive'],
    ['rampUp + rampDown > 1', (c) => (c.medium.density.layers[0].profile = { rampUp: 0.6, rampDown: 0.5 }), `${L}[0].profile.rampDown`, 'out-of-range'],
    ['rampUp > 1', (c) => (c.medium.density.layers[0].profile = { rampUp: 1.5 }), `${L}[0].profile.rampUp`, 'out-of-range'],
    ['sphere top above planet radius', (c) => (c.medium.density.shell = { kind: 'sphere', planetRadius: 4000 }), `${L}[0].top`, 'out-of-range'],
    ['sphere radius 0', (c) => (c.medium.density.shell = { kind: 'sphere', planetRadius: 0 }), 'medium.density.shell.planetRadius', 'not-positive'],
    ['slab up "x"', (c) => (c.medium.density.shell = { kind: 'slab', up: 'x' }), 'medium.density.shell.up', 'bad-enum'],
    ['shell kind', (c) => (c.medium.density.shell = { kind: 'torus' }), 'medium.density.shell.kind', 'bad-enum'],
    ['noise size 48', (c) => (c.medium.density.noise = { shape: { size: 48 } }), 'medium.density.noise.shape.size', 'not-power-of-two'],
    ['noise size 512', (c) => (c.medium.density.noise = { detail: { size: 512 } }), 'medium.density.noise.detail.size', 'out-of-range'],
    ['noise size 4', (c) => (c.medium.density.noise = { detail: { size: 4 } }), 'medium.density.noise.detail.size', 'out-of-range'],
    ['noise seed 2^31', (c) => (c.medium.density.noise = { shape: { seed: 2 ** 31 } }), 'medium.density.noise.shape.seed', 'out-of-range'],
    ['noise seed 1.5', (c) => (c.medium.density.noise = { shape: { seed: 1.5 } }), 'medium.density.noise.shape.seed', 'not-integer'],
    ['noise octaves 7', (c) => (c.medium.density.noise = { shape: { octaves: 7 } }), 'medium.density.noise.shape.octaves', 'out-of-range'],
    ['layer index duplicate', (c) => (c.medium.density.layers[1].index = 0), `${L}[1].index`, 'duplicate'],
    ['layer index out of range', (c) => (c.medium.density.layers[1].index = 2), `${L}[1].index`, 'out-of-range'],
    ['cornetteShanks g = 1', (c) => (c.medium.phase = { kind: 'cornetteShanks', g: 1 }), 'medium.phase.g', 'out-of-range'],
    ['cornetteShanks g missing', (c) => (c.medium.phase = { kind: 'cornetteShanks' }), 'medium.phase.g', 'required'],
    ['dualLobe weights 0.7 / 0.4', (c) => (c.medium.phase = { kind: 'dualLobe', g1: 0.8, g2: -0.3, w1: 0.7, w2: 0.4 }), 'medium.phase.w1', 'weights-sum'],
    ['dualLobe g1 backward', (c) => (c.medium.phase = { kind: 'dualLobe', g1: -0.2, g2: -0.3, w1: 0.7, w2: 0.3 }), 'medium.phase.g1', 'out-of-range'],
    ['dualLobe negative weight', (c) => (c.medium.phase = { kind: 'dualLobe', g1: 0.8, g2: -0.3, w1: 1.2, w2: -0.2 }), 'medium.phase.w2', 'negative'],
    ['multipleScattering in reference', (c) => (c.lighting = { multipleScattering: { enabled: true } }), 'lighting.multipleScattering.enabled', 'approximation-in-reference'],
    ['powder in reference', (c) => (c.lighting = { powder: { enabled: true } }), 'lighting.powder.enabled', 'approximation-in-reference'],
    ['octaves add energy (8, a 1, b 0.5)', (c) => ((c.quality = 'high'), (c.lighting = { multipleScattering: { enabled: true, octaves: 8, a: 1, b: 0.5, escapeWeighted: false } })), 'lighting.multipleScattering', 'energy'],
    ['octaves add energy (tier defaults, classic, b 1)', (c) => ((c.quality = 'default'), (c.lighting = { multipleScattering: { b: 1, escapeWeighted: false } })), 'lighting.multipleScattering', 'energy'],
    ['ms octaves 9', (c) => (c.lighting = { multipleScattering: { octaves: 9 } }), 'lighting.multipleScattering.octaves', 'out-of-range'],
    ['ms c 1.5', (c) => (c.lighting = { multipleScattering: { c: 1.5 } }), 'lighting.multipleScattering.c', 'out-of-range'],
    ['column steps 0', (c) => (c.lighting = { columnSteps: 0 }), 'lighting.columnSteps', 'out-of-range'],
    ['kappa 0', (c) => (c.lighting = { multipleScattering: { kappa: 0 } }), 'lighting.multipleScattering.kappa', 'not-positive'],
    ['sky light diffusion 0', (c) => (c.lighting = { skyLight: { diffusion: 0 } }), 'lighting.skyLight.diffusion', 'not-positive'],
    ['sky light in reference', (c) => { c.quality = 'reference'; c.march = { subpixel: 4 }; c.lighting = { skyLight: { enabled: true } }; }, 'lighting.skyLight.enabled', 'approximation-in-reference'],
    ['sky radiance negative', (c) => (c.sky = { radiance: [0.1, -1, 0.1] }), 'sky.radiance[1]', 'negative'],
    ['sky ground albedo 2', (c) => (c.sky = { groundAlbedo: 2 }), 'sky.groundAlbedo', 'out-of-range'],
    ['sky ground albedo and radiance', (c) => (c.sky = { groundAlbedo: 0.2, groundRadiance: 0.1 }), 'sky.groundRadiance', 'conflict'],
    ['sky unknown key', (c) => (c.sky = { radiance: 0.1, colour: 1 }), 'sky.colour', 'unknown-key'],
    ['ms enabled "yes"', (c) => (c.lighting = { multipleScattering: { enabled: 'yes' } }), 'lighting.multipleScattering.enabled', 'not-boolean'],
    ['powder strength -1', (c) => (c.lighting = { powder: { strength: -1 } }), 'lighting.powder.strength', 'out-of-range'],
    ['powder strength 3 (a blend weight)', (c) => (c.lighting = { powder: { strength: 3 } }), 'lighting.powder.strength', 'out-of-range'],
    ['shadow map in reference quality', (c) => { c.quality = 'reference'; c.shadow = { mode: 'map' }; }, 'shadow.mode', 'approximation-in-reference'],
    ['shadow map with a sun on the horizon', (c) => { c.quality = 'high'; c.sun.directionToSun = [1, 0, 0.01]; c.shadow = { mode: 'map' }; }, 'sun.directionToSun', 'out-of-range'],
    ['irradiance that overflows half floats', (c) => { c.quality = 'high'; c.sun.irradiance = 1361; c.medium.phase = { kind: 'hg', g: 0.95 }; }, 'sun.irradiance', 'out-of-range'],
    ['lighting not object', (c) => (c.lighting = 3), 'lighting', 'not-object'],
    ['adaptive in reference', (c) => (c.march = { adaptive: true }), 'march.adaptive', 'out-of-range'],
    ['earlyExit in reference', (c) => (c.march = { earlyExit: true }), 'march.earlyExit', 'out-of-range'],
    ['offset enum', (c) => (c.march = { offset: 'random' }), 'march.offset', 'bad-enum'],
    ['frameIndex -1', (c) => (c.march = { frameIndex: -1 }), 'march.frameIndex', 'negative'],
    ['frameIndex 1.5', (c) => (c.march = { frameIndex: 1.5 }), 'march.frameIndex', 'not-integer'],
    ['maxStepStretch 0.5', (c) => ((c.quality = 'high'), (c.march = { maxStepStretch: 0.5 })), 'march.maxStepStretch', 'out-of-range'],
    ['maxStepStretch 17', (c) => ((c.quality = 'high'), (c.march = { maxStepStretch: 17 })), 'march.maxStepStretch', 'out-of-range'],
    ['emptyDensity -1', (c) => (c.march = { emptyDensity: -1 }), 'march.emptyDensity', 'negative'],
    ['radianceBudget 0', (c) => (c.march = { radianceBudget: 0 }), 'march.radianceBudget', 'not-positive'],
    ['emptySpaceSkipping enum', (c) => (c.march = { emptySpaceSkipping: 'octree' }), 'march.emptySpaceSkipping', 'bad-enum'],
    ['maxLightDistance 0', (c) => (c.march = { maxLightDistance: 0 }), 'march.maxLightDistance', 'not-positive'],
    ['adaptive not boolean', (c) => ((c.quality = 'high'), (c.march = { adaptive: 1 })), 'march.adaptive', 'not-boolean'],
  ];
  for (const [name, mutate, path, code] of cases) {
    it(name, () => {
      const c = weatherBaseline();
      mutate(c);
      expectError(validateCloudConfig(c), path, code);
    });
  }

  it('format message says only rgba32float is supported', () => {
    const c = weatherBaseline();
    c.medium.density.weatherMap.format = 'rgba8unorm';
    const e = expectError(validateCloudConfig(c), 'medium.density.weatherMap.format', 'bad-enum');
    expect(e.message).toMatch(/only rgba32float is supported/);
  });

  it('overlap names both layer indices (the later one carries the error)', () => {
    const c = sphereConfig();
    c.medium.density.layers[2].base = 3000; // [3000, 9000] overlaps layer 0 [2600, 4000]
    const r = validateCloudConfig(c);
    const e = expectError(r, `${L}[2].base`, 'overlap');
    expect(e.message).toMatch(/layer 2 .* layer 0 /);
    expect(r.errors.filter((x) => x.code === 'overlap')).toHaveLength(1);
  });

  it('top <= base message reads "top must be above base"', () => {
    const c = weatherBaseline();
    c.medium.density.layers[0].top = 4000;
    const e = expectError(validateCloudConfig(c), `${L}[0].top`, 'bad-order');
    expect(e.message).toMatch(/^medium\.density\.layers\[0\]\.top: top must be above base/);
  });

  it('relative-motion message says it is bounded', () => {
    const c = weatherBaseline();
    c.medium.density.layers[0].motion = { shape: [0, 80, 0] };
    const e = expectError(validateCloudConfig(c), `${L}[0].motion.shape`, 'out-of-range');
    expect(e.message).toMatch(/bounded relative motion/);
  });

  it('reference-mode approximation message explains why', () => {
    const c = weatherBaseline();
    c.lighting = { multipleScattering: { enabled: true }, powder: { enabled: true } };
    const r = validateCloudConfig(c);
    expect(r.errors.map((e) => [e.path, e.code])).toEqual([
      ['lighting.multipleScattering.enabled', 'approximation-in-reference'],
      ['lighting.powder.enabled', 'approximation-in-reference'],
    ]);
    expect(r.errors[0].message).toBe(
      'lighting.multipleScattering.enabled: must be false in reference quality: reference mode is single scattering only',
    );
    c.quality = 'default';
    expect(validateCloudConfig(c).ok).toBe(true);
  });

  it('adaptive / earlyExit are fine outside reference', () => {
    const c = weatherBaseline();
    c.quality = 'high';
    c.march = { adaptive: true, earlyExit: true, subpixel: 1 };
    expect(validateCloudConfig(c).errors).toEqual([]);
    c.quality = 'reference';
    expect(validateCloudConfig(c).errors.map((e) => e.path).sort()).toEqual(['march.adaptive', 'march.earlyExit', 'march.subpixel']);
  });

  it('touching layers are legal', () => {
    const c = weatherBaseline();
    c.medium.density.layers[0].base = 2600;
    const r = validateCloudConfig(c);
    expect(r.errors).toEqual([]);
    expect(r.normalized.medium.density.bands).toEqual([[1500, 8000]]);
  });

  it('unknown layer key and boundsMin are errors', () => {
    const c = weatherBaseline();
    c.medium.density.layers[1].wobble = 3;
    c.medium.density.boundsMin = [0, 0, 0];
    c.medium.density.layers[0].motion = { spin: [1, 2, 3] };
    const r = validateCloudConfig(c);
    expect(r.ok).toBe(false);
    expect(r.errors.map((w) => [w.path, w.code])).toEqual([
      ['medium.density.boundsMin', 'unknown-key'],
      [`${L}[0].motion.spin`, 'unknown-key'],
      [`${L}[1].wobble`, 'unknown-key'],
    ]);
  });

  it('collects all errors across layers', () => {
    const c = weatherBaseline();
    c.medium.density.layers[0].erosion = NaN;
    c.medium.density.layers[1].detailScale = -1;
    c.medium.density.weatherMap.extent = [0, 1];
    const r = validateCloudConfig(c);
    expect(r.errors.map((e) => e.path).sort()).toEqual([`${L}[0].erosion`, `${L}[1].detailScale`, 'medium.density.weatherMap.extent[0]']);
  });

  it('never throws on junk inside a weather density', () => {
    for (const junk of [null, undefined, 0, 'x', [], [null], [1, 2, 3, 4, 5], {}, { layers: [null, [], 'a'] }, NaN]) {
      for (const key of ['shell', 'weatherMap', 'layers', 'advection', 'time', 'noise', 'bands']) {
        const c = weatherBaseline();
        c.medium.density[key] = junk;
        const r = validateCloudConfig(c);
        expect(r.errors.some((e) => e.code === 'internal')).toBe(false);
        for (const e of [...r.errors, ...r.warnings]) expect(e.message.startsWith(e.path)).toBe(true);
      }
      const c = weatherBaseline();
      c.medium.density.layers[0] = junk;
      expect(validateCloudConfig(c).errors.some((e) => e.code === 'internal')).toBe(false);
      c.lighting = { multipleScattering: junk, powder: junk };
      expect(validateCloudConfig(c).errors.some((e) => e.code === 'internal')).toBe(false);
    }
  });
});
