// The CPU weather-density oracle (validation/reference/weather.js) against its own declared
// properties: detail only erodes, erosion is strongest at the base, the density upper bound, the
// GPU filtering conventions of its samplers, and advection as a pure translation.
import { describe, it, expect } from 'vitest';
import fc from 'fast-check';
import { weatherDensitySampler, volumeSamplerRepeat, mapSamplerRepeat, altitudeFn } from '../validation/reference/weather.js';
import { validateCloudConfig } from '../examples/webgpu-weather-volume-clouds/config/index.js';
import { mulberry32 } from '../examples/webgpu-weather-volume-clouds/noise/blueNoise.js';

const N = 8;   // noise volume edge (the validator's minimum)
const MAP = 8; // weather map edge

const randomVolume = (rnd, n = N) => Float32Array.from({ length: n * n * n }, () => rnd());
const randomMap = (rnd, nx = MAP, ny = MAP) => Float32Array.from({ length: nx * ny * 4 }, () => rnd());

const baseRaw = () => ({
  camera: { position: [0, 0, 2], target: [2000, 600, 3000], up: [0, 0, 1], fovXDeg: 70, width: 40, height: 24, near: 1, far: 10000 },
  sun: { directionToSun: [0.4, -0.3, 0.85], irradiance: [3, 3, 3] },
  medium: {
    density: {
      kind: 'weather',
      shell: { kind: 'slab', up: 'z' },
      weatherMap: { file: 'synthetic.f32', size: [MAP, MAP], format: 'rgba32float', origin: [0, 0], extent: [16000, 16000] },
      layers: [{ channel: 'r', base: 1500, top: 2100, profile: { rampUp: 0.2, rampDown: 0.4 }, cloudType: 0.7, coverage: 1,
        shapeScale: 3000, detailScale: 700, erosion: 0.6, densityScale: 1 }],
      advection: [6, 2, 0],
      time: 0,
      noise: { shape: { size: N, seed: 17, octaves: 3 }, detail: { size: N, seed: 29, octaves: 3 } },
    },
    betaS: 0.03, betaA: 0.0005, phase: { kind: 'hg', g: 0.6 },
  },
});

/** Normalized weather density from a raw config (fails the test if the validator rejects it). */
function normalizedDensity(raw) {
  const r = validateCloudConfig(raw, {});
  if (!r.ok) throw new Error('config rejected: ' + r.errors.map((e) => e.message).join('; '));
  return r.normalized.medium.density;
}

function withLayers(layers, patch = {}) {
  const raw = baseRaw();
  raw.medium.density.layers = layers;
  Object.assign(raw.medium.density, patch);
  return normalizedDensity(raw);
}

// Arbitrary layer parameters within the validator's limits.
const unit = fc.double({ min: 0, max: 1, noNaN: true });
const layerParams = fc.record({
  rampUp: fc.double({ min: 0, max: 0.5, noNaN: true }),
  rampDown: fc.double({ min: 0, max: 0.5, noNaN: true }),
  cloudType: unit, coverage: unit, precipitation: unit, anvilBias: unit, erosion: unit,
  densityScale: fc.double({ min: 0.01, max: 10, noNaN: true }),
  shapeScale: fc.double({ min: 50, max: 5000, noNaN: true }),
  detailScale: fc.double({ min: 20, max: 1000, noNaN: true }),
});
const toLayer = (p, channel, base, top) => ({ channel, base, top, profile: { rampUp: p.rampUp, rampDown: p.rampDown },
  cloudType: p.cloudType, coverage: p.coverage, precipitation: p.precipitation, anvilBias: p.anvilBias, erosion: p.erosion,
  densityScale: p.densityScale, shapeScale: p.shapeScale, detailScale: p.detailScale });
// Two disjoint layers [1500, 2100] and [3000, 3800] (the second from the g channel).
const twoLayers = fc.tuple(layerParams, layerParams, fc.integer({ min: 1, max: 2 ** 31 - 1 }));
const BANDS = [[1500, 2100], [3000, 3800]];

const randomPointInBand = (rnd, [lo, hi]) => [(rnd() - 0.5) * 40000, (rnd() - 0.5) * 40000, lo + rnd() * (hi - lo)];

describe('weather oracle: detail only erodes', () => {
  it('ρ_eroded ≤ ρ_uneroded + 1e-12 and both ≥ 0 inside the bands (random volumes, maps and layers)', () => {
    fc.assert(fc.property(twoLayers, ([a, b, seed]) => {
      const density = withLayers([toLayer(a, 'r', ...BANDS[0]), toLayer(b, 'g', ...BANDS[1])]);
      const rnd = mulberry32(seed);
      const data = { weatherMap: randomMap(rnd), shape: randomVolume(rnd), detail: randomVolume(rnd) };
      const eroded = weatherDensitySampler(density, data), uneroded = weatherDensitySampler(density, data, { erosion: false });
      for (let k = 0; k < 100; k++) {
        const p = randomPointInBand(rnd, BANDS[k & 1]);
        const e = eroded(p), u = uneroded(p);
        if (!(e >= 0 && u >= 0 && e <= u + 1e-12)) return false;
      }
      return true;
    }), { seed: 20240601, numRuns: 60 });   // 6000 points
  });
});

describe('weather oracle: declared orientation "erosion strongest at the base" (wispier bases)', () => {
  it('mean relative density drop at hn = 0.1 clearly exceeds that at hn = 0.9 (erosion 0.8)', () => {
    const density = withLayers([{ channel: 'r', base: 1500, top: 2100, profile: { rampUp: 0.05, rampDown: 0.05 }, cloudType: 0.7,
      coverage: 1, precipitation: 0, anvilBias: 0, shapeScale: 3000, detailScale: 700, erosion: 0.8, densityScale: 1 }]);
    const rnd = mulberry32(4242);
    const data = { weatherMap: new Float32Array(MAP * MAP * 4).fill(1), shape: randomVolume(rnd), detail: randomVolume(rnd) };
    const eroded = weatherDensitySampler(density, data), uneroded = weatherDensitySampler(density, data, { erosion: false });
    const L = density.layers[0], at = (hn) => L.base + hn * (L.top - L.base);
    const drops = { 0.1: [], 0.9: [] };
    for (let k = 0; k < 4000; k++) {
      const x = (rnd() - 0.5) * 40000, y = (rnd() - 0.5) * 40000;
      for (const hn of [0.1, 0.9]) {
        const p = [x, y, at(hn)], u = uneroded(p);
        if (u > 1e-6) drops[hn].push((u - eroded(p)) / u);
      }
    }
    const mean = (a) => a.reduce((s, v) => s + v, 0) / a.length;
    expect(drops[0.1].length).toBeGreaterThan(1000);
    expect(drops[0.9].length).toBeGreaterThan(1000);
    const d01 = mean(drops[0.1]), d09 = mean(drops[0.9]);
    expect(d01 - d09).toBeGreaterThan(0.1);
    expect(d01).toBeGreaterThan(1.5 * d09);
  });
});

describe('weather oracle: bounds', () => {
  it('ρ ≤ densityScale·(1 + precipitation) in each layer and ρ = 0 outside every band', () => {
    fc.assert(fc.property(twoLayers, ([a, b, seed]) => {
      const density = withLayers([toLayer(a, 'r', ...BANDS[0]), toLayer(b, 'g', ...BANDS[1])]);
      const rnd = mulberry32(seed);
      const data = { weatherMap: randomMap(rnd), shape: randomVolume(rnd), detail: randomVolume(rnd) };
      const rho = weatherDensitySampler(density, data), raw = weatherDensitySampler(density, data, { erosion: false });
      const layers = density.layers;
      for (let k = 0; k < 100; k++) {
        const L = layers[k & 1], p = randomPointInBand(rnd, [L.base, L.top]);
        const bound = L.densityScale * (1 + L.precipitation) * (1 + 1e-12);
        if (!(rho(p) <= bound && raw(p) <= bound)) return false;
      }
      // outside: below the first, in the gap, above the last
      for (const [lo, hi] of [[-500, 1499.999], [2100.001, 2999.999], [3800.001, 20000]]) {
        for (let k = 0; k < 30; k++) {
          const p = randomPointInBand(rnd, [lo, hi]);
          if (rho(p) !== 0 || raw(p) !== 0) return false;
        }
      }
      return true;
    }), { seed: 777, numRuns: 60 });
  });
});

describe('weather oracle: sampler conventions (texel centres, repeat wrap, linear filtering)', () => {
  const rnd = mulberry32(99);
  const n = 8, vol = randomVolume(rnd, n), S = volumeSamplerRepeat(vol, n);
  const nx = 8, ny = 4, map = randomMap(rnd, nx, ny), W = mapSamplerRepeat(map, nx, ny);
  const c = (i, m) => (i + 0.5) / m;

  it('volumeSamplerRepeat returns the exact texel value at texel centres', () => {
    for (let k = 0; k < n; k++) for (let j = 0; j < n; j++) for (let i = 0; i < n; i++) {
      expect(S(c(i, n), c(j, n), c(k, n))).toBe(vol[i + n * (j + n * k)]);
    }
  });

  it('volumeSamplerRepeat wraps with period 1 on every axis', () => {
    for (let t = 0; t < 200; t++) {
      const u = rnd(), v = rnd(), w = rnd(), s0 = S(u, v, w);
      for (const [du, dv, dw] of [[1, 0, 0], [-3, 0, 0], [0, 1, 0], [0, -3, 0], [0, 0, 1], [0, 0, -3], [1, -3, 2]]) {
        expect(Math.abs(S(u + du, v + dv, w + dw) - s0)).toBeLessThan(1e-12);
      }
    }
  });

  it('volumeSamplerRepeat is linear between neighbouring centres (including across the wrap)', () => {
    for (let t = 0; t < 200; t++) {
      const i = Math.floor(rnd() * n), j = Math.floor(rnd() * n), k = Math.floor(rnd() * n), f = rnd();
      const at = (a, b, cc) => vol[(a % n) + n * ((b % n) + n * (cc % n))];
      const ex = (1 - f) * at(i, j, k) + f * at(i + 1, j, k);
      const ey = (1 - f) * at(i, j, k) + f * at(i, j + 1, k);
      const ez = (1 - f) * at(i, j, k) + f * at(i, j, k + 1);
      expect(S(c(i + f, n), c(j, n), c(k, n))).toBeCloseTo(ex, 12);
      expect(S(c(i, n), c(j + f, n), c(k, n))).toBeCloseTo(ey, 12);
      expect(S(c(i, n), c(j, n), c(k + f, n))).toBeCloseTo(ez, 12);
    }
  });

  it('mapSamplerRepeat: exact texel values per channel at centres, period-1 wrap, linear between centres', () => {
    for (let j = 0; j < ny; j++) for (let i = 0; i < nx; i++) for (let ch = 0; ch < 4; ch++) {
      expect(W(c(i, nx), c(j, ny), ch)).toBe(map[4 * (i + nx * j) + ch]);
    }
    for (let t = 0; t < 200; t++) {
      const u = rnd(), v = rnd(), ch = t & 3, w0 = W(u, v, ch);
      for (const [du, dv] of [[1, 0], [-3, 0], [0, 1], [0, -3], [2, -3]]) expect(Math.abs(W(u + du, v + dv, ch) - w0)).toBeLessThan(1e-12);
      const i = Math.floor(rnd() * nx), j = Math.floor(rnd() * ny), f = rnd();
      const at = (a, b) => map[4 * ((a % nx) + nx * (b % ny)) + ch];
      expect(W(c(i + f, nx), c(j, ny), ch)).toBeCloseTo((1 - f) * at(i, j) + f * at(i + 1, j), 12);
      expect(W(c(i, nx), c(j + f, ny), ch)).toBeCloseTo((1 - f) * at(i, j) + f * at(i, j + 1), 12);
    }
  });

  it('altitudeFn: slab up z / up y and sphere |x − c| − R', () => {
    expect(altitudeFn({ kind: 'slab', up: 'z' })([1, 2, 3])).toBe(3);
    expect(altitudeFn({ kind: 'slab', up: 'y' })([1, 2, 3])).toBe(2);
    expect(altitudeFn({ kind: 'sphere', planetRadius: 10, planetCenter: [0, 0, -10] })([0, 0, 5])).toBeCloseTo(5, 12);
  });
});

describe('weather oracle: advection is a translation', () => {
  it('ρ_t(p) = ρ_0(p − (A + v)t) when weather, shape and detail all move with v (slab, up z, no vertical motion)', () => {
    const motion = fc.tuple(fc.double({ min: -35, max: 35, noNaN: true }), fc.double({ min: -35, max: 35, noNaN: true }));   // |v| ≤ 50
    const adv = fc.tuple(fc.double({ min: -140, max: 140, noNaN: true }), fc.double({ min: -140, max: 140, noNaN: true }));   // |A| ≤ 200
    fc.assert(fc.property(layerParams, motion, adv, fc.double({ min: 0, max: 5000, noNaN: true }), fc.integer({ min: 1, max: 2 ** 31 - 1 }),
      (p, [vx, vy], [ax, ay], t, seed) => {
        const layer = { ...toLayer(p, 'r', 1500, 2100), motion: { weather: [vx, vy], shape: [vx, vy, 0], detail: [vx, vy, 0] } };
        const dt = withLayers([layer], { advection: [ax, ay, 0], time: t });
        const d0 = { ...dt, time: 0 };
        expect(d0.time).toBe(0);
        const rnd = mulberry32(seed);
        const data = { weatherMap: randomMap(rnd), shape: randomVolume(rnd), detail: randomVolume(rnd) };
        const rt = weatherDensitySampler(dt, data), r0 = weatherDensitySampler(d0, data);
        const shift = [(ax + vx) * t, (ay + vy) * t, 0];
        for (let k = 0; k < 30; k++) {
          const x = randomPointInBand(rnd, [1500, 2100]);
          const a = rt(x), b = r0([x[0] - shift[0], x[1] - shift[1], x[2] - shift[2]]);
          if (!(Math.abs(a - b) <= 1e-9)) return false;
        }
        return true;
      }), { seed: 31337, numRuns: 100 });
  });

  it('time actually moves the density (the translation test is not vacuous)', () => {
    const rnd = mulberry32(5);
    const data = { weatherMap: randomMap(rnd), shape: randomVolume(rnd), detail: randomVolume(rnd) };
    const d0 = withLayers([{ channel: 'r', base: 1500, top: 2100, shapeScale: 3000, detailScale: 700, motion: { weather: [3, 1], shape: [3, 1, 0], detail: [3, 1, 0] } }]);
    const dt = { ...d0, time: 600 };
    const r0 = weatherDensitySampler(d0, data), rt = weatherDensitySampler(dt, data);
    let differ = 0, occupied = 0;
    for (let k = 0; k < 400; k++) {
      const x = randomPointInBand(rnd, [1500, 2100]);
      if (r0(x) > 0 || rt(x) > 0) { occupied++; if (Math.abs(r0(x) - rt(x)) > 1e-6) differ++; }
    }
    expect(occupied).toBeGreaterThan(100);
    expect(differ).toBeGreaterThan(0.9 * occupied);
  });
});
