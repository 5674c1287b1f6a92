// Lesson 10 gates (npm test scope): the still budgets that `npm run bench:tiers` finds met, held by
// npm test at a smaller fixture, so a change that loses one fails here and not only in the 47–72-minute
// bench. Each tier at its shipped settings (validation/tier-measure.js), a still camera, read after
// STILL frames against the converged reference of the bench (its own noise taken out).
// The wrong variants: ultra and high with the column sample counts they shipped with before
// (lesson 10, "The thick view"), which must miss their budgets on the thick view from above.
import { gate, sig } from './common.js';
import { tierConfig, referenceConfig, TIER_BUDGETS } from '../tier-measure.js';
import { pathFrames, temporalError, DT } from './temporal-common.js';

/** 32×18: a quarter of bench:tiers' pixels (ultra and high march 16×9 of them per frame). */
export const SIZE = [32, 18];
export const STILL = 128;
/**
 * The checks gated here: those bench:tiers meets at 64×36 (validation/evidence/tiers.json). Reported,
 * not gated: ultra on the horizon (it misses there too).
 */
export const GATED = [['ultra', 'bench'], ['ultra', 'thick-above'], ['high', 'bench'], ['high', 'thick-above'], ['high', 'horizon'], ['reduced', 'bench']];
const REPORTED = [['ultra', 'horizon']];
/** The earlier column counts (QUALITY_PRESETS lighting.columnSteps before "The thick view"). */
export const EARLIER_COLUMNS = { ultra: 4, high: 3 };

const rowName = (tier, columns) => (columns ? `${tier}, ${columns} column samples per band (earlier default)` : tier);

export async function tierStillBudgetGates({ lab, log }) {
  const [W, H] = SIZE, gates = [], rows = [];
  const fixtures = [...new Set([...GATED, ...REPORTED].map(([, f]) => f))];
  for (const fixture of fixtures) {
    const runs = [...GATED, ...REPORTED].filter(([, f]) => f === fixture).map(([tier]) => ({ tier, columns: null }));
    if (fixture === 'thick-above') for (const [tier, n] of Object.entries(EARLIER_COLUMNS)) runs.push({ tier, columns: n });
    log(`  still budgets, ${fixture} (${W}×${H}, ${STILL} frames): ${runs.map((r) => rowName(r.tier, r.columns)).join('; ')}`);
    const cfg = runs.map(({ tier, columns }) => {
      const c = tierConfig(tier, fixture, W, H);
      if (columns) c.lighting = { ...c.lighting, columnSteps: columns };
      return c;
    });
    const res = await lab.scenario('temporalSequence', { variants: cfg, data: null, frames: pathFrames(cfg[0], { settle: STILL, clock: false, reads: [STILL - 1] }),
      reference: { config: referenceConfig(fixture, W, H), offsets: 32 }, dt: DT });
    runs.forEach((r, v) => {
      const rd = res.runs[v].reads[0], e = temporalError(rd.out, rd.ref, rd.refNoise);
      rows.push({ ...r, fixture, relRmse: e.Lcorrected, relRmseRaw: e.L, referenceNoise: e.refNoiseL });
    });
  }
  for (const r of rows) {
    const b = TIER_BUDGETS[r.tier], gated = GATED.some(([t, f]) => t === r.tier && f === r.fixture);
    if (r.columns) gates.push(gate(`${r.tier}-earlier-columns-misses-thick-budget`, `wrong variant: ${rowName(r.tier, r.columns)}, thick view from above, ${W}×${H} after ${STILL} still frames (must exceed the ${r.tier} budget ${b})`, r.relRmse, b, r.relRmse > b));
    else if (gated) gates.push(gate(`${r.tier}-${r.fixture}-still-budget-small`, `${r.tier} on ${r.fixture}: relative RMSE of L, ${W}×${H} after ${STILL} still frames vs the converged reference (budget ${b})`, r.relRmse, b, r.relRmse <= b));
  }
  const tables = [{ title: `Still budgets at ${W}×${H} after ${STILL} frames (npm test scope; bench:tiers measures them at 64×36 with the motion path)`,
    columns: ['tier', 'fixture', 'budget', 'rel. RMSE of L', 'raw', 'reference noise', 'gated'],
    rows: rows.map((r) => [rowName(r.tier, r.columns), r.fixture, TIER_BUDGETS[r.tier], sig(r.relRmse), sig(r.relRmseRaw), sig(r.referenceNoise),
      r.columns ? 'must miss' : GATED.some(([t, f]) => t === r.tier && f === r.fixture) ? 'yes' : 'no (missed in bench:tiers too)']) }];
  return { gates, tables };
}
