// The macrocell grid (majorant/macrocellLayout.js) against the CPU weather oracle: every cell's bound is
// an upper bound of ρ over the cell (the property the DDA's skipping relies on), an empty map gives an
// empty grid, a single texel lights only its dilated footprint, cellOf is periodic / clamped, the
// route-selection rule, and profileMajorant over the layer profile.
import { describe, it, expect } from 'vitest';
import { readFileSync } from 'node:fs';
import { weatherDensitySampler } from '../validation/reference/weather.js';
import { validateCloudConfig } from '../examples/webgpu-weather-volume-clouds/config/index.js';
import { mulberry32 } from '../examples/webgpu-weather-volume-clouds/noise/blueNoise.js';
import {
  macrocellLayout, cellMajorant, buildMacrocellsCPU, cellOf, texelRange, profileMajorant, weatherOffset, weatherShiftRange, majorantWindow,
} from '../examples/webgpu-weather-volume-clouds/majorant/macrocellLayout.js';
import {
  chooseEmptySpaceSkipping, occupiedCellFraction, MACROCELL_OCCUPANCY_LIMIT,
} from '../examples/webgpu-weather-volume-clouds/majorant/selection.js';

const FIXTURE = JSON.parse(readFileSync(new URL('../validation/fixtures/weather-coverage-30.json', import.meta.url), 'utf8'));
const N = 8;      // noise volume edge (the validator's minimum)
const MAP = 16;   // weather map edge
const TPC = [1, 2, 4];
const SLICES = [1, 4, 8];

const smoothstep = (e0, e1, x) => { const t = Math.min(1, Math.max(0, (x - e0) / (e1 - e0))); return t * t * (3 - 2 * t); };
/** The layer profile exactly as validation/reference/weather.js computes it. */
const profile = (L, hn) => smoothstep(0, Math.max(L.profile.rampUp, 1e-4), hn) * (1 - smoothstep(1 - Math.max(L.profile.rampDown, 1e-4), 1, hn));
const mod = (a, n) => ((a % n) + n) % n;

const randomVolume = (rnd, n = N) => Float32Array.from({ length: n * n * n }, () => rnd());
const range = (rnd, lo, hi) => lo + rnd() * (hi - lo);

/** A raw config from the weather-coverage-30 fixture (weatherMap.file kept; the samplers never read it). */
function rawConfig({ layers, advection = [0, 0, 0], time = 0, origin = [0, 0], extent = [16000, 16000], texelsPerCell = 1, altitudeSlices = 8 }) {
  const raw = structuredClone(FIXTURE);
  const d = raw.medium.density;
  d.weatherMap.size = [MAP, MAP];
  d.weatherMap.origin = origin;
  d.weatherMap.extent = extent;
  d.noise = { shape: { size: N, seed: 17, octaves: 3 }, detail: { size: N, seed: 29, octaves: 3 } };
  d.layers = layers;
  d.advection = advection;
  d.time = time;
  raw.march.emptySpaceSkipping = 'macrocells';
  raw.march.macrocells = { texelsPerCell, altitudeSlices };
  return raw;
}

function normalized(raw) {
  const r = validateCloudConfig(raw, {});
  if (!r.ok) throw new Error('config rejected: ' + r.errors.map((e) => `${e.path}: ${e.message}`).join('; '));
  return r.normalized;
}

function randomLayer(rnd, channel, base, top) {
  let rampUp = rnd() < 0.15 ? 0 : range(rnd, 0, 0.6), rampDown = rnd() < 0.15 ? 0 : range(rnd, 0, 0.6);
  if (rampUp + rampDown > 1) { const s = 0.999 / (rampUp + rampDown); rampUp *= s; rampDown *= s; }
  const m = () => range(rnd, -28, 28);   // |v| ≤ 50 (validator limit on the magnitude)
  return {
    channel, base, top, profile: { rampUp, rampDown },
    cloudType: rnd(), coverage: rnd() < 0.2 ? 1 : rnd(), precipitation: rnd() < 0.2 ? 0 : rnd(), anvilBias: rnd() < 0.2 ? 1 : rnd(),
    erosion: rnd(), densityScale: range(rnd, 0.05, 10), shapeScale: range(rnd, 50, 5000), detailScale: range(rnd, 20, 1000),
    motion: { weather: [m(), m()], shape: [m(), m(), m()], detail: [m(), m(), m()] },
  };
}

/** 1–2 layers: the second either touching the first (one merged band) or above a gap. */
function randomLayers(rnd) {
  const base = range(rnd, 0, 2500), top = base + range(rnd, 150, 1500);
  const layers = [randomLayer(rnd, 'r', base, top)];
  if (rnd() < 0.5) {
    const b2 = rnd() < 0.4 ? top : top + range(rnd, 50, 1500);
    layers.push(randomLayer(rnd, 'g', b2, b2 + range(rnd, 150, 1500)));
  }
  return layers;
}

/** Weather maps: dense random, sparse isolated single texels, all ones, one dead channel. */
function randomMap(rnd, kind) {
  const out = new Float32Array(MAP * MAP * 4);
  if (kind === 'dense') for (let i = 0; i < out.length; i++) out[i] = rnd();
  else if (kind === 'ones') out.fill(1);
  else if (kind === 'halfDead') for (let i = 0; i < out.length; i++) out[i] = (i & 3) === 1 ? 0 : rnd();
  else {
    // a handful of isolated non-zero texels per channel, everything else exactly 0
    for (let ch = 0; ch < 4; ch++) {
      const k = 1 + Math.floor(rnd() * 3);
      for (let n = 0; n < k; n++) out[4 * Math.floor(rnd() * MAP * MAP) + ch] = rnd() < 0.5 ? 1 : range(rnd, 0.05, 1);
    }
  }
  return out;
}

describe('macrocells: the cell bound is conservative (ρ ≤ bound of the point\'s cell)', () => {
  it('≥ 5000 random points over random maps, volumes, layers, time/advection, texelsPerCell ∈ {1,2,4}, altitudeSlices ∈ {1,4,8}', () => {
    const rnd = mulberry32(20250611);
    const KINDS = ['dense', 'sparse', 'sparse', 'ones', 'halfDead'];
    let points = 0, positive = 0, cases = 0, worst = -Infinity;
    const failures = [];
    for (const texelsPerCell of TPC) for (const altitudeSlices of SLICES) for (let rep = 0; rep < 12; rep++) {
      const kind = KINDS[rep % KINDS.length];
      const layers = randomLayers(rnd);
      const A = () => range(rnd, -110, 110);   // |A| ≤ 200
      const time = rep % 4 === 0 ? 0 : range(rnd, 0, rep % 4 === 1 ? 30 : 5000);
      const origin = [range(rnd, -30000, 30000), range(rnd, -30000, 30000)];
      const extent = [range(rnd, 2000, 40000), range(rnd, 2000, 40000)];
      const config = normalized(rawConfig({ layers, advection: [A(), A(), A()], time, origin, extent, texelsPerCell, altitudeSlices }));
      const density = config.medium.density;
      const data = { weatherMap: randomMap(rnd, kind), shape: randomVolume(rnd), detail: randomVolume(rnd) };
      const rho = weatherDensitySampler(density, data);
      const { layout, majorants: bounds } = buildMacrocellsCPU(density, config.march, data.weatherMap);
      expect(bounds.length).toBe(layout.cells[0] * layout.cells[1] * layout.cells[2]);
      const [lo, hi] = layout.altitude;
      const nonZero = [];
      for (let t = 0; t < MAP * MAP; t++) for (let ch = 0; ch < 4; ch++) if (data.weatherMap[4 * t + ch] > 0) nonZero.push(t);
      cases++;
      for (let k = 0; k < 64; k++) {
        let x, y;
        if (kind === 'sparse' && k % 2 === 0 && nonZero.length) {
          // near a non-zero texel (at its advected position), in some far-away tile
          const t = nonZero[Math.floor(rnd() * nonZero.length)], L = density.layers[Math.floor(rnd() * density.layers.length)];
          const off = weatherOffset(density, L);
          const tx = t % MAP, ty = Math.floor(t / MAP);
          x = origin[0] + off[0] + ((tx + 0.5 + range(rnd, -2, 2)) / MAP) * extent[0] + Math.round(range(rnd, -8, 8)) * extent[0];
          y = origin[1] + off[1] + ((ty + 0.5 + range(rnd, -2, 2)) / MAP) * extent[1] + Math.round(range(rnd, -8, 8)) * extent[1];
        } else {
          x = range(rnd, -250000, 250000); y = range(rnd, -250000, 250000);
        }
        // altitude: uniform, or exactly on a slice boundary / the range ends
        const h = k % 6 === 5 ? lo + Math.floor(rnd() * (altitudeSlices + 1)) * layout.sliceHeight : range(rnd, lo, hi);
        const p = [x, y, Math.min(hi, Math.max(lo, h))];
        const [i, j, l] = cellOf(layout, p);
        const b = bounds[i + layout.cells[0] * (j + layout.cells[1] * l)], r = rho(p);
        points++;
        if (r > 0) positive++;
        worst = Math.max(worst, r - b);
        if (!(r <= b + 1e-9)) failures.push({ p, cell: [i, j, l], rho: r, bound: b, texelsPerCell, altitudeSlices, kind, time });
      }
    }
    expect(failures.slice(0, 5)).toEqual([]);
    expect(cases).toBe(TPC.length * SLICES.length * 12);
    expect(points).toBeGreaterThanOrEqual(5000);
    expect(positive).toBeGreaterThan(points / 10);   // not vacuous: many points carry density
    expect(worst).toBeLessThanOrEqual(1e-9);
  });

  it('the bound also holds on a fine sweep around an isolated texel (every texel-sized neighbourhood, moving weather)', () => {
    const rnd = mulberry32(7);
    let points = 0, positive = 0;
    for (const texelsPerCell of TPC) {
      const layer = randomLayer(rnd, 'r', 1500, 2100);
      layer.coverage = 1; layer.precipitation = 0.5; layer.cloudType = 0; layer.erosion = 0;
      const config = normalized(rawConfig({ layers: [layer], advection: [13.7, -9.1, 0], time: 123.4, texelsPerCell, altitudeSlices: 4 }));
      const density = config.medium.density;
      const map = new Float32Array(MAP * MAP * 4);
      map[4 * (5 + MAP * 11)] = 1;
      const data = { weatherMap: map, shape: new Float32Array(N ** 3).fill(1), detail: new Float32Array(N ** 3) };
      const rho = weatherDensitySampler(density, data);
      const { layout, majorants: bounds } = buildMacrocellsCPU(density, config.march, map);
      const tw = 16000 / MAP;
      const off = weatherOffset(density, density.layers[0]);
      const cy = off[1] + 11.5 * tw - 32000;   // the texel's advected centre row, two tiles down
      for (let a = -6; a <= 16 * 6; a++) for (let c = -4; c <= 4; c++) {
        const x = a * tw / 6 - 16000, y = cy + (c * tw) / 3;
        for (const h of [1500, 1620, 1800, 1950, 2099]) {
          const p = [x + (tw / 6) * rnd(), y, h];
          const [i, j, l] = cellOf(layout, p), r = rho(p);
          points++; if (r > 0) positive++;
          expect(r).toBeLessThanOrEqual(bounds[i + layout.cells[0] * (j + layout.cells[1] * l)] + 1e-9);
        }
      }
    }
    expect(points).toBeGreaterThan(12000);
    expect(positive).toBeGreaterThan(500);
  });
});

describe('macrocells: a grid built for a time window bounds every time in it', () => {
  it('random points at random times inside [t0, t0 + window] stay under the grid built at t0; outside the window they need not', () => {
    const rnd = mulberry32(4242);
    let points = 0, positive = 0, outsideViolations = 0;
    for (let rep = 0; rep < 24; rep++) {
      const layers = randomLayers(rnd);
      const t0 = rep % 3 === 0 ? 0 : range(rnd, 0, 1e6);     // large clocks too: the shift is reduced in float64
      const config = normalized(rawConfig({ layers, advection: [range(rnd, -100, 100), range(rnd, -100, 100), 0], time: t0, texelsPerCell: 1 + (rep % 2), altitudeSlices: 4 }));
      const density = config.medium.density;
      const map = randomMap(rnd, rep % 2 ? 'sparse' : 'dense');
      const data = { weatherMap: map, shape: new Float32Array(N ** 3).fill(1), detail: new Float32Array(N ** 3) };
      const win = majorantWindow(density, 2);
      expect(win).toBeGreaterThan(0);
      const { layout, majorants: bounds } = buildMacrocellsCPU(density, config.march, map, [t0, t0 + win]);
      const [lo, hi] = layout.altitude;
      for (let k = 0; k < 200; k++) {
        const t = t0 + rnd() * win, rho = weatherDensitySampler({ ...density, time: t }, data);
        const p = [range(rnd, -40000, 40000), range(rnd, -40000, 40000), range(rnd, lo, hi)];
        const [i, j, l] = cellOf(layout, p), r = rho(p);
        points++; if (r > 0) positive++;
        expect(r).toBeLessThanOrEqual(bounds[i + layout.cells[0] * (j + layout.cells[1] * l)] + 1e-9);
        // far outside the window the weather has moved on: the same grid is not a bound there
        const late = weatherDensitySampler({ ...density, time: t0 + 50 * win + rnd() * win }, data)(p);
        if (late > bounds[i + layout.cells[0] * (j + layout.cells[1] * l)] + 1e-9) outsideViolations++;
      }
    }
    expect(points).toBe(24 * 200);
    expect(positive).toBeGreaterThan(points / 10);
    expect(outsideViolations).toBeGreaterThan(0);   // the window is what makes the grid conservative
  });
});

describe('macrocells: empty and single-texel maps', () => {
  const layer = { channel: 'r', base: 1500, top: 2100, profile: { rampUp: 0.2, rampDown: 0.4 }, cloudType: 0.7, coverage: 1,
    shapeScale: 3000, detailScale: 700, erosion: 0.6, densityScale: 1, precipitation: 0.3, anvilBias: 0.5 };

  it('an exactly-empty map gives an all-zero grid (every texelsPerCell / altitudeSlices, moving weather)', () => {
    for (const texelsPerCell of TPC) for (const altitudeSlices of SLICES) for (const time of [0, 777]) {
      const config = normalized(rawConfig({ layers: [layer], advection: [6, 2, 0], time, texelsPerCell, altitudeSlices }));
      const { layout, majorants: bounds } = buildMacrocellsCPU(config.medium.density, config.march, new Float32Array(MAP * MAP * 4));
      expect(layout.cells).toEqual([MAP / texelsPerCell, MAP / texelsPerCell, altitudeSlices]);
      expect(bounds.every((b) => b === 0)).toBe(true);
      expect(occupiedCellFraction(bounds)).toBe(0);
    }
  });

  it('a map with data only in an unused channel gives an all-zero grid', () => {
    const map = new Float32Array(MAP * MAP * 4);
    for (let t = 0; t < MAP * MAP; t++) map[4 * t + 1] = 1;   // g; the layer reads r
    const config = normalized(rawConfig({ layers: [layer] }));
    expect(buildMacrocellsCPU(config.medium.density, config.march, map).majorants.every((b) => b === 0)).toBe(true);
  });

  // Per axis, a cell's texel range (bilinear footprint dilated by one texel) spans texelsPerCell + 4
  // texels, so one texel lights exactly (texelsPerCell + 4) / texelsPerCell cells per axis (for
  // texelsPerCell dividing 4): 5×5, 3×3 and 2×2 cells per slice, for any sub-texel weather offset.
  const footprint = { 1: 25, 2: 9, 4: 4 };

  it('one non-zero texel lights only cells near it: the count per slice is small and the cells surround the texel', () => {
    const rnd = mulberry32(99);
    for (const texelsPerCell of TPC) for (const time of [0, 0, 41.3, 2500]) {
      const tx = Math.floor(rnd() * MAP), ty = Math.floor(rnd() * MAP);
      const map = new Float32Array(MAP * MAP * 4);
      map[4 * (tx + MAP * ty)] = range(rnd, 0.1, 1);
      const config = normalized(rawConfig({ layers: [layer], advection: [6, -2, 0], time, texelsPerCell, altitudeSlices: 4 }));
      const density = config.medium.density;
      const { layout, majorants: bounds } = buildMacrocellsCPU(density, config.march, map);
      const [cx, cy, cz] = layout.cells;
      const off = weatherOffset(density, density.layers[0]);
      expect(off).toEqual([6 * time, -2 * time]);
      const texel = [layout.extent[0] / MAP, layout.extent[1] / MAP];
      // world position of the texel centre after advection, wrapped to the base tile
      const centre = [mod(layout.origin[0] + off[0] + (tx + 0.5) * texel[0], layout.extent[0]), mod(layout.origin[1] + off[1] + (ty + 0.5) * texel[1], layout.extent[1])];
      for (let l = 0; l < cz; l++) {
        let count = 0;
        for (let j = 0; j < cy; j++) for (let i = 0; i < cx; i++) {
          if (!(bounds[i + cx * (j + cy * l)] > 0)) continue;
          count++;
          // periodic distance from the texel centre to the cell's span ≤ 2 texels per axis
          for (const [k, idx] of [[0, i], [1, j]]) {
            const s0 = idx * layout.cellSize[k], s1 = s0 + layout.cellSize[k], E = layout.extent[k];
            const d = Math.min(...[-1, 0, 1].map((w) => { const c = centre[k] + w * E; return c < s0 ? s0 - c : c > s1 ? c - s1 : 0; }));
            expect(d).toBeLessThanOrEqual(2 * texel[k] + 1e-6);
          }
        }
        expect(count).toBeGreaterThanOrEqual(1);
        expect(count).toBe(footprint[texelsPerCell]);
        if (texelsPerCell === 1 && time === 0) expect(count).toBeLessThanOrEqual(25);
      }
    }
  });

  it('the lit cells are exactly those whose dilated texel range holds the texel (texelRange, wrapped)', () => {
    const map = new Float32Array(MAP * MAP * 4);
    const tx = 0, ty = 15;   // at the tile edges: exercises the wrap
    map[4 * (tx + MAP * ty)] = 1;
    for (const texelsPerCell of TPC) {
      const config = normalized(rawConfig({ layers: [layer], advection: [3.3, 1.1, 0], time: 100, texelsPerCell, altitudeSlices: 1 }));
      const density = config.medium.density, layout = macrocellLayout(density, config.march);
      const { majorants: bounds } = buildMacrocellsCPU(density, config.march, map);
      const holds = (idx, k, t) => {
        const [a, b] = texelRange(idx / layout.cells[k], (idx + 1) / layout.cells[k], weatherShiftRange(density, density.layers[0], [density.time, density.time])[k], MAP);
        for (let u = a; u <= b; u++) if (mod(u, MAP) === t) return true;
        return false;
      };
      for (let j = 0; j < layout.cells[1]; j++) for (let i = 0; i < layout.cells[0]; i++) {
        expect(bounds[i + layout.cells[0] * j] > 0).toBe(holds(i, 0, tx) && holds(j, 1, ty));
        expect(bounds[i + layout.cells[0] * j]).toBe(Math.fround(cellMajorant(density, layout, map, i, j, 0)));
      }
    }
  });
});

describe('macrocells: cellOf', () => {
  const config = normalized(rawConfig({
    layers: [{ channel: 'r', base: 1500, top: 2100, shapeScale: 3000, detailScale: 700 }, { channel: 'g', base: 3000, top: 3800, shapeScale: 3000, detailScale: 700 }],
    origin: [-1234.5, 987.25], extent: [16000, 12000], texelsPerCell: 2, altitudeSlices: 8,
  }));
  const layout = macrocellLayout(config.medium.density, config.march);

  it('layout spans the occupied altitude range and tiles the weather-map tile', () => {
    expect(layout.altitude).toEqual([1500, 3800]);
    expect(layout.cells).toEqual([8, 8, 8]);
    expect(layout.cellSize).toEqual([2000, 1500]);
    expect(layout.sliceHeight).toBeCloseTo(2300 / 8, 12);
  });

  it('is periodic horizontally: p and p + k·extent share i, j (including far negative coordinates)', () => {
    const rnd = mulberry32(3);
    let checked = 0;
    for (let n = 0; n < 2000; n++) {
      const p = [range(rnd, -1e5, 1e5), range(rnd, -1e5, 1e5), range(rnd, 1500, 3800)];
      // skip points within 1e-6 cell of a cell boundary (floating-point rounding of the shift)
      const fx = (p[0] - layout.origin[0]) / layout.cellSize[0], fy = (p[1] - layout.origin[1]) / layout.cellSize[1];
      if (Math.abs(fx - Math.round(fx)) < 1e-6 || Math.abs(fy - Math.round(fy)) < 1e-6) continue;
      const c = cellOf(layout, p);
      expect(c[0]).toBeGreaterThanOrEqual(0); expect(c[0]).toBeLessThan(layout.cells[0]);
      expect(c[1]).toBeGreaterThanOrEqual(0); expect(c[1]).toBeLessThan(layout.cells[1]);
      for (const [kx, ky] of [[1, 0], [0, 1], [-1, -1], [-7, 3], [12, -20]]) {
        const q = cellOf(layout, [p[0] + kx * layout.extent[0], p[1] + ky * layout.extent[1], p[2]]);
        expect(q).toEqual(c);
      }
      // and matches the direct index within the base tile
      expect(c[0]).toBe(mod(Math.floor(fx), layout.cells[0]));
      expect(c[1]).toBe(mod(Math.floor(fy), layout.cells[1]));
      checked++;
    }
    expect(checked).toBeGreaterThan(1900);
  });

  it('clamps vertically: below the range → slice 0, above (and at the top) → the last slice', () => {
    for (const h of [-1e6, 0, 1499.999, 1500]) expect(cellOf(layout, [10, 20, h])[2]).toBe(0);
    for (const h of [3800, 3800.001, 9000, 1e9]) expect(cellOf(layout, [10, 20, h])[2]).toBe(layout.cells[2] - 1);
    for (let l = 0; l < layout.cells[2]; l++) {
      const h = layout.altitude[0] + (l + 0.5) * layout.sliceHeight;
      expect(cellOf(layout, [10, 20, h])[2]).toBe(l);
    }
    // clamping leaves i, j alone
    expect(cellOf(layout, [10, 20, -5]).slice(0, 2)).toEqual(cellOf(layout, [10, 20, 2000]).slice(0, 2));
  });

  it('uses the shell axes: a Y-up slab indexes altitude by y and the tile by (x, z)', () => {
    const raw = rawConfig({ layers: [{ channel: 'r', base: 1500, top: 2100, shapeScale: 3000, detailScale: 700 }], texelsPerCell: 1, altitudeSlices: 4 });
    raw.medium.density.shell = { kind: 'slab', up: 'y' };
    raw.camera.position = [0, 900, 0]; raw.camera.target = [8000, 2300, 2500]; raw.camera.up = [0, 1, 0];
    const yl = macrocellLayout(normalized(raw).medium.density, normalized(raw).march);
    expect(yl.axes).toEqual({ up: 1, h: [0, 2] });
    const c = cellOf(yl, [1500, 1600, 4100]);
    expect(c).toEqual([Math.floor(1500 / 1000), Math.floor(4100 / 1000), 0]);
  });
});

describe('route selection: chooseEmptySpaceSkipping / occupiedCellFraction', () => {
  it('macrocells strictly below the occupancy limit, altitudeIntervals at and above it', () => {
    expect(MACROCELL_OCCUPANCY_LIMIT).toBeGreaterThan(0);
    expect(MACROCELL_OCCUPANCY_LIMIT).toBeLessThan(1);
    for (const f of [0, 0.1, 0.5, MACROCELL_OCCUPANCY_LIMIT - 1e-9]) expect(chooseEmptySpaceSkipping({ occupiedCellFraction: f })).toBe('macrocells');
    for (const f of [MACROCELL_OCCUPANCY_LIMIT, MACROCELL_OCCUPANCY_LIMIT + 1e-9, 0.95, 1]) expect(chooseEmptySpaceSkipping({ occupiedCellFraction: f })).toBe('altitudeIntervals');
  });

  it('occupiedCellFraction counts bounds > 0 (zeros and negatives are empty)', () => {
    expect(occupiedCellFraction(new Float32Array([0, 0, 0, 0]))).toBe(0);
    expect(occupiedCellFraction(new Float32Array([1, 0, 0, 0]))).toBe(0.25);
    expect(occupiedCellFraction(new Float32Array([1e-30, 0.5, 0, 3]))).toBe(0.75);
    expect(occupiedCellFraction(new Float32Array([-1, 0, 2, 2]))).toBe(0.5);
    expect(occupiedCellFraction([2, 2])).toBe(1);
    const rnd = mulberry32(12);
    for (let n = 0; n < 50; n++) {
      const b = Float32Array.from({ length: 1 + Math.floor(rnd() * 200) }, () => (rnd() < 0.4 ? 0 : rnd()));
      expect(occupiedCellFraction(b)).toBeCloseTo(b.filter((v) => v > 0).length / b.length, 14);
    }
  });

  it('end to end: an empty grid selects macrocells, an all-ones map selects altitudeIntervals', () => {
    const config = normalized(rawConfig({ layers: [{ channel: 'r', base: 1500, top: 2100, shapeScale: 3000, detailScale: 700 }] }));
    const d = config.medium.density;
    const empty = buildMacrocellsCPU(d, config.march, new Float32Array(MAP * MAP * 4)).majorants;
    const full = buildMacrocellsCPU(d, config.march, new Float32Array(MAP * MAP * 4).fill(1)).majorants;
    expect(chooseEmptySpaceSkipping({ occupiedCellFraction: occupiedCellFraction(empty) })).toBe('macrocells');
    expect(occupiedCellFraction(full)).toBe(1);
    expect(chooseEmptySpaceSkipping({ occupiedCellFraction: occupiedCellFraction(full) })).toBe('altitudeIntervals');
  });
});

describe('profileMajorant', () => {
  it('≥ the profile P(hn) for random hn in [hn0, hn1] (random ramps, including zero ramps)', () => {
    const rnd = mulberry32(555);
    let samples = 0;
    for (let c = 0; c < 200; c++) {
      let rampUp = [0, 1e-5, 1, rnd()][c % 4] ?? rnd(), rampDown = c % 5 === 0 ? 0 : rnd();
      if (rampUp + rampDown > 1) rampDown = 1 - rampUp;
      const L = { profile: { rampUp, rampDown } };
      const a = rnd(), b = rnd();
      const hn0 = c % 7 === 0 ? 0 : Math.min(a, b), hn1 = c % 11 === 0 ? 1 : Math.max(a, b);
      const B = profileMajorant(L, hn0, hn1);
      expect(B).toBeGreaterThanOrEqual(0);
      expect(B).toBeLessThanOrEqual(1);
      for (let k = 0; k < 1000; k++) {
        const hn = k === 0 ? hn0 : k === 1 ? hn1 : hn0 + rnd() * (hn1 - hn0);
        const P = profile(L, hn);
        if (!(P <= B + 1e-15)) throw new Error(`profileMajorant(${JSON.stringify(L.profile)}, ${hn0}, ${hn1}) = ${B} < P(${hn}) = ${P}`);
        samples++;
      }
    }
    expect(samples).toBe(200 * 1000);
  });

  it('is tight at a point: profileMajorant(L, h, h) = min(rise(h), fall(h)) ≥ P(h), equal on the plateau', () => {
    const L = { profile: { rampUp: 0.2, rampDown: 0.4 } };
    for (const h of [0.2, 0.3, 0.6]) { expect(profileMajorant(L, h, h)).toBe(1); expect(profile(L, h)).toBe(1); }
    expect(profileMajorant(L, 0, 0)).toBe(0);
    expect(profileMajorant(L, 1, 1)).toBe(0);
    expect(profileMajorant(L, 0, 1)).toBe(1);
  });
});
