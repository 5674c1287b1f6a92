// Route selection from measured workload evidence (lesson 05). The macrocell DDA costs one cell
// lookup per primary (and light) sample and saves every fetch in an empty cell; when nearly every cell
// is occupied the lookups are pure overhead. The occupancy limit is re-derived from data: the paired
// A/B march timings of the lesson-05 gates on the 10/30/60/90 % coverage fixtures (occupied-cell
// fractions 0.17 / 0.43 / 0.73 / 0.95) give the p50 ratio macrocells ÷ altitude intervals per fixture;
// the limit is where the piecewise-linear ratio crosses 1 (`crossoverOccupancy`). A unit test keeps the
// constant equal to the crossover of MACROCELL_AB_EVIDENCE, and every gate run re-measures the pairs
// and fails when the rule picks the route that its own paired frames show slower (a sign test).
// `march.emptySpaceSkipping: "auto"` lets the node apply the rule at build time (CloudsNode
// `lastDecision` records the choice, the evidence and the reason).
import { buildMacrocellsCPU, majorantWindow } from './macrocellLayout.js';
import { proceduralWeatherMap } from '../noise/weatherMap.js';
import { SHADOW_MIN_SUN_UP } from '../shadow/shadowLayout.js';

/**
 * [occupied-cell fraction, p50 macrocells ÷ p50 altitude intervals] of the lesson-05 run the limit was
 * derived from (2026-12-15, after thick steps were split: p50 ms 5.02/9.11, 7.89/10.2, 12.0/13.0,
 * 24.2/18.1). Every gate run rewrites validation/evidence/05-macrocells.json; a unit test requires that
 * run not to refute the limit by the gate's sign test (its crossover alone is noisy: the 0.73 fixture
 * is a near tie, and later runs on a slower machine crossed at 0.64–0.74).
 */
export const MACROCELL_AB_EVIDENCE = Object.freeze([[0.17, 0.551], [0.431, 0.774], [0.728, 0.923], [0.953, 1.337]]);

/** Where the piecewise-linear ratio first reaches 1 (1 when it never does, 0 when it starts above). */
export function crossoverOccupancy(points) {
  const p = [...points].sort((a, b) => a[0] - b[0]);
  if (p[0][1] >= 1) return 0;
  for (let i = 1; i < p.length; i++) {
    const [f0, r0] = p[i - 1], [f1, r1] = p[i];
    if (r1 >= 1) return f0 + ((1 - r0) / (r1 - r0)) * (f1 - f0);
  }
  return 1;
}

/** Occupied-cell fraction above which the macrocell lookups cost more than they save (crossover of the evidence, rounded to 0.01). */
export const MACROCELL_OCCUPANCY_LIMIT = 0.77;

/** Fraction of macrocells whose majorant is above zero. */
export const occupiedCellFraction = (majorants) => majorants.reduce((n, b) => n + (b > 0), 0) / majorants.length;

/**
 * @param {{ occupiedCellFraction: number }} evidence
 * @returns {'macrocells' | 'altitudeIntervals'}
 */
export function chooseEmptySpaceSkipping({ occupiedCellFraction: f }) {
  return f < MACROCELL_OCCUPANCY_LIMIT ? 'macrocells' : 'altitudeIntervals';
}

/**
 * The node's decision for `emptySpaceSkipping: "auto"`, with its evidence and reason.
 * @param {number | null} f occupied-cell fraction from the CPU-built grid, or null when there is no evidence
 * @param {string} [why] why there is no evidence
 * @returns {{ choice: 'macrocells' | 'altitudeIntervals', evidence: object, reason: string }}
 */
export function decideEmptySpaceSkipping(f, why = '') {
  if (f === null) return { choice: 'altitudeIntervals', evidence: { occupiedCellFraction: null }, reason: `no occupancy evidence (${why}): altitude intervals, which never cost more than marching the bands` };
  const choice = chooseEmptySpaceSkipping({ occupiedCellFraction: f });
  return { choice, evidence: { occupiedCellFraction: f, limit: MACROCELL_OCCUPANCY_LIMIT },
    reason: `occupied-cell fraction ${f.toFixed(3)} ${choice === 'macrocells' ? '<' : '≥'} ${MACROCELL_OCCUPANCY_LIMIT} (the lesson-05 paired A/B crossover): ${choice === 'macrocells' ? 'cell lookups save more fetches than they cost' : 'nearly every cell is occupied, the lookups would be overhead'}` };
}


/**
 * The node's decision for `shadow.mode: "auto"` (the real-time tiers' default, TIER_SHADOW): the shadow
 * product where it can be built — a weather density in a slab shell, the sun above 0.05 of the slab's
 * horizon (a DirectionalLight sun is followed at run time and the product falls back to the march when
 * it sinks) — else the marched sun. Lesson 10 measures why: the tiers' 2–8 marched sun steps alias
 * through a two-layer sky (tiers.json's wrong variant), the product integrates each sun column finely.
 * @returns {{ choice: 'map' | 'march', evidence: object, reason: string }}
 */
// #region lesson-10-shadow
export function decideShadowMode(p, sunIsLight = false) {
  const d = p.medium.density, slab = d.kind === 'weather' && d.shell.kind === 'slab';
  if (!slab) return { choice: 'march', evidence: { density: d.kind, shell: d.shell?.kind ?? null }, reason: 'the shadow product needs a weather density in a slab shell: the sun is marched' };
  const s = p.sun.directionToSun, up = d.shell.up === 'y' ? 1 : 2;
  if (sunIsLight || !Array.isArray(s)) return { choice: 'map', evidence: { sunUp: null }, reason: 'slab weather, the sun from a light (followed at run time; the product hands low suns to the march): the shadow product' };
  const sunUp = s[up] / Math.hypot(...s);
  return sunUp >= SHADOW_MIN_SUN_UP
    ? { choice: 'map', evidence: { sunUp, limit: SHADOW_MIN_SUN_UP }, reason: `slab weather, sun up component ${sunUp.toFixed(3)} ≥ ${SHADOW_MIN_SUN_UP}: the shadow product (its lookups replace the tier's few marched sun steps, lesson 10)` }
    : { choice: 'march', evidence: { sunUp, limit: SHADOW_MIN_SUN_UP }, reason: `sun up component ${sunUp.toFixed(3)} < ${SHADOW_MIN_SUN_UP}: the product's columns would shear by 1/up, the sun is marched` };
}
// #endregion

/**
 * Normalized params with every "auto" route decided from evidence, and the decisions.
 * @returns {{ params: object, decisions: Readonly<Record<string, { choice, evidence, reason }>> }}
 */
export function decideAutoRoutes(p, { sunIsLight = false } = {}) {
  const decisions = {};
  if (p.shadow?.mode === 'auto') {
    decisions.shadow = decideShadowMode(p, sunIsLight);
    p = { ...p, shadow: { ...p.shadow, mode: decisions.shadow.choice } };
  }
  if (p.march.emptySpaceSkipping === 'auto') {
    const d = p.medium.density;
    let f = null, why = '';
    if (d.kind !== 'weather' || d.shell.kind !== 'slab') why = 'macrocells need a weather density in a slab shell';
    else if (d.weatherMap.texture) why = 'the weather map is a GPU texture the app owns, not data';
    else {
      const map = d.weatherMap.data ?? proceduralWeatherMap(d.weatherMap.procedural, d.weatherMap.size);
      f = occupiedCellFraction(buildMacrocellsCPU(d, p.march, map, [d.time, d.time + majorantWindow(d, p.march.macrocells.windowTexels)]).majorants);
    }
    decisions.emptySpaceSkipping = decideEmptySpaceSkipping(f, why);
    p = { ...p, march: { ...p.march, emptySpaceSkipping: decisions.emptySpaceSkipping.choice } };
  }
  return { params: p, decisions: Object.freeze(decisions) };
}
