// Route selection from measured workload evidence (lesson 05). The macrocell DDA costs one cell
// lookup per primary (and light) sample and saves every fetch in an empty cell; when nearly every cell
// is occupied the lookups are pure overhead. The limit sits inside the crossover interval of the
// paired A/B that the lesson-05 gates run on the 10/30/60/90 % coverage fixtures (occupied-cell
// fractions 0.17 / 0.43 / 0.73 / 0.95 with the grid's time window): macrocells were faster at 0.73 in
// every recorded run and slower at 0.95, so the crossover lies in (0.73, 0.95) and the limit is inside it. The measured table
// is in validation/evidence/05-macrocells.json and on the lesson page; every gate run re-checks the
// rule on its own paired frames and fails if the rule picks a route that is slower in ≥ 80 % of the
// pairs by more than 20 % at p50.

/** Occupied-cell fraction above which the macrocell lookups cost more than they save (measured crossover). */
export const MACROCELL_OCCUPANCY_LIMIT = 0.8;

/** Fraction of macrocells whose majorant is above zero. */
export const occupiedCellFraction = (majorants) => majorants.reduce((n, b) => n + (b > 0), 0) / majorants.length;

/**
 * @param {{ occupiedCellFraction: number }} evidence
 * @returns {'macrocells' | 'altitudeIntervals'}
 */
export function chooseEmptySpaceSkipping({ occupiedCellFraction: f }) {
  return f < MACROCELL_OCCUPANCY_LIMIT ? 'macrocells' : 'altitudeIntervals';
}
