#!/usr/bin/env node
// npm run bench:tier-routes — temporal.route "auto" per tier (lesson 10, "The limit per tier"): the
// route A/B of lesson 10 (the blob grid, full route against the tier's own sparse route, paired frames)
// for the reduced, high and ultra tiers at 160×90 and 320×180, and the error where the full route
// would be picked (2 %, 5 % and 10 % bounds: the full route at frames 1, 2 and 64, the sparse route at
// frame 64, against the same march converged over 32 stratified sub-pixel positions). Where
// TIER_ROUTE_BOUND_LIMITS come from (the default tier's A/B is lesson 10's npm-test scope).
// Writes validation/evidence/tier-routes.json. SwiftShader: ≈ 17 min; run it alone (paired timings).
import { writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { openLab, REPO_ROOT } from './harness.js';
import { loadConfigFile } from './fixtures.js';
import { routeConfig, distanceFor, configFraction, still } from './gates/route-selection.js';
import { TIER_TEMPORAL } from '../examples/webgpu-weather-volume-clouds/config/index.js';
import { routeCrossover } from '../examples/webgpu-weather-volume-clouds/temporal/routeSelection.js';
import { TIER_BUDGETS } from './tier-measure.js';
import { percentile } from './metrics.js';
import { DT, temporalError } from './gates/temporal-common.js';
import { PAIRS } from './gates/lesson-05.js';

const TIERS = (process.argv[2] ?? 'reduced,high,ultra').split(','), SIZES = [[160, 90], [320, 180]], WARM = 8;
const FRACTIONS = [0.05, 0.1, 0.2, 0.3, 0.4, 0.8], QUALITY_FRACTIONS = [0.02, 0.05, 0.1], QUALITY_FRAMES = 64;
const grid = loadConfigFile('validation/fixtures/blob.json').grid;
const sig = (x) => +x.toPrecision(3);

const lab = await openLab();
const t0 = Date.now(), rows = [];
try {
  for (const tier of TIERS) for (const size of SIZES) {
    const sparseT = { ...TIER_TEMPORAL[tier], route: 'sparse' }, cfg = (route, d, temporal) => routeConfig(route, d, size, tier, temporal);
    const points = [], ab = [], quality = [];
    for (const f of FRACTIONS) {
      const d = distanceFor(f, size), full = cfg('full', d, { route: 'full' }), sparse = cfg('sparse', d, sparseT);
      const { runs } = await lab.scenario('temporalSequence', { variants: [full, sparse], data: grid, frames: still(full, WARM + PAIRS, []), reference: null, dt: DT });
      const a = runs[0].ms.slice(WARM), b = runs[1].ms.slice(WARM), fraction = configFraction(full).fraction, ratio = percentile(a, 50) / percentile(b, 50);
      points.push([+fraction.toFixed(4), +ratio.toFixed(3)]);
      ab.push({ bound: +fraction.toFixed(4), fullP50: sig(percentile(a, 50)), sparseP50: sig(percentile(b, 50)), ratio: +ratio.toFixed(3), fullWonPairs: a.filter((x, k) => x < b[k]).length });
      console.log(`[tier-routes] ${tier} ${size.join('×')} ${(100 * fraction).toFixed(1)} %: full ${ab.at(-1).fullP50} ms, sparse ${ab.at(-1).sparseP50} ms`);
    }
    for (const f of QUALITY_FRACTIONS) {
      const d = distanceFor(f, size), full = cfg('full', d, { route: 'full' }), sparse = cfg('sparse', d, sparseT);
      const reference = { config: cfg('full', d, { route: 'full', pixelJitter: 'stratified' }), offsets: 32 };
      const { runs } = await lab.scenario('temporalSequence', { variants: [full, sparse], data: grid, frames: still(full, QUALITY_FRAMES, [0, 1, QUALITY_FRAMES - 1]), reference, dt: DT });
      const err = (r) => +temporalError(r.out, r.ref).L.toFixed(4);
      quality.push({ bound: +configFraction(full).fraction.toFixed(4), fullFrames1And2And64: runs[0].reads.map(err), sparseFrame64: err(runs[1].reads[2]) });
      console.log(`[tier-routes] ${tier} ${size.join('×')} quality ${JSON.stringify(quality.at(-1))}`);
    }
    rows.push({ tier, width: size[0], height: size[1], sparse: sparseT, budget: TIER_BUDGETS[tier], crossover: +routeCrossover([{ points }]).toFixed(4), points, ab, quality });
  }
} finally { await lab.close(); }
const out = { command: 'npm run bench:tier-routes', generatedAt: new Date().toISOString(), pairs: PAIRS, warm: WARM,
  method: 'validation/tier-routes.js: lesson 10\'s route A/B (the blob grid) per tier: the full route against the tier\'s sparse route, dispatched in turn frame by frame, p50 of whole-frame GPU timestamps over the pairs after the warm frames (SwiftShader: relative work); crossover: where p50 full ÷ p50 sparse first reaches 1. quality: relative RMSE of L against the same march converged (32 stratified sub-pixel positions), the full route at frames 1, 2 and 64, the sparse route at frame 64, still camera.',
  rows, durationS: Math.round((Date.now() - t0) / 1000) };
writeFileSync(join(REPO_ROOT, 'validation', 'evidence', 'tier-routes.json'), JSON.stringify(out, null, 1) + '\n');
console.log(`[tier-routes] wrote validation/evidence/tier-routes.json (${out.durationS} s)`);
