// Route selection from measured workload evidence (lesson 05). The macrocell DDA costs one cell
// lookup per primary (and light) sample and saves every fetch in an empty cell; when nearly every cell
// is occupied the lookups are pure overhead. The limit sits inside the crossover interval of the
// paired A/B in the lesson-05 gate runs (validation/evidence/05-macrocells.json): macrocells win clearly
// at 0.40 occupied, the routes are within timing noise of each other near 0.70 (either one up to 12 %
// ahead across runs), and macrocells lose clearly at 0.94. Every gate run re-checks the rule: it fails
// if the rule picks a route the measurement found slower by more than the run's noise (≥ 10 %).

/** Occupied-cell fraction above which the macrocell lookups cost more than they save (measured crossover). */
export const MACROCELL_OCCUPANCY_LIMIT = 0.6;

/** Fraction of macrocells whose bound is above zero. */
export const occupiedCellFraction = (bounds) => bounds.reduce((n, b) => n + (b > 0), 0) / bounds.length;

/**
 * @param {{ occupiedCellFraction: number }} evidence
 * @returns {'macrocells' | 'altitudeIntervals'}
 */
export function chooseEmptySpaceSkipping({ occupiedCellFraction: f }) {
  return f < MACROCELL_OCCUPANCY_LIMIT ? 'macrocells' : 'altitudeIntervals';
}
