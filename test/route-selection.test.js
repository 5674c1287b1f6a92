// temporal.route "auto" (temporal/routeSelection.js): the projected bound is conservative, the limit is
// the crossover of its recorded A/B evidence, the hysteresis holds a decision near the limit, and the
// node decides, logs why and switches route as its camera moves.
import { describe, it, expect, vi } from 'vitest';
import { readFileSync } from 'node:fs';
import fc from 'fast-check';
import { PerspectiveCamera, Vector3 } from 'three/webgpu';
import {
  marchedBound, projectedBoundFraction, decideTemporalRoute, routeCrossover, ROUTE_AB_EVIDENCE, FULL_ROUTE_BOUND_LIMIT, ROUTE_HYSTERESIS, longestRay,
  REDUCED_ROUTE_AB_EVIDENCE, TIER_ROUTE_BOUND_LIMITS, routeBoundLimit,
} from '../examples/webgpu-weather-volume-clouds/temporal/routeSelection.js';
import { clouds } from '../examples/webgpu-weather-volume-clouds/CloudsNode.js';
import { scissorRouteParts } from '../examples/webgpu-weather-volume-clouds/temporal/routeParts.js';
import { validateCloudParams } from '../examples/webgpu-weather-volume-clouds/config/index.js';
import { PAIRS, SIGN_LIMIT } from '../validation/gates/lesson-05.js';

const BOX = { min: [-500, 1000, -500], max: [500, 2000, 500] };
const look = (position, target, fov = 60, aspect = 16 / 9) => {
  const c = new PerspectiveCamera(fov, aspect, 1, 2e5);
  c.position.fromArray(position); c.lookAt(new Vector3().fromArray(target)); c.updateMatrixWorld();
  return c;
};
const boxParams = (route = 'auto') => ({ medium: { density: { kind: 'box', boundsMin: BOX.min, boundsMax: BOX.max, value: 1 } }, temporal: { route, scale: 4 } });

describe('projected bound', () => {
  it('holds the image of every point of the box (random boxes, views and points)', () => {
    const W = 160, H = 90;
    fc.assert(fc.property(
      fc.tuple(fc.double({ min: -3000, max: 3000, noNaN: true }), fc.double({ min: -3000, max: 3000, noNaN: true }), fc.double({ min: 2000, max: 20000, noNaN: true })),
      fc.array(fc.tuple(fc.double({ min: 0, max: 1, noNaN: true }), fc.double({ min: 0, max: 1, noNaN: true }), fc.double({ min: 0, max: 1, noNaN: true })), { minLength: 1, maxLength: 20 }),
      ([x, y, z], pts) => {
        const cam = look([x, 1500 + y / 4, z], [0, 1500, 0]), b = projectedBoundFraction(BOX, cam, W, H);
        for (const [u, v, w] of pts) {
          const p = new Vector3(BOX.min[0] + u * 1000, BOX.min[1] + v * 1000, BOX.min[2] + w * 1000), view = p.clone().applyMatrix4(cam.matrixWorldInverse);
          if (view.z >= -cam.near) continue;
          p.project(cam);
          const px = ((p.x + 1) / 2) * W, py = ((1 - p.y) / 2) * H;
          if (px < 0 || px > W || py < 0 || py > H) continue;            // off screen: nothing to march there
          if (b.fraction === 1) continue;
          if (!b.rect || px < b.rect[0] || px > b.rect[2] || py < b.rect[1] || py > b.rect[3]) return false;
        }
        return b.fraction >= 0 && b.fraction <= 1;
      }), { numRuns: 200, seed: 11 });
  });

  it('a box reaching behind the near plane covers the whole image; one wholly behind, none', () => {
    expect(projectedBoundFraction(BOX, look([0, 1500, 0], [0, 1500, -10]), 160, 90).fraction).toBe(1);
    expect(projectedBoundFraction(BOX, look([0, 1500, 5000], [0, 1500, 10000]), 160, 90)).toMatchObject({ fraction: 0, why: 'the bound is behind the near plane' });
    expect(projectedBoundFraction(null, look([0, 0, 0], [0, 0, -1]), 160, 90).fraction).toBe(1);
  });

  it('a slab is bounded by its occupied altitudes within maxDistance; a planet shell has no bound', () => {
    const p = validateCloudParams({}).normalized, d = p.medium.density;
    const b = marchedBound(d, p.march, [100, 50, -200]);
    expect(b.min[1]).toBe(d.bands[0][0]); expect(b.max[1]).toBe(d.bands.at(-1)[1]);
    expect(b.min[0]).toBe(100 - p.march.maxDistance); expect(b.max[2]).toBe(-200 + p.march.maxDistance);
    // From the ground, the slab's bound reaches behind the eye: the whole image.
    expect(projectedBoundFraction(b, look([0, 50, 0], [0, 600, -1000]), 160, 90).fraction).toBe(1);
    const sphere = validateCloudParams({ medium: { density: { kind: 'weather', shell: { kind: 'sphere', planetRadius: 6.371e6 }, weatherMap: { procedural: {}, size: [64, 64], extent: [8000, 8000] }, layers: [{ preset: 'cumulus' }] } } }).normalized;
    expect(marchedBound(sphere.medium.density, sphere.march, [0, 0, 0])).toBeNull();
  });

  it('a slab\'s bound holds what its longest ray reaches: maxDistance is a view depth, so a corner ray runs maxDistance / cos θ', () => {
    // From 7000 m, 45° down, maxDistance 5000 m: the layer at 1500–2000 m is beyond 5000 m straight ahead
    // (a bound with maxDistance alone is empty) but the bottom rays reach it.
    const cam = look([0, 7000, 0], [0, 0, -7000], 60, 16 / 9);
    const n = validateCloudParams({}).normalized, p = { ...n, march: { ...n.march, maxDistance: 5000 } }, d = { ...n.medium.density, bands: [[1500, 2000]] };
    expect(marchedBound(d, p.march, [0, 7000, 0]).empty).toBe(true);
    const R = longestRay(p.march, cam), tanY = Math.tan(Math.PI / 6), tanX = tanY * 16 / 9;
    expect(R).toBeCloseTo(5000 * Math.sqrt(1 + tanX * tanX + tanY * tanY), 6);
    const b = marchedBound(d, { ...p.march, maxDistance: R }, [0, 7000, 0]);
    expect(b.empty).toBeUndefined();
    expect(projectedBoundFraction(b, cam, 160, 90).fraction).toBeGreaterThan(0);
    // The bottom-centre ray: it meets 2000 m before its view depth reaches 5000 m / cos θ.
    const bottom = new Vector3(0, -1, 0.5).applyMatrix4(cam.projectionMatrixInverse).normalize();
    const t = 5000 / -bottom.z, y = 7000 + bottom.clone().transformDirection(cam.matrixWorld).y * t;
    expect(y).toBeLessThan(2000);
  });
});

describe('the decision', () => {
  it('the limit is the crossover of the recorded A/B ratios (to 0.01), and that crossover is inside the measured range', () => {
    expect(Math.abs(routeCrossover(ROUTE_AB_EVIDENCE) - FULL_ROUTE_BOUND_LIMIT)).toBeLessThan(0.01);
    for (const e of ROUTE_AB_EVIDENCE) {
      expect(FULL_ROUTE_BOUND_LIMIT).toBeGreaterThan(e.points[0][0]);
      expect(FULL_ROUTE_BOUND_LIMIT).toBeLessThan(e.points.at(-1)[0]);
    }
  });

  // The committed lesson-10 run: per size and bound, the pairs the rule's pick lost. A limit is refuted
  // when, at some bound, the route it would pick lost ≥ SIGN_LIMIT of PAIRS pairs (the gate's sign test).
  const committedAB = (tier = 'default') => {
    const ev = JSON.parse(readFileSync(new URL('../validation/evidence/10-error-bounded-tiers.json', import.meta.url), 'utf8'));
    return ev.tables.filter((t) => t.title.startsWith('temporal.route "auto": full route against sparse') && t.title.includes(`, ${tier} tier,`)).flatMap((t) => t.rows.map((r) => {
      const [lost, pairs] = r.pairsThePickLost.split('/').map(Number);
      return { fraction: parseFloat(r.bound) / 100, chosen: r.ruleChooses, lost, pairs, ratio: r.ratio };
    }));
  };
  const lostUnder = (limit, row) => ((row.fraction < limit ? 'full' : 'sparse') === row.chosen ? row.lost : row.pairs - row.lost);
  // As the gate: within the hysteresis band about the limit the routes tie by construction, so no verdict there.
  const inBand = (limit, row) => row.fraction > limit / ROUTE_HYSTERESIS && row.fraction < limit * ROUTE_HYSTERESIS;
  const refuted = (limit, rows) => rows.filter((row) => !inBand(limit, row) && lostUnder(limit, row) >= SIGN_LIMIT).map((row) => row.fraction);

  it('the committed run measured the recorded bounds and does not refute the limit', () => {
    const rows = committedAB();
    expect(rows).toHaveLength(ROUTE_AB_EVIDENCE.reduce((n, e) => n + e.points.length, 0));
    // The bounds are geometry (the same every run); the ratios are timings, which each npm test re-measures.
    for (const e of ROUTE_AB_EVIDENCE) for (const [f] of e.points) expect(rows.some((r) => Math.abs(r.fraction - f) < 0.001), `bound ${f}`).toBe(true);
    for (const r of rows) expect(r.pairs).toBe(PAIRS);
    expect(refuted(FULL_ROUTE_BOUND_LIMIT, rows)).toEqual([]);
  });

  it('the reduced tier: its limit is the crossover of its evidence, the committed run (160×90) does not refute it, and it refutes the default tier\'s', () => {
    expect(Math.abs(routeCrossover(REDUCED_ROUTE_AB_EVIDENCE) - TIER_ROUTE_BOUND_LIMITS.reduced)).toBeLessThan(0.01);
    const rows = committedAB('reduced');
    expect(rows.length).toBeGreaterThanOrEqual(5);
    expect(refuted(TIER_ROUTE_BOUND_LIMITS.reduced, rows)).toEqual([]);
    // The default tier's limit would run sparse at the 20 % bound, where the full route won the pairs.
    expect(refuted(FULL_ROUTE_BOUND_LIMIT, rows).some((f) => Math.abs(f - 0.2) < 0.01)).toBe(true);
  });

  it('the limits per tier are the committed bench:tier-routes run: the reduced evidence is its points, and lesson 10\'s table quotes its crossovers and error ranges', () => {
    const bench = JSON.parse(readFileSync(new URL('../validation/evidence/tier-routes.json', import.meta.url), 'utf8'));
    const rowsOf = (tier) => bench.rows.filter((r) => r.tier === tier);
    expect(rowsOf('reduced').map((r) => ({ width: r.width, height: r.height, points: r.points }))).toEqual(REDUCED_ROUTE_AB_EVIDENCE.map((e) => ({ ...e })));
    const lesson = readFileSync(new URL('../lessons/10-error-bounded-tiers/README.md', import.meta.url), 'utf8');
    const pct = (x, d) => (100 * x).toFixed(d);
    // Decimals of the table's ranges: full route min, full route max, sparse route (high's "17–19 %", reduced's "0.20–3.5 %").
    for (const [tier, [dMin, dMax, dSparse]] of [['reduced', [2, 1, 1]], ['high', [0, 0, 1]], ['ultra', [0, 0, 1]]]) {
      const rows = rowsOf(tier), full = rows.flatMap((r) => r.quality.flatMap((q) => q.fullFrames1And2And64)), sparse = rows.flatMap((r) => r.quality.map((q) => q.sparseFrame64));
      const line = lesson.split('\n').find((l) => l.startsWith(`| ${tier} |`));
      expect(line, tier).toBeDefined();
      for (const r of rows) expect(line).toContain(` ${r.crossover.toFixed(3)} |`);
      expect(line).toContain(`${pct(Math.min(...full), dMin)}–${pct(Math.max(...full), dMax)} %`);
      expect(line).toContain(`${pct(Math.min(...sparse), dSparse)}–${pct(Math.max(...sparse), dSparse)} %`);
      // Why ultra and high get 0: their full route misses the tier's budget wherever it would be picked.
      if (tier !== 'reduced') { expect(routeBoundLimit(tier)).toBe(0); expect(Math.min(...full)).toBeGreaterThan(rows[0].budget); }
    }
  });

  it('the same test refutes the routes as they were (always sparse) and always full', () => {
    const rows = committedAB();
    expect(refuted(0, rows)).toContain(0.02);     // sparse where full wins every pair
    expect(refuted(2, rows)).toContain(0.8);      // full everywhere: full where sparse wins every pair
  });

  it('below the limit full, above sparse; within the hysteresis the running route is kept, and the reason says so', () => {
    const L = FULL_ROUTE_BOUND_LIMIT;
    expect(decideTemporalRoute(L * 0.5).choice).toBe('full');
    expect(decideTemporalRoute(L * 1.5).choice).toBe('sparse');
    const keptFull = decideTemporalRoute(L * 1.1, 'full');
    expect(keptFull.choice).toBe('full'); expect(keptFull.reason).toMatch(/kept/);
    const keptSparse = decideTemporalRoute(L * 0.9, 'sparse');
    expect(keptSparse.choice).toBe('sparse'); expect(keptSparse.reason).toMatch(/kept/);
    expect(decideTemporalRoute(L * ROUTE_HYSTERESIS * 1.01, 'full').choice).toBe('sparse');
    expect(decideTemporalRoute(L / ROUTE_HYSTERESIS / 1.01, 'sparse').choice).toBe('full');
    expect(decideTemporalRoute(L * 1.1, null).reason).not.toMatch(/kept/);
  });
});

describe('the limit per tier', () => {
  it('ultra and high: 0, so "auto" always runs sparse and says why; the default and reduced tiers have their measured limits; an unknown quality is refused', () => {
    for (const q of ['ultra', 'high']) {
      expect(routeBoundLimit(q)).toBe(0);
      const d = decideTemporalRoute(0.001, 'full', 'projected corners', routeBoundLimit(q));
      expect(d.choice).toBe('sparse'); expect(d.reason).toMatch(/jittered per frame/);
    }
    expect(routeBoundLimit('default')).toBe(FULL_ROUTE_BOUND_LIMIT);
    expect(routeBoundLimit('reduced')).toBe(0.29);
    expect(() => routeBoundLimit('reference')).toThrow(/no route limit for quality "reference"/);
  });
  it('a node: the reduced tier runs full at 23 % of the image (the default tier sparse), keeping the other route built; high runs sparse with no spare', () => {
    // The box seen from where it covers 23 % of a 160×90 image.
    const at = (quality) => { const sky = clouds(null, look([0, 1500, 1900], [0, 1500, 0]), { ...boxParams(), quality }); sky.setSize(160, 90); sky._followRoute(); return sky; };
    const reduced = at('reduced'), dflt = at('default'), high = at('high');
    const f = reduced.lastDecision.temporalRoute.evidence.projectedBoundFraction;
    expect(f).toBeGreaterThan(0.16 * ROUTE_HYSTERESIS); expect(f).toBeLessThan(0.3 / ROUTE_HYSTERESIS);
    expect(reduced.params.temporal.route).toBe('full'); expect(reduced._spare?.route).toBe('sparse');
    expect(dflt.params.temporal.route).toBe('sparse');
    expect(high.params.temporal.route).toBe('sparse'); expect(high._spare).toBeNull();
    expect(high.lastDecision.temporalRoute.evidence.limit).toBe(0);
    for (const s of [reduced, dflt, high]) s.dispose();
  });
});

describe('clouds() with temporal.route "auto"', () => {
  it('a small far box: full, no history; the decision is logged with its evidence', () => {
    const sky = clouds(null, look([0, 1500, 30000], [0, 1500, 0]), boxParams());
    expect(sky.params.temporal.route).toBe('full');
    expect(sky.history).toBeNull();
    const d = sky.lastDecision.temporalRoute;
    expect(d.choice).toBe('full');
    expect(d.evidence.projectedBoundFraction).toBeLessThan(FULL_ROUTE_BOUND_LIMIT);
    expect(d.reason).toMatch(/projected bound/);
    sky.dispose();
  });

  it('the default sky (a slab over the eye): sparse with history', () => {
    const sky = clouds(null, look([0, 50, 0], [0, 600, -1000]), { temporal: { route: 'auto' } });
    expect(sky.params.temporal.route).toBe('sparse');
    expect(sky.history).not.toBeNull();
    expect(sky.lastDecision.temporalRoute.evidence.projectedBoundFraction).toBe(1);
    sky.dispose();
  });

  it('follows the camera: moving close switches to sparse once, moving away back to full, swapping two built routes (no rebuild)', () => {
    const cam = look([0, 1500, 30000], [0, 1500, 0]), sky = clouds(null, cam, boxParams());
    sky.setSize(160, 90);
    const builds = sky.info.builds, fullKernel = sky.marchKernel, fullTarget = sky.radianceTarget;
    // The spare (the sparse route) is built with the node and listed among its resources.
    const sparseKernel = sky._spare.kernel, sparseHistory = sky._spare.history;
    expect(sky._spare.route).toBe('sparse'); expect(sparseHistory).not.toBeNull();
    expect(sky.resources().filter((r) => r.owner === 'CloudHistory').length).toBe(5);
    sky._followRoute();
    expect(sky.info.routeSwitches).toBe(0);
    cam.position.set(0, 1500, 1500); cam.updateMatrixWorld();
    sky._followRoute(); sky._followRoute();
    expect(sky.params.temporal.route).toBe('sparse');
    expect(sky.info.routeSwitches).toBe(1); expect(sky.info.builds).toBe(builds);
    expect(sky.marchKernel).toBe(sparseKernel); expect(sky.history).toBe(sparseHistory);
    expect(sky.history.width).toBe(160); expect(sky.radianceTarget.image.width).toBe(40);   // fitted to the lattice of 160×90 at ¼
    expect(sky.outputTarget).toBe(sparseHistory.outputTexture);
    cam.position.set(0, 1500, 30000); cam.updateMatrixWorld();
    sky._followRoute();
    expect(sky.params.temporal.route).toBe('full'); expect(sky.history).toBeNull();
    expect(sky.marchKernel).toBe(fullKernel); expect(sky.radianceTarget).toBe(fullTarget);
    expect(sky.info.routeSwitches).toBe(2); expect(sky.info.builds).toBe(builds);
    // Back to sparse: the same history again, reset (the camera moved while it was the spare).
    cam.position.set(0, 1500, 1500); cam.updateMatrixWorld();
    sky._followRoute();
    expect(sky.history).toBe(sparseHistory); expect(sky.history._forceReset).toBe('route-switch');
    // A structural change rebuilds both: the old kernels and the spare's target are released; the active
    // route's history is kept (its route and block size stay), reset as a tier change.
    const spareBefore = sky._spare, released = [vi.spyOn(sparseKernel, 'dispose'), vi.spyOn(fullKernel, 'dispose'), vi.spyOn(fullTarget, 'dispose'), vi.spyOn(sparseHistory, 'dispose')];
    sky.setParams({ ...boxParams(), debug: { counters: true } });
    expect(sky.info.builds).toBe(builds + 1);
    expect(sky._spare).not.toBe(spareBefore); expect(sky._spare.route).toBe('full'); expect(sky.marchKernel).not.toBe(sparseKernel);
    expect(released.map((f) => f.mock.calls.length)).toEqual([1, 1, 1, 0]);
    expect(sky.history).toBe(sparseHistory); expect(sky.history._forceReset).toBe('tier-change');
    sky.dispose();
    expect(sky._spare).toBeNull();
  });

  it('the full route dispatches the bound\'s rectangle and its union with the last frame\'s, so the pixels it left are cleared', () => {
    const cam = look([0, 1500, 30000], [0, 1500, 0]), sky = clouds(null, cam, boxParams('full'));
    sky.setSize(160, 90);
    const sc = sky._parts.scissor, W = 160, H = 90;
    expect(sc).not.toBeNull();
    const step = (rect) => scissorRouteParts(sky._parts, rect, W, H);
    // First frame: the whole image (the target's contents are undefined), marching the rectangle only.
    expect(step([70, 40, 90, 50])).toBe(W * H);
    expect(sc.marched.value.toArray()).toEqual([70, 40, 90, 50]);
    expect(step([70, 40, 90, 50])).toBe(20 * 10);
    expect(sky.marchKernel.count).toBe(200);
    // The bound moves right: the union is dispatched, the new rectangle marched.
    expect(step([80, 40, 100, 50])).toBe(30 * 10);
    expect([sc.origin.value.x, sc.origin.value.y, sc.size.value.x, sc.size.value.y]).toEqual([70, 40, 30, 10]);
    // Gone from view: the last rectangle is cleared once, then a single pixel is dispatched.
    expect(step([])).toBe(200); expect(sc.marched.value.toArray()).toEqual([0, 0, 0, 0]);
    expect(step([])).toBe(1);
    // A resize reallocates the target: the whole image again.
    sky.setSize(80, 45);
    expect(scissorRouteParts(sky._parts, [10, 10, 20, 20], 80, 45)).toBe(80 * 45);
    // The naive march (no skipping) and the temporal routes are not scissored.
    expect(clouds(null, cam, { ...boxParams('full'), march: { emptySpaceSkipping: 'none' } })._parts.scissor).toBeNull();
    expect(clouds(null, cam, boxParams('sparse'))._parts.scissor).toBeNull();
    sky.dispose();
  });

  it('the default tier is "auto": a far grid or box gets the full route and a built spare; the default slab sky, sparse and no spare', () => {
    const far = clouds(null, look([0, 1500, 30000], [0, 1500, 0]), { medium: boxParams().medium });
    expect(far.params.temporal.route).toBe('full'); expect(far._spare?.route).toBe('sparse');
    const sky = clouds(null, look([0, 50, 0], [0, 600, -1000]));
    expect(sky.params.temporal).toMatchObject({ route: 'sparse', scale: 4 }); expect(sky.lastDecision.temporalRoute.choice).toBe('sparse');
    expect(sky._spare).toBeNull();
    far.dispose(); sky.dispose();
  });

  it('a swap moves the sub-pixel cycle to the incoming route (stratified on sparse, the centre on full)', () => {
    const cam = look([0, 1500, 30000], [0, 1500, 0]), sky = clouds(null, cam, boxParams());
    sky.setSize(160, 90);
    expect(sky.params.temporal.route).toBe('full'); expect(sky.state.subpixelPeriod).toBeFalsy();
    cam.position.set(0, 1500, 1500); cam.updateMatrixWorld(); sky._followRoute();
    expect(sky.params.temporal.route).toBe('sparse'); expect(sky.state.subpixelPeriod).toBe(16);
    expect(sky.state.params.temporal.route).toBe('sparse');
    cam.position.set(0, 1500, 30000); cam.updateMatrixWorld(); sky._followRoute();
    expect(sky.state.subpixelPeriod).toBeFalsy(); expect(sky.state.uniforms.pixelOffset.value.toArray()).toEqual([0.5, 0.5]);
    sky.dispose();
  });

  it('the spare follows the params: rebuilt when a sparse-only field changes, dropped when the route stops being "auto", built when it becomes "auto"', () => {
    const cam = look([0, 1500, 30000], [0, 1500, 0]), sky = clouds(null, cam, boxParams());
    sky.setSize(160, 90);
    const builds = sky.info.builds, spare = sky._spare, dispose = vi.spyOn(spare.kernel, 'dispose');
    // The full route's structure does not hold temporal.scale: no rebuild, but the sparse spare must follow it.
    sky.setParams({ ...boxParams(), temporal: { route: 'auto', scale: 2 } });
    expect(sky.info.builds).toBe(builds); expect(dispose).toHaveBeenCalledTimes(1);
    expect(sky._spare.history.scale).toBe(2);
    cam.position.set(0, 1500, 1500); cam.updateMatrixWorld(); sky._followRoute();
    expect(sky.history.scale).toBe(2); expect(sky.info.builds).toBe(builds);
    // An explicit route: no spare (and no swap counted).
    const switches = sky.info.routeSwitches;
    sky.setParams({ ...boxParams('sparse'), temporal: { route: 'sparse', scale: 2 } });
    expect(sky._spare).toBeNull(); expect(sky.info.routeSwitches).toBe(switches);
    sky.setParams({ ...boxParams(), temporal: { route: 'auto', scale: 2 } });
    expect(sky._spare?.route).toBe('full');
    sky.dispose();
  });

  it('a route swapped out before it ever ran stays cold, so it is warmed as a spare', () => {
    const cam = look([0, 1500, 30000], [0, 1500, 0]), sky = clouds(null, cam, boxParams());
    sky.setSize(160, 90);
    cam.position.set(0, 1500, 1500); cam.updateMatrixWorld(); sky._followRoute();
    expect(sky._spare.route).toBe('full'); expect(sky._spare.warm).toBe(false);
    sky.dispose();
  });

  it('a route that is not "auto" keeps no spare', () => {
    const sky = clouds(null, look([0, 1500, 30000], [0, 1500, 0]), { ...boxParams(), temporal: { route: 'sparse', scale: 4 } });
    expect(sky._spare).toBeNull();
    sky.dispose();
  });

  it('"auto" is refused in reference quality, naming the field', () => {
    const r = validateCloudParams({ quality: 'reference', temporal: { route: 'auto' } });
    expect(r.ok).toBe(false);
    expect(r.errors.map((e) => e.path)).toContain('temporal.route');
  });
});

describe('the names the docs use are importable', () => {
  it('TIER_ROUTE_BOUND_LIMITS, routeBoundLimit, TIER_TEMPORAL and TIER_SHADOW from the main entry; the fits from ./config', async () => {
    const main = await import('../examples/webgpu-weather-volume-clouds/index.js');
    const config = await import('../examples/webgpu-weather-volume-clouds/config/index.js');
    expect(main.TIER_ROUTE_BOUND_LIMITS).toEqual({ ultra: 0, high: 0, default: 0.16, reduced: 0.29 });
    expect(main.routeBoundLimit('reduced')).toBe(main.TIER_ROUTE_BOUND_LIMITS.reduced);
    expect(main.TIER_TEMPORAL).toBe(config.TIER_TEMPORAL);
    expect(main.TIER_SHADOW).toBe(config.TIER_SHADOW);
    for (const k of ['MULTIPLE_SCATTERING_FIT', 'SKY_LIGHT_FIT', 'LAYER_PRESET_OPTICAL_DEPTH']) expect(Object.isFrozen(config[k])).toBe(true);
  });
});
