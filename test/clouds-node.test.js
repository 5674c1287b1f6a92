// The clouds() node without a GPU: params validation and defaults, typed errors, what is a uniform
// and what rebuilds, sizing, the shadow product re-centring on the camera, and the contract checks.
import { describe, it, expect } from 'vitest';
import { PerspectiveCamera, OrthographicCamera, DirectionalLight } from 'three/webgpu';
import { float } from 'three/tsl';
import { clouds, structureKey } from '../examples/webgpu-weather-volume-clouds/CloudsNode.js';
import { validateCloudParams, validateCloudConfig, CloudParamsError, defaultsApplied, LAYER_PRESETS, NODE_DEFAULTS } from '../examples/webgpu-weather-volume-clouds/config/index.js';
import { CloudState } from '../examples/webgpu-weather-volume-clouds/state/CloudState.js';
import { CloudShadowMap } from '../examples/webgpu-weather-volume-clouds/shadow/CloudShadowMap.js';
import { cascadeCentres, shadowGeometry } from '../examples/webgpu-weather-volume-clouds/shadow/shadowLayout.js';
import { runValidation, validateFiles, liveNodeFactory } from '../examples/webgpu-weather-volume-clouds/validation.js';
import { writeFileSync, mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';

const camera = () => new PerspectiveCamera(60, 16 / 9, 1, 2e4);
const throwsParams = (fn) => { try { fn(); } catch (e) { expect(e).toBeInstanceOf(CloudParamsError); return e.errors; } throw new Error('did not throw'); };

describe('validateCloudParams: what an app gets by default', () => {
  it('no params: quality "default", a Y-up slab, a procedural weather map, one cumulus layer, a breeze', () => {
    const r = validateCloudParams({});
    expect(r.errors).toEqual([]);
    const p = r.normalized;
    expect(p.quality).toBe('default');
    expect(p.medium.density.shell).toEqual({ kind: 'slab', up: 'y' });
    expect(p.medium.density.weatherMap.procedural).toEqual({ seed: 1, octaves: 4, cellsPerTile: 4, coverage: [0.45, 0.35, 0, 0], algorithm: 'pw-v2' });
    expect(p.medium.density.weatherMap.file).toBeUndefined();
    expect(p.medium.density.layers).toHaveLength(1);
    expect(p.medium.density.layers[0]).toMatchObject({ base: LAYER_PRESETS.cumulus.base, top: LAYER_PRESETS.cumulus.top, cloudType: LAYER_PRESETS.cumulus.cloudType });
    expect(p.medium.density.advection).toEqual(NODE_DEFAULTS.medium.density.advection);
    expect(p.march.primarySteps).toBe(64);
    expect(p.march.maxDistance).toBe(1e5);
    expect(p).not.toHaveProperty('camera');
  });

  it('a partial medium keeps the defaults it does not override; a weather density without a shell is Y-up', () => {
    const p = validateCloudParams({ medium: { betaS: 0.02 } }).normalized;
    expect(p.medium.betaS).toEqual([0.02, 0.02, 0.02]);
    expect(p.medium.density.kind).toBe('weather');
    const q = validateCloudParams({ medium: { density: { kind: 'weather', weatherMap: { procedural: {}, size: [64, 64], extent: [8000, 8000] },
      layers: [{ preset: 'stratocumulus', coverage: 0.6 }] } } }).normalized;
    expect(q.medium.density.shell).toEqual({ kind: 'slab', up: 'y' });
    expect(q.medium.density.layers[0]).toMatchObject({ coverage: 0.6, base: LAYER_PRESETS.stratocumulus.base });
  });

  it('a DirectionalLight is accepted as the sun (followed by the node every frame)', () => {
    const light = new DirectionalLight(0xffffff, 2);
    const r = validateCloudParams({ sun: light });
    expect(r.ok).toBe(true);
    expect(r.sunLight).toBe(light);
    expect(r.normalized.sun.irradiance).toEqual([2, 2, 2]);
  });

  it('invalid params: one typed error listing every path, unknown keys with a did-you-mean, camera is not a param', () => {
    const errors = throwsParams(() => clouds(null, camera(), { qualty: 'high', camera: {}, sun: { directionToSun: [0, 0, 0], irradiance: -1 },
      medium: { density: { kind: 'weather', weatherMap: { procedural: {}, size: [64, 64], extent: [8000, 8000] }, layers: [{ preset: 'cumulus', coverage: 2 }] } } }));
    expect(errors.map((e) => [e.path, e.code])).toEqual([
      ['qualty', 'unknown-key'], ['camera', 'unknown-key'], ['sun.irradiance', 'negative'], ['medium.density.layers[0].coverage', 'out-of-range'],
      ['sun.directionToSun', 'zero-length'],
    ]);
    expect(errors[0].message).toMatch(/did you mean "quality"\?/);
    for (const e of errors) expect(e.message.startsWith(e.path)).toBe(true);
  });

  it('a weather map from a file is for the CLI; clouds() says so, naming the field', () => {
    const p = { medium: { density: { kind: 'weather', weatherMap: { file: 'map.f32', size: [8, 8], extent: [1000, 1000] }, layers: [{ preset: 'cumulus' }] } } };
    expect(throwsParams(() => clouds(null, camera(), p)).map((e) => e.path)).toEqual(['medium.density.weatherMap.file']);
    const two = { medium: { density: { ...p.medium.density, weatherMap: { ...p.medium.density.weatherMap, procedural: {} } } } };
    expect(throwsParams(() => clouds(null, camera(), two)).map((e) => [e.path, e.code])).toEqual([['medium.density.weatherMap.procedural', 'conflict']]);
  });
});

describe('clouds(): inputs, uniforms and rebuilds', () => {
  it('needs a perspective camera and a depth texture node (or null), as typed errors naming the input', () => {
    expect(throwsParams(() => clouds(null, new OrthographicCamera())).map((e) => [e.path, e.code])).toEqual([['camera', 'not-perspective']]);
    expect(throwsParams(() => clouds(float(1), camera())).map((e) => [e.path, e.code])).toEqual([['depthNode', 'not-depth-texture']]);
  });

  it('numbers are uniforms (no rebuild); structure rebuilds once; camera, time, coverage and sun never rebuild', () => {
    const sky = clouds(null, camera(), {});
    expect(sky.info.builds).toBe(1);
    const kernel = sky.marchKernel;
    sky.setParams({ medium: { betaS: 0.08 }, march: { primarySteps: 40, lightSteps: 3 }, sun: { directionToSun: [0, 1, 0], irradiance: 5 } });
    expect(sky.info.builds).toBe(1);
    expect(sky.marchKernel).toBe(kernel);
    expect(sky.state.uniforms.betaT.value).toBeCloseTo(0.08, 12);
    expect(sky.state.uniforms.primarySteps.value).toBe(40);
    expect(sky.sunIrradiance.value.toArray()).toEqual([5, 5, 5]);
    sky.time.value = 123; sky.coverage.value = 0.5;
    expect(sky.info.builds).toBe(1);
    sky.quality = 'high';
    expect(sky.info.builds).toBe(2);
    expect(sky.marchKernel).not.toBe(kernel);
    sky.quality = 'high';
    expect(sky.info.builds).toBe(2);
    expect(sky.time.value).toBe(123);                 // the clock belongs to the app: a rebuild keeps it
    sky.setParams({ quality: 'high', march: { emptySpaceSkipping: 'macrocells' } });
    expect(sky.info.builds).toBe(3);
    expect(sky.macrocells).not.toBeNull();
    sky.dispose();
  });

  it('refuses data the CLI would refuse from a file: a NaN or negative density, a coverage outside [0, 1], naming the field and index', () => {
    const n = 4, grid = (v, at) => { const d = new Float32Array(n * n * n).fill(0.5); d[at] = v; return { medium: { density: { kind: 'grid', dims: [n, n, n], data: d, boundsMin: [0, 0, 0], boundsMax: [1, 1, 1] } } }; };
    for (const [v, at] of [[NaN, 5], [-1e-3, 0], [Infinity, 63]]) {
      const r = validateCloudParams(grid(v, at));
      expect(r.ok).toBe(false);
      expect(r.errors).toEqual([expect.objectContaining({ path: 'medium.density.data', code: 'bad-value' })]);
      expect(r.errors[0].message).toContain(`at index ${at}`);
    }
    expect(validateCloudParams(grid(100, 7)).ok).toBe(true);     // ρ > 1 is a density (the stress matrix goes to 100)
    const weather = (v, at) => { const w = new Float32Array(8 * 8 * 4).fill(0.5); w[at] = v; return { medium: { density: { kind: 'weather', weatherMap: { data: w, size: [8, 8], extent: [1000, 1000] }, layers: [{ preset: 'cumulus' }] } } }; };
    for (const [v, at, texel, ch] of [[NaN, 2, 0, 'b'], [1.5, 13, 3, 'g'], [-0.1, 255, 63, 'a']]) {
      const r = validateCloudParams(weather(v, at));
      expect(r.errors).toEqual([expect.objectContaining({ path: 'medium.density.weatherMap.data', code: 'bad-value' })]);
      expect(r.errors[0].message).toContain(`texel ${texel} channel ${ch}`);
    }
    expect(validateCloudParams(weather(1, 9)).ok).toBe(true);
    expect(() => clouds(null, camera(), grid(NaN, 1))).toThrow(CloudParamsError);
  });

  it('a rebuild keeps the data textures of the same source (grid, its majorant, weather map); a new array replaces them', () => {
    const n = 16, data = new Float32Array(n * n * n).fill(0.5);
    const grid = (d) => ({ medium: { density: { kind: 'grid', dims: [n, n, n], data: d, boundsMin: [0, 0, 0], boundsMax: [1000, 1000, 1000] } } });
    const sky = clouds(null, camera(), { ...grid(data), temporal: { route: 'full' } });
    const { densityGrid, densityGridMajorant } = sky._parts.textures;
    expect(densityGridMajorant).toBeTruthy();
    let disposed = 0; densityGrid.addEventListener('dispose', () => disposed++);
    sky.setParams({ ...grid(data), temporal: { route: 'sparse', scale: 4 } });   // a route switch: a rebuild
    expect(sky.info.builds).toBe(2);
    expect(sky._parts.textures.densityGrid).toBe(densityGrid);
    expect(sky._parts.textures.densityGridMajorant).toBe(densityGridMajorant);
    expect(disposed).toBe(0);
    sky.setParams({ ...grid(new Float32Array(n * n * n).fill(0.25)), temporal: { route: 'sparse', scale: 4 } });
    expect(sky.info.builds).toBe(3);
    expect(sky._parts.textures.densityGrid).not.toBe(densityGrid);
    expect(disposed).toBe(1);
    sky.dispose();
    const weather = clouds(null, camera(), {}), map = weather._parts.textures.weatherMap;
    weather.quality = 'high';
    expect(weather.info.builds).toBe(2);
    expect(weather._parts.textures.weatherMap).toBe(map);
    weather.setParams({ medium: { density: { kind: 'weather', weatherMap: { procedural: { seed: 2 }, size: [128, 128], extent: [24000, 24000] }, layers: [{ preset: 'cumulus' }] } } });
    expect(weather._parts.textures.weatherMap).not.toBe(map);
    weather.dispose();
  });

  it('setSize reallocates the targets and changes the dispatch count, never the kernel', () => {
    const sky = clouds(null, camera(), { debug: { counters: true }, temporal: { route: 'full' } });
    const kernel = sky.marchKernel;
    sky.setSize(320, 180);
    expect([sky.radianceTarget.image.width, sky.radianceTarget.image.height]).toEqual([320, 180]);
    expect([sky.counterTarget.image.width, sky.counterTarget.image.height]).toEqual([320, 180]);
    expect(kernel.count).toBe(320 * 180);
    sky.setSize(64, 36);
    expect(kernel.count).toBe(64 * 36);
    // The default sparse route at ¼ marches one pixel per 4×4 block; the history is full size.
    const sparse = clouds(null, camera(), { debug: { counters: true } });
    sparse.setSize(320, 180);
    expect([sparse.radianceTarget.image.width, sparse.radianceTarget.image.height]).toEqual([80, 45]);
    expect([sparse.counterTarget.image.width, sparse.counterTarget.image.height]).toEqual([80, 45]);
    expect([sparse.outputTarget.image.width, sparse.outputTarget.image.height]).toEqual([320, 180]);
    expect(sparse.marchKernel.count).toBe(80 * 45);
    sparse.dispose();
    expect(sky.marchKernel).toBe(kernel);
    expect(sky.info).toMatchObject({ builds: 1, resizes: 2, width: 64, height: 36 });
    sky.dispose();
  });

  it('structureKey ignores what is a uniform and sees what is compiled', () => {
    const p = validateCloudParams({}).normalized;
    const key = structureKey(p);
    const alt = structuredClone(p);
    alt.sun.directionToSun = [0, 1, 0]; alt.medium.betaS = [1, 1, 1]; alt.medium.density.time = 5; alt.medium.density.coverageScale = 2; alt.march.primarySteps = 3;
    alt.medium.density.advection = [30, 0, -5]; alt.medium.density.layers[0].motion.weather = [4, 4];   // wind is a uniform too
    expect(structureKey(alt)).toBe(key);
    alt.march.adaptive = !alt.march.adaptive;
    expect(structureKey(alt)).not.toBe(key);
    // a new weather-map array is a new map: a rebuild, even at the same size
    const withData = (data) => ({ ...p, medium: { ...p.medium, density: { ...p.medium.density, weatherMap: { size: [8, 8], extent: [1, 1], origin: [0, 0], format: 'rgba32float', data } } } });
    const a = new Float32Array(256), b = new Float32Array(256);
    expect(structureKey(withData(a))).toBe(structureKey(withData(a)));
    expect(structureKey(withData(a))).not.toBe(structureKey(withData(b)));
  });

  it('follows a DirectionalLight: direction from its target to it, E = colour × intensity', () => {
    const sun = new DirectionalLight(0xffffff, 4);
    sun.position.set(0, 10, 10); sun.target.position.set(0, 0, 0);
    const sky = clouds(null, camera(), { sun });
    sky._followSun();
    const d = sky.sunDirection.value;
    expect(d.x).toBeCloseTo(0, 9); expect(d.y).toBeCloseTo(Math.SQRT1_2, 9); expect(d.z).toBeCloseTo(Math.SQRT1_2, 9);
    expect(sky.sunIrradiance.value.toArray()).toEqual([4, 4, 4]);
    sun.intensity = 1e6;                              // would overflow the half-float target: a typed error, not Inf
    expect(throwsParams(() => sky._followSun()).map((e) => e.path)).toEqual(['sun.intensity']);
    sky.dispose();
  });
});

describe('the shadow product re-centres on the camera and takes the sun it is refreshed with', () => {
  it('after the camera moves, each cascade (round robin) re-centres on the new position within one texel', () => {
    // The default tier's two cascades (SHADOW_DEFAULTS: ±3 and ±12 km); the app's shadow.mode over that section.
    const p = validateCloudParams({ quality: 'default', shadow: { mode: 'map' }, medium: { density: { kind: 'weather', shell: { kind: 'slab', up: 'y' },
      weatherMap: { procedural: {}, size: [32, 32], extent: [8000, 8000] }, layers: [{ preset: 'cumulus' }] } } }).normalized;
    const state = new CloudState(p), map = new CloudShadowMap(p, { sample: () => float(0) }, state), renderer = { compute() {} };
    const cam = camera();
    const at = (x, z) => { cam.position.set(x, 50, z); cam.updateMatrixWorld(); state.setCamera(cam); };
    at(0, 0); map.update(renderer);
    const sun = state.uniforms.directionToSun.value.toArray(), G = shadowGeometry(p);
    at(5000, -3000);
    map.update(renderer); map.update(renderer);      // two frames: both cascades refreshed once
    const want = cascadeCentres(G, [5000, 50, -3000], sun);
    map.cascades.forEach((c, i) => {
      expect(c.centre).toEqual(want[i].centre);
      // the camera-relative centre the kernels read is (centre − camera) in float64
      expect(c.centreRel.value.x).toBeCloseTo(want[i].centre[0] - 5000, 3);
      expect(c.centreRel.value.y).toBeCloseTo(want[i].centre[1] + 3000, 3);
    });
    // a cascade keeps the sun it was built with until its own refresh
    state.setSun([0.6, 0.6, 0.52915], [3, 3, 3]);
    map.update(renderer);
    const suns = map.cascades.map((c) => c.sun.value.toArray().map((v) => +v.toFixed(5)));
    expect(suns.filter((s) => s[0] === 0.6)).toHaveLength(1);
    map.dispose();
  });
});

describe('validation.js: the real tree, and a user\'s own files', () => {
  it('the shipped configs, manifest, ownership table and built nodes all pass', async () => {
    const r = runValidation({ liveNodes: await liveNodeFactory() });
    expect(r.lines.filter((l) => l.startsWith('FAIL'))).toEqual([]);
    expect(r.failed).toBe(0);
    expect(r.lines.some((l) => l.includes('resources() of built nodes'))).toBe(true);
  });

  it('checks a user config without rendering: a mistyped section fails with a did-you-mean, exit code 1', () => {
    const dir = mkdtempSync(join(tmpdir(), 'clouds-user-'));
    try {
      writeFileSync(join(dir, 'mine.json'), JSON.stringify({ shadows: { mode: 'map' }, quality: 'high' }));
      writeFileSync(join(dir, 'ok.json'), JSON.stringify({ quality: 'high', shadow: { mode: 'map' } }));
      const r = validateFiles([join(dir, 'mine.json'), join(dir, 'ok.json')]);
      expect(r.failed).toBe(1);
      expect(r.lines.join('\n')).toMatch(/shadows: unknown key "shadows" \(did you mean "shadow"\?\)/);
      expect(r.lines.at(-1)).toBe('validation: 2 checked, 1 failed');
    } finally { rmSync(dir, { recursive: true, force: true }); }
  });
});

describe('defaultsApplied', () => {
  it('lists the fields the validator filled in, and none that the config gave', () => {
    const raw = { camera: { position: [0, 0, 10], target: [0, 1, 10], fovXDeg: 60, width: 8, height: 8, near: 1, far: 100 },
      sun: { directionToSun: [0, 0, 1], irradiance: 1 }, medium: { density: { kind: 'box', boundsMin: [-1, -1, -1], boundsMax: [1, 1, 1] }, betaS: 0.1, betaA: 0 } };
    const n = validateCloudConfig(raw).normalized, d = defaultsApplied(raw, n);
    expect(d).toEqual(expect.arrayContaining(['camera.up', 'camera.fovYDeg', 'quality', 'march.primarySteps', 'shadow.mode', 'medium.density.value', 'medium.phase.kind']));
    expect(d).not.toContain('camera.fovXDeg');
    expect(d).not.toContain('medium.betaS');
  });
});

