// The cloud shadow product's layout (shadow/shadowLayout.js) and the CloudShadowMap cadence: columns
// start on the top plane and run along the sun ray, shadowCoordinates inverts columnPoint, cascade
// centres snap to whole texels around the camera's top-plane projection, the byte count, and which
// cascade kernels each update() dispatches (fake renderer; the TSL kernels build in Node).
import { describe, it, expect } from 'vitest';
import { readFileSync } from 'node:fs';
import { float } from 'three/tsl';
import { validateCloudConfig } from '../examples/webgpu-weather-volume-clouds/config/index.js';
import { mulberry32 } from '../examples/webgpu-weather-volume-clouds/noise/blueNoise.js';
import { shadowLayout, shadowCoordinates, columnPoint, shadowBytes } from '../examples/webgpu-weather-volume-clouds/shadow/shadowLayout.js';
import { CloudShadowMap } from '../examples/webgpu-weather-volume-clouds/shadow/CloudShadowMap.js';
import { CloudState } from '../examples/webgpu-weather-volume-clouds/state/CloudState.js';

const FIXTURE = JSON.parse(readFileSync(new URL('../validation/fixtures/weather-coverage-30.json', import.meta.url), 'utf8'));
const range = (rnd, lo, hi) => lo + rnd() * (hi - lo);

/** Normalized config from the weather-coverage-30 fixture with a shadow map; `up` 'y' swaps to a Y-up slab. */
function config({ shadow = {}, sun, camera, up = 'z', layers } = {}) {
  const raw = structuredClone(FIXTURE);
  raw.shadow = { mode: 'map', ...shadow };
  if (sun) raw.sun.directionToSun = sun;
  if (layers) raw.medium.density.layers = layers;
  if (up === 'y') {
    raw.medium.density.shell = { kind: 'slab', up: 'y' };
    raw.camera.up = [0, 1, 0];
    const [x, y, z] = raw.camera.position; raw.camera.position = [x, z, y];
    const [tx, ty, tz] = raw.camera.target; raw.camera.target = [tx, tz, ty];
    if (!sun) { const [a, b, c] = raw.sun.directionToSun; raw.sun.directionToSun = [a, c, b]; }
  }
  if (camera) { raw.camera.position = camera; raw.camera.target = camera.map((v, i) => v + [1000, 700, 300][i]); }
  const r = validateCloudConfig(raw, {});
  if (!r.ok) throw new Error('config rejected: ' + r.errors.map((e) => `${e.path}: ${e.message}`).join('; '));
  return r.normalized;
}

const sub = (a, b) => a.map((v, i) => v - b[i]);
const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
const norm = (a) => Math.hypot(...a);
const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];

/** Random sun above the horizon (up component ≥ 0.05, so shadowLayout's 1e-3 clamp is inactive) in the given up axis. */
function randomSun(rnd, upAxis) {
  const h = [range(rnd, -1, 1), range(rnd, -1, 1)], u = range(rnd, 0.05, 1);
  return upAxis === 1 ? [h[0], u, h[1]] : [h[0], h[1], u];
}

const TWO_LAYERS = [
  { channel: 'r', base: 1500, top: 2100, shapeScale: 3000, detailScale: 700 },
  { channel: 'g', base: 3000, top: 4200, shapeScale: 3000, detailScale: 700 },
];

describe('shadowLayout: columns', () => {
  for (const up of ['z', 'y']) {
    it(`columnPoint(w = 0) is on the top plane and columnPoint(w) lies on the sun ray at altitude top − w·(top − bottom) (${up}-up)`, () => {
      const rnd = mulberry32(up === 'z' ? 1 : 2);
      for (let n = 0; n < 40; n++) {
        const upAxis = up === 'y' ? 1 : 2;
        const cfg = config({ up, sun: randomSun(rnd, upAxis), layers: n % 2 ? TWO_LAYERS : undefined,
          shadow: { cascades: 2, extents: [range(rnd, 500, 3000), range(rnd, 4000, 20000)], resolution: 32, slices: 8 } });
        const L = shadowLayout(cfg), sun = cfg.sun.directionToSun;
        expect(L.axes.up).toBe(upAxis);
        expect(L.top).toBe(n % 2 ? 4200 : 2100);
        expect(L.bottom).toBe(1500);
        expect(L.sunUp).toBe(sun[upAxis]);
        for (let k = 0; k < 20; k++) {
          const c = Math.floor(rnd() * L.cascades.length), a = Math.floor(rnd() * L.res), b = Math.floor(rnd() * L.res);
          const p0 = columnPoint(L, sun, c, a, b, 0);
          expect(p0[upAxis]).toBe(L.top);
          // the column's texel centre on the top plane
          const { centre, halfWidth } = L.cascades[c], texel = (2 * halfWidth) / L.res;
          expect(p0[L.axes.h[0]]).toBeCloseTo(centre[0] - halfWidth + (a + 0.5) * texel, 6);
          expect(p0[L.axes.h[1]]).toBeCloseTo(centre[1] - halfWidth + (b + 0.5) * texel, 6);
          for (const w of [1e-6, rnd(), rnd(), 0.5, 1]) {
            const p = columnPoint(L, sun, c, a, b, w), d = sub(p, p0);
            expect(p[upAxis]).toBeCloseTo(L.top - w * (L.top - L.bottom), 6);
            // collinear with the sun direction, and below the top plane (away from the sun)
            expect(norm(cross(d, sun))).toBeLessThanOrEqual(1e-9 * Math.max(1, norm(d)));
            expect(dot(d, sun)).toBeLessThanOrEqual(0);
            // distance along the ray = depth / sunUp
            expect(norm(d)).toBeCloseTo((w * (L.top - L.bottom)) / L.sunUp, 6);
          }
        }
      }
    });
  }

  it('shadowCoordinates(columnPoint(c, a, b, w)) returns the column\'s top-plane position and w (1e-6 m)', () => {
    const rnd = mulberry32(17);
    let checked = 0;
    for (const up of ['z', 'y']) for (let n = 0; n < 40; n++) {
      const upAxis = up === 'y' ? 1 : 2;
      const cfg = config({ up, sun: randomSun(rnd, upAxis), layers: n % 3 ? TWO_LAYERS : undefined,
        shadow: { cascades: 3, extents: [2000, 6000, 18000], resolution: 64, slices: 16 } });
      const L = shadowLayout(cfg), sun = cfg.sun.directionToSun;
      for (let k = 0; k < 30; k++) {
        const c = k % 3, a = Math.floor(rnd() * L.res), b = Math.floor(rnd() * L.res);
        const p0 = columnPoint(L, sun, c, a, b, 0);
        for (const w of [0, rnd(), 1, (1 + Math.floor(rnd() * (L.slices - 1))) / (L.slices - 1)]) {
          const q = shadowCoordinates(L, sun, columnPoint(L, sun, c, a, b, w));
          expect(Math.abs(q.x0 - p0[L.axes.h[0]])).toBeLessThan(1e-6);
          expect(Math.abs(q.x1 - p0[L.axes.h[1]])).toBeLessThan(1e-6);
          expect(Math.abs(q.w - w)).toBeLessThan(1e-9);
          checked++;
        }
      }
    }
    expect(checked).toBe(2 * 40 * 30 * 4);
  });

  it('shadowCoordinates clamps w to [0, 1] outside the occupied altitude range but keeps the sun-ray entry point', () => {
    const cfg = config({ layers: TWO_LAYERS }), L = shadowLayout(cfg), sun = cfg.sun.directionToSun;
    const above = shadowCoordinates(L, sun, [100, 200, 5000]), below = shadowCoordinates(L, sun, [100, 200, 0]);
    expect(above.w).toBe(0);
    expect(below.w).toBe(1);
    // the entry point is still along the sun ray: p + s·(top − h)/s_up
    expect(below.x0).toBeCloseTo(100 + sun[0] * (L.top / L.sunUp), 9);
    expect(below.x1).toBeCloseTo(200 + sun[1] * (L.top / L.sunUp), 9);
  });
});

describe('shadowLayout: cascades', () => {
  it('centres are snapped to whole texels and hold the camera\'s top-plane sun projection within one texel', () => {
    const rnd = mulberry32(4242);
    for (const up of ['z', 'y']) for (let n = 0; n < 150; n++) {
      const upAxis = up === 'y' ? 1 : 2, h = up === 'y' ? [0, 2] : [0, 1];
      const camera = [0, 0, 0];
      camera[h[0]] = range(rnd, -60000, 60000); camera[h[1]] = range(rnd, -60000, 60000); camera[upAxis] = range(rnd, 0, 8000);
      const res = 2 ** (3 + Math.floor(rnd() * 6));
      const extents = [range(rnd, 100, 3000), range(rnd, 3001, 9000), range(rnd, 9001, 40000)];
      const cfg = config({ up, camera, sun: randomSun(rnd, upAxis), layers: n % 2 ? TWO_LAYERS : undefined,
        shadow: { cascades: 3, extents, resolution: res, slices: 8 } });
      const L = shadowLayout(cfg), s = cfg.sun.directionToSun, cam = cfg.camera.position;
      expect(L.cascades.map((c) => c.halfWidth)).toEqual(extents);
      // the camera's projection along the sun onto the top plane (above or below it)
      const along = (L.top - cam[upAxis]) / s[upAxis];
      const proj = [cam[h[0]] + s[h[0]] * along, cam[h[1]] + s[h[1]] * along];
      for (const { centre, halfWidth } of L.cascades) {
        const texel = (2 * halfWidth) / res;
        for (let k = 0; k < 2; k++) {
          const q = centre[k] / texel;
          expect(Math.abs(q - Math.round(q))).toBeLessThan(1e-9);
          expect(Math.abs(centre[k] - proj[k])).toBeLessThanOrEqual(0.5 * texel * (1 + 1e-12) + 1e-9);
        }
      }
    }
  });

  it('centres do not swim: moving the camera by less than half a texel along the top plane keeps every snapped centre', () => {
    const base = config({ camera: [1234.5, -777.25, 900], shadow: { resolution: 64 } });
    const L0 = shadowLayout(base);
    const along = (L0.top - 900) / base.sun.directionToSun[2];
    const proj = [1234.5 + base.sun.directionToSun[0] * along, -777.25 + base.sun.directionToSun[1] * along];
    // room inside every cascade's snap cell
    const slack = L0.cascades.flatMap(({ halfWidth }) => {
      const texel = (2 * halfWidth) / L0.res;
      return proj.map((v) => texel / 2 - Math.abs(v - Math.round(v / texel) * texel));
    });
    const move = Math.min(...slack) * 0.9;
    expect(move).toBeGreaterThan(1e-3);
    const L1 = shadowLayout(config({ camera: [1234.5 + move, -777.25 - move, 900], shadow: { resolution: 64 } }));
    expect(L1.cascades.map((c) => c.centre)).toEqual(L0.cascades.map((c) => c.centre));
    expect(L1.cascades.length).toBe(2);
  });

  it('shadowBytes = cascades × res² × slices × 4', () => {
    for (const [cascades, extents, resolution, slices] of [[1, [5000], 8, 2], [2, [3000, 12000], 128, 32], [3, [1000, 4000, 16000], 256, 64], [4, [1, 2, 3, 4], 2048, 256]]) {
      const L = shadowLayout(config({ shadow: { cascades, extents, resolution, slices } }));
      expect(L.res).toBe(resolution);
      expect(L.slices).toBe(slices);
      expect(shadowBytes(L)).toBe(cascades * resolution * resolution * slices * 4);
    }
    // the defaults: 2 × 128² × 32 × 4 = 4 MiB
    expect(shadowBytes(shadowLayout(config()))).toBe(4 * 1024 * 1024);
  });
});

describe('CloudShadowMap: cadence (fake renderer)', () => {
  const make = (shadow) => {
    const cfg = config({ shadow: { resolution: 16, slices: 4, substeps: 2, ...shadow } });
    const map = new CloudShadowMap(cfg, { sample: () => float(0) }, new CloudState(cfg));
    const calls = [];
    const renderer = { compute: (k) => calls.push(k) };
    const kernelIndex = (k) => map.cascades.findIndex((c) => c.kernel === k);
    return { map, calls, renderer, kernelIndex };
  };

  it('builds one distinct kernel and one res × res × slices texture per cascade', () => {
    const { map } = make({ cascades: 3, extents: [1000, 4000, 16000] });
    expect(map.cascades.length).toBe(3);
    const kernels = map.cascades.map((c) => c.kernel);
    expect(new Set(kernels).size).toBe(3);
    for (const c of map.cascades) {
      expect(c.kernel).toBeTruthy();
      expect([c.texture.image.width, c.texture.image.height, c.texture.image.depth]).toEqual([16, 16, 4]);
    }
    map.dispose();
  });

  it('"all": every update computes every cascade', () => {
    for (const [cascades, extents] of [[1, [5000]], [2, [3000, 12000]], [3, [1000, 4000, 16000]]]) {
      const { map, calls, renderer, kernelIndex } = make({ update: 'all', cascades, extents });
      for (let f = 0; f < 6; f++) {
        const before = calls.length;
        const which = map.update(renderer);
        expect(which).toEqual([...Array(cascades).keys()]);
        expect(calls.slice(before).map(kernelIndex)).toEqual([...Array(cascades).keys()]);
      }
      expect(calls.length).toBe(6 * cascades);
    }
  });

  // The fixture's wind is [6, 2, 0] m/s (6.32 m/s); at res 16 the cascades' texels are 375 m (±3 km) and 1500 m (±12 km).
  const WIND = Math.hypot(6, 2);
  const tick = (map, seconds) => { map.state.uniforms.time.value += seconds; };

  it('"roundRobin": the first update computes all cascades, then none while nothing moves', () => {
    const { map, calls, renderer, kernelIndex } = make({ update: 'roundRobin' });
    expect(map.update(renderer)).toEqual([0, 1]);
    expect(calls.map(kernelIndex)).toEqual([0, 1]);
    for (let f = 0; f < 6; f++) { expect(map.update(renderer)).toEqual([]); expect(map.lastRefreshed).toBe(0); }
    expect(calls.length).toBe(2);
    expect(map.lag).toEqual([0, 0]);
  });

  it('"roundRobin" while every cascade is out of date: one per update, the one built longest ago (cycling)', () => {
    const { map, calls, renderer, kernelIndex } = make({ update: 'roundRobin' });
    map.update(renderer);
    const seq = [];
    for (let f = 1; f <= 8; f++) {
      tick(map, 1000);                    // 6.3 km of drift: both cascades lag by more than a texel
      const before = calls.length, which = map.update(renderer);
      expect(which.length).toBe(1);
      expect(calls.length).toBe(before + 1);
      expect(kernelIndex(calls[before])).toBe(which[0]);
      seq.push(which[0]);
    }
    expect(seq).toEqual([0, 1, 0, 1, 0, 1, 0, 1]);
    for (let i = 0; i + 2 <= seq.length; i++) expect(new Set(seq.slice(i, i + 2)).size).toBe(2);
  });

  it('"roundRobin" with 3 cascades visits every cascade once per 3 updates while the clouds move fast', () => {
    const { map, renderer } = make({ update: 'roundRobin', cascades: 3, extents: [1000, 4000, 16000] });
    expect(map.update(renderer)).toEqual([0, 1, 2]);
    const seq = [];
    for (let f = 0; f < 9; f++) { tick(map, 2000); seq.push(...map.update(renderer)); }
    expect(seq).toEqual([0, 1, 2, 0, 1, 2, 0, 1, 2]);
  });

  it('"roundRobin" refreshes a cascade once the clouds drifted more than refreshTexels of its texels, not before', () => {
    const { map, renderer } = make({ update: 'roundRobin' });
    map.update(renderer);
    const fine = 0.125 * 375 / WIND;      // seconds of wind to an eighth of the fine texel
    tick(map, 0.9 * fine);
    expect(map.update(renderer)).toEqual([]);
    expect(map.lag[0]).toBeCloseTo(0.9 * 0.125, 9);
    expect(map.lag[1]).toBeCloseTo(0.9 * 0.125 / 4, 9);
    tick(map, 0.2 * fine);
    expect(map.update(renderer)).toEqual([0]);     // the fine cascade is out of date; the coarse one (texel 4×) is not
    expect(map.update(renderer)).toEqual([]);
    expect(map.lag[0]).toBe(0);
  });

  it('"roundRobin": refreshTexels 0 rebuilds whenever anything moved (the cadence before refreshTexels)', () => {
    const { map, renderer } = make({ update: 'roundRobin', refreshTexels: 0 });
    map.update(renderer);
    const seq = [];
    for (let f = 0; f < 4; f++) { tick(map, 0.01); seq.push(...map.update(renderer)); }
    expect(seq).toEqual([0, 1, 0, 1]);
  });

  it('"roundRobin": a turned sun, a coverage change and a displacement offset each make cascades out of date', () => {
    const { map, renderer } = make({ update: 'roundRobin' });
    map.update(renderer);
    const st = map.state, s = st.uniforms.directionToSun.value.toArray(), up = s[2];
    // the footprint shift at the bottom plane: |Δ(s_h/s_up)|·(top − bottom)
    const depth = map.geometry.top - map.geometry.bottom, dx = 0.5 * 0.125 * 375 / depth;   // half the tolerance of the fine cascade
    const turned = [s[0] + dx * up, s[1], up]; const n = Math.hypot(...turned);
    st.setSun(turned.map((v) => v / n), [3, 3, 3]);
    expect(map.update(renderer)).toEqual([]);
    expect(map.lag[0]).toBeGreaterThan(0.05); expect(map.lag[0]).toBeLessThan(0.125);
    st.setSun([0.6, 0.6, 0.52915], [3, 3, 3]);
    expect(map.update(renderer)).toEqual([0]); expect(map.update(renderer)).toEqual([1]); expect(map.update(renderer)).toEqual([]);
    st.uniforms.coverageScale.value = 1.1;
    expect(map.lag).toEqual([0, 0]);
    expect(map.update(renderer)).toEqual([0]); expect(map.lag).toEqual([Infinity, Infinity]);
    expect(map.update(renderer)).toEqual([1]); expect(map.update(renderer)).toEqual([]);
    st.displacementOffset = [500, 0, 0];
    expect(map.update(renderer)).toEqual([0]); expect(map.update(renderer)).toEqual([1]); expect(map.update(renderer)).toEqual([]);
  });

  it('"roundRobin": new weather-map data (its texture version) makes every cascade out of date', () => {
    const cfg = config({ shadow: { resolution: 16, slices: 4, substeps: 2, update: 'roundRobin' } });
    const weatherMap = { version: 0 };
    const map = new CloudShadowMap(cfg, { sample: () => float(0) }, new CloudState(cfg), weatherMap), renderer = { compute() {} };
    map.update(renderer);
    expect(map.update(renderer)).toEqual([]);
    weatherMap.version++;
    expect(map.update(renderer)).toEqual([0]); expect(map.update(renderer)).toEqual([1]); expect(map.update(renderer)).toEqual([]);
    map.dispose();
  });

  it('"roundRobin": refreshAll() rebuilds every cascade at the next update', () => {
    const { map, renderer } = make({ update: 'roundRobin' });
    map.update(renderer); map.update(renderer);
    map.refreshAll();
    expect(map.update(renderer)).toEqual([0, 1]);
  });

  it('fetchesPerCascade = res² × (slices − 1) × substeps', () => {
    for (const [resolution, slices, substeps] of [[16, 4, 2], [8, 2, 1], [32, 9, 5]]) {
      const { map } = make({ resolution, slices, substeps });
      expect(map.fetchesPerCascade).toBe(resolution * resolution * (slices - 1) * substeps);
    }
  });
});
