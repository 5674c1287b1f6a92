// Ray intervals through cloud shells (validation/reference/intervals.js) against brute force:
// sample points along the ray and check that every occupied sample lies in a returned segment and
// no gap / below-planet sample does.
import { describe, it, expect } from 'vitest';
import fc from 'fast-check';
import { raySphere, shellSegments, sunExitDistance, stepCounts } from '../validation/reference/intervals.js';
import { altitudeFn } from '../validation/reference/weather.js';

const unit = (v) => { const l = Math.hypot(...v); return v.map((x) => x / l); };
const at = (o, d, t) => [o[0] + t * d[0], o[1] + t * d[1], o[2] + t * d[2]];
const dbl = (min, max) => fc.double({ min, max, noNaN: true });
const dir3 = fc.tuple(dbl(-1, 1), dbl(-1, 1), dbl(-1, 1)).filter((v) => Math.hypot(...v) > 1e-3).map(unit);

const inSegments = (segs, t) => segs.some(([a, b]) => t >= a && t <= b);

/** Segments sorted, disjoint and non-empty; endpoints inside some band (±tol). */
function checkStructure(segs, bands, alt, o, d, tol) {
  for (let i = 0; i < segs.length; i++) {
    const [a, b] = segs[i];
    expect(b).toBeGreaterThan(a);
    if (i > 0) expect(a).toBeGreaterThanOrEqual(segs[i - 1][1]);
    for (const t of [a, b]) {
      const h = alt(at(o, d, t));
      const ok = bands.some(([lo, hi]) => h >= lo - tol * Math.max(1, Math.abs(lo)) && h <= hi + tol * Math.max(1, Math.abs(hi)));
      expect(ok, `segment endpoint t=${t} at altitude ${h} is in no band ${JSON.stringify(bands)}`).toBe(true);
    }
  }
}

/**
 * Brute force along [tMin, tMax]: samples clearly inside a band (and, for spheres, before the first
 * planet hit) are in some segment; samples clearly outside every band, or beyond the planet hit, are in none.
 */
function checkSamples(segs, bands, alt, o, d, tMin, tMax, { planetHit = Infinity, margin = 1e-3, count = 1000 } = {}) {
  let occupied = 0;
  const bad = [];
  for (let k = 0; k < count; k++) {
    const t = tMin + ((k + 0.5) / count) * (tMax - tMin);
    const h = alt(at(o, d, t));
    const inside = bands.some(([lo, hi]) => h > lo + margin && h < hi - margin);
    const outside = bands.every(([lo, hi]) => h < lo - margin || h > hi + margin);
    const tol = margin * Math.max(1, Math.abs(t)) * 1e-3;
    const seg = inSegments(segs, t);
    if (t > planetHit + tol) { if (seg) bad.push(`t=${t} beyond the planet hit ${planetHit} is in a segment`); continue; }
    if (Math.abs(t - planetHit) <= tol) continue;
    if (inside) { occupied++; if (!seg) bad.push(`occupied sample t=${t} (h=${h}) skipped`); }
    if (outside && seg) bad.push(`empty sample t=${t} (h=${h}) in a segment`);
  }
  expect(bad.slice(0, 5), `segments ${JSON.stringify(segs)}`).toEqual([]);
  return occupied;
}

describe('raySphere', () => {
  it('both roots lie on the sphere (relative 1e-6), and a miss returns an empty interval', () => {
    fc.assert(fc.property(fc.tuple(dbl(-100, 100), dbl(-100, 100), dbl(-100, 100)), dir3, fc.tuple(dbl(-50, 50), dbl(-50, 50), dbl(-50, 50)),
      dbl(0.1, 80), (o, d, c, r) => {
        const [t0, t1] = raySphere(o, d, c, r);
        // brute-force: the closest approach of the line to c decides hit or miss
        const oc = [o[0] - c[0], o[1] - c[1], o[2] - c[2]];
        const tc = -(oc[0] * d[0] + oc[1] * d[1] + oc[2] * d[2]);
        const dmin = Math.hypot(...at(oc, d, tc));
        if (dmin > r * (1 + 1e-9)) { expect(t1).toBeLessThan(t0); return; }
        if (dmin < r * (1 - 1e-9)) {
          expect(t1).toBeGreaterThanOrEqual(t0);
          for (const t of [t0, t1]) {
            const dist = Math.hypot(...at(oc, d, t));
            expect(Math.abs(dist - r) / r).toBeLessThan(1e-6);
          }
          // between the roots inside, outside beyond them
          expect(Math.hypot(...at(oc, d, (t0 + t1) / 2))).toBeLessThanOrEqual(r);
          const pad = Math.max(1e-3, (t1 - t0) * 0.01);
          expect(Math.hypot(...at(oc, d, t0 - pad))).toBeGreaterThan(r);
          expect(Math.hypot(...at(oc, d, t1 + pad))).toBeGreaterThan(r);
        }
      }), { seed: 1234, numRuns: 2000 });
  });
});

describe('shellSegments: slab', () => {
  const bandsArb = fc.tuple(dbl(-500, 2000), dbl(10, 800), dbl(10, 1500), dbl(10, 800))
    .map(([lo, w1, gap, w2]) => [[lo, lo + w1], [lo + w1 + gap, lo + w1 + gap + w2]]);

  for (const up of ['z', 'y']) {
    it(`random rays and two disjoint bands (up ${up}): structure and brute-force coverage`, () => {
      const shell = { kind: 'slab', up }, alt = altitudeFn(shell), u = up === 'z' ? 2 : 1;
      fc.assert(fc.property(bandsArb, fc.tuple(dbl(-5000, 5000), dbl(-5000, 5000), dbl(-1500, 5000)), dir3, dbl(0, 500), dbl(100, 20000),
        (bands, o, d, tMin, len) => {
          const tMax = tMin + len;
          const segs = shellSegments(shell, bands, o, d, tMin, tMax);
          checkStructure(segs, bands, alt, o, d, 1e-6);
          for (const [a, b] of segs) { expect(a).toBeGreaterThanOrEqual(tMin); expect(b).toBeLessThanOrEqual(tMax); }
          expect(segs.length).toBeLessThanOrEqual(2);
          checkSamples(segs, bands, alt, o, d, tMin, tMax, { margin: 1e-6 * (1 + Math.abs(bands[1][1])) + 1e-9 * len / Math.max(Math.abs(d[u]), 1e-12) });
        }), { seed: 4711, numRuns: 400 });
    });
  }

  it('rays parallel to the slab: inside a band → [tMin, tMax]; in the gap or outside → nothing', () => {
    const shell = { kind: 'slab', up: 'z' }, bands = [[1500, 2100], [3000, 3500]];
    const d = unit([0.6, -0.8, 0]);
    for (const [z, expected] of [[1800, [[5, 9000]]], [3200, [[5, 9000]]], [1500, [[5, 9000]]], [2500, []], [100, []], [4000, []]]) {
      const segs = shellSegments(shell, bands, [10, 20, z], d, 5, 9000);
      expect(segs, `z = ${z}`).toEqual(expected);
      checkSamples(segs, bands, altitudeFn(shell), [10, 20, z], d, 5, 9000);
    }
    // d_up = 0 with tMax = ∞ stays unbounded (the caller bounds it)
    expect(shellSegments(shell, bands, [0, 0, 1800], d, 0, Infinity)).toEqual([[0, Infinity]]);
  });

  it('a vertical ray up through both bands gives two segments at exactly the band altitudes', () => {
    const shell = { kind: 'slab', up: 'z' }, bands = [[1500, 2100], [3000, 3500]];
    expect(shellSegments(shell, bands, [0, 0, 0], [0, 0, 1], 0, 1e5)).toEqual([[1500, 2100], [3000, 3500]]);
    expect(shellSegments(shell, bands, [0, 0, 4000], [0, 0, -1], 0, 1e5)).toEqual([[500, 1000], [1900, 2500]]);
  });
});

describe('shellSegments: sphere shell (R = 6.36e6, band [1500, 2100])', () => {
  const R = 6.36e6, shell = { kind: 'sphere', planetRadius: R, planetCenter: [0, 0, -R] }, bands = [[1500, 2100]];
  const alt = altitudeFn(shell);
  const planetHit = (o, d) => { const [p0, p1] = raySphere(o, d, shell.planetCenter, R); return p1 > p0 && p0 > 0 ? p0 : Infinity; };
  const tol = 1e-6;

  it('camera below (2 m) looking up: one segment from altitude 1500 to 2100', () => {
    for (const elevDeg of [90, 60, 30, 10, 3]) {
      const e = (elevDeg * Math.PI) / 180, o = [0, 0, 2], d = [Math.cos(e), 0, Math.sin(e)];
      const segs = shellSegments(shell, bands, o, d, 0, 1e6);
      expect(segs.length, `elevation ${elevDeg}°`).toBe(1);
      expect(Math.abs(alt(at(o, d, segs[0][0])) - 1500)).toBeLessThan(1500 * tol);
      expect(Math.abs(alt(at(o, d, segs[0][1])) - 2100)).toBeLessThan(2100 * tol);
      checkStructure(segs, bands, alt, o, d, tol);
      expect(checkSamples(segs, bands, alt, o, d, 0, segs[0][1] * 1.5, { planetHit: planetHit(o, d) })).toBeGreaterThan(0);
    }
  });

  it('camera inside (1800 m) looking horizontally: the segment starts at tMin and leaves through the top', () => {
    const o = [0, 0, 1800], d = [1, 0, 0];
    for (const tMin of [0, 1]) {
      const segs = shellSegments(shell, bands, o, d, tMin, 1e6);
      expect(segs.length).toBe(1);
      expect(segs[0][0]).toBe(tMin);
      expect(Math.abs(alt(at(o, d, segs[0][1])) - 2100)).toBeLessThan(2100 * tol);
      expect(checkSamples(segs, bands, alt, o, d, tMin, 2e5, { planetHit: planetHit(o, d) })).toBeGreaterThan(0);
    }
  });

  it('camera above (4200 m) looking down steeply: top → bottom of the band, nothing beyond the planet', () => {
    for (const depDeg of [90, 60, 30]) {
      const e = (depDeg * Math.PI) / 180, o = [0, 0, 4200], d = [Math.cos(e), 0, -Math.sin(e)];
      const hit = planetHit(o, d);
      expect(Number.isFinite(hit)).toBe(true);
      const segs = shellSegments(shell, bands, o, d, 0, 1e7);
      expect(segs.length, `depression ${depDeg}°`).toBe(1);
      expect(Math.abs(alt(at(o, d, segs[0][0])) - 2100)).toBeLessThan(2100 * tol);
      expect(Math.abs(alt(at(o, d, segs[0][1])) - 1500)).toBeLessThan(1500 * tol);
      expect(segs[0][1]).toBeLessThan(hit);
      // samples past the planet hit (where the ray re-enters the band from inside the planet) are never in a segment
      checkSamples(segs, bands, alt, o, d, 0, 2.5 * hit + 5000, { planetHit: hit });
      const [, b1] = raySphere(o, d, shell.planetCenter, R + 1500);
      expect(inSegments(segs, b1 + 1)).toBe(false);
    }
  });

  it('camera above (4200 m), ray grazing the shell without touching the inner sphere: one segment through the shell', () => {
    const o = [0, 0, 4200];
    for (const hMin of [1600, 1800, 2050]) {
      const cos = (R + hMin) / (R + 4200), sin = Math.sqrt(1 - cos * cos), d = [cos, 0, -sin];
      expect(planetHit(o, d)).toBe(Infinity);
      const [b0, b1] = raySphere(o, d, shell.planetCenter, R + 1500);
      expect(b1 < b0).toBe(true);   // misses the inner sphere
      const segs = shellSegments(shell, bands, o, d, 0, 1e7);
      expect(segs.length, `closest altitude ${hMin}`).toBe(1);
      for (const t of segs[0]) expect(Math.abs(alt(at(o, d, t)) - 2100)).toBeLessThan(2100 * tol);
      const tc = (R + 4200) * sin;   // closest approach
      expect(Math.abs(alt(at(o, d, tc)) - hMin)).toBeLessThan(1e-3);
      expect(inSegments(segs, tc)).toBe(true);
      checkSamples(segs, bands, alt, o, d, 0, 2 * segs[0][1], { planetHit: Infinity });
    }
  });

  it('random rays from below, inside and above: brute-force coverage with the planet occluding', () => {
    fc.assert(fc.property(dbl(2, 6000), dir3, dbl(0, 100), (h, d, tMin) => {
      const o = [0, 0, h], tMax = 4e5;
      const segs = shellSegments(shell, bands, o, d, tMin, tMax);
      checkStructure(segs, bands, alt, o, d, tol);
      const hit = planetHit(o, d);
      for (const [, b] of segs) expect(b).toBeLessThanOrEqual(Math.min(hit, tMax));
      checkSamples(segs, bands, alt, o, d, tMin, tMax, { planetHit: hit, margin: 1e-2 });
    }), { seed: 2718, numRuns: 500 });
  });
});

describe('sunExitDistance', () => {
  const slab = { kind: 'slab', up: 'z' }, bands = [[1500, 2100], [3000, 3500]];

  it('slab, s_up > 0: (top − h)/s_up, capped', () => {
    fc.assert(fc.property(dbl(1400, 3600), dir3.filter((s) => s[2] > 1e-3), dbl(10, 1e5), (h, s, cap) => {
      const x = [123, -45, h];
      const expected = Math.min(Math.max((3500 - h) / s[2], 0), cap);
      expect(sunExitDistance(slab, bands, x, s, cap)).toBeCloseTo(expected, 9);
    }), { seed: 99, numRuns: 300 });
    expect(sunExitDistance(slab, bands, [0, 0, 1800], [0, 0, 1], 1e6)).toBe(1700);
    expect(sunExitDistance(slab, bands, [0, 0, 1800], unit([1, 0, 0.01]), 50)).toBe(50);
  });

  it('slab, s_up ≤ 0: the cap', () => {
    for (const s of [[1, 0, 0], unit([1, 0, -0.2]), [0, 0, -1]]) expect(sunExitDistance(slab, bands, [0, 0, 1800], s, 777)).toBe(777);
  });

  it('sphere: a sun ray that hits the planet is −1; an upward one reaches the top of the outermost band', () => {
    const R = 6.36e6, shell = { kind: 'sphere', planetRadius: R, planetCenter: [0, 0, -R] }, sb = [[1500, 2100]];
    expect(sunExitDistance(shell, sb, [0, 0, 1800], [0, 0, -1], 1e6)).toBe(-1);
    expect(sunExitDistance(shell, sb, [0, 0, 1800], unit([1, 0, -0.1]), 1e6)).toBe(-1);
    const s = unit([0.3, 0.2, 1]), x = [0, 0, 1800];
    const t = sunExitDistance(shell, sb, x, s, 1e6);
    expect(t).toBeGreaterThan(0);
    expect(Math.abs(altitudeFn(shell)(at(x, s, t)) - 2100)).toBeLessThan(1e-3);
    expect(sunExitDistance(shell, sb, x, s, 10)).toBe(10);
  });
});

describe('stepCounts', () => {
  it('a single segment gets exactly N steps', () => {
    fc.assert(fc.property(dbl(-1e4, 1e4), dbl(1e-3, 1e5), fc.integer({ min: 1, max: 4096 }), (a, len, N) => {
      expect(stepCounts([[a, a + len]], N)).toEqual([N]);
    }), { seed: 5, numRuns: 500 });
  });

  it('several segments: each ≥ 1 and N ≤ Σ ≤ N + number of segments', () => {
    const segsArb = fc.array(fc.tuple(dbl(0, 1e4), dbl(0, 5e3)), { minLength: 2, maxLength: 8 })
      .filter((s) => s.some(([, l]) => l > 1e-6))
      .map((s) => { let t = 0; return s.map(([gap, l]) => { const a = t + gap; t = a + l; return [a, t]; }); });
    fc.assert(fc.property(segsArb, fc.integer({ min: 1, max: 4096 }), (segs, N) => {
      const n = stepCounts(segs, N);
      expect(n.length).toBe(segs.length);
      for (const k of n) { expect(Number.isInteger(k)).toBe(true); expect(k).toBeGreaterThanOrEqual(1); }
      const sum = n.reduce((s, k) => s + k, 0);
      expect(sum).toBeGreaterThanOrEqual(N);
      expect(sum).toBeLessThanOrEqual(N + segs.length);
    }), { seed: 6, numRuns: 1000 });
  });

  it('zero total length gives zeros (and no segments gives none)', () => {
    expect(stepCounts([[3, 3], [5, 5]], 64)).toEqual([0, 0]);
    expect(stepCounts([[3, 3]], 64)).toEqual([0]);
    expect(stepCounts([], 64)).toEqual([]);
  });
});

describe('columnStretchesWeather (the column samples of the sky term and escape weight)', async () => {
  const { columnStretchesWeather } = await import('../validation/reference/intervals.js');
  const slab = { kind: 'slab', up: 'y' }, bands = [[750, 1650], [2600, 2900]];
  it('spends samples in each band the vertical crosses, none in the air between layers', () => {
    const c = columnStretchesWeather(slab, bands, [5, 1000, -3]);
    expect(c.up).toEqual([0, 1, 0]);
    expect(c.upward).toEqual([[0, 650], [1600, 300]]);
    expect(c.downward).toEqual([[0, 250], [0, 0]]);
  });
  it('from between the layers: both bands at their distances; above every band: nothing upward', () => {
    expect(columnStretchesWeather(slab, bands, [0, 2000, 0])).toMatchObject({ upward: [[0, 0], [600, 300]], downward: [[350, 900], [0, 0]] });
    expect(columnStretchesWeather(slab, bands, [0, 3100, 0])).toMatchObject({ upward: [[0, 0], [0, 0]], downward: [[1450, 900], [200, 300]] });
  });
  it('a sphere measures altitude radially', () => {
    const sphere = { kind: 'sphere', planetRadius: 6e6, planetCenter: [0, 0, -6e6] };
    const c = columnStretchesWeather(sphere, bands, [0, 0, 1000]);
    expect(c.upward[0][1]).toBeCloseTo(650, 6);
    expect(c.downward[0][1]).toBeCloseTo(250, 6);
  });
});
