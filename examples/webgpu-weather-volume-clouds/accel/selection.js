// Route selection from measured workload evidence (lesson 05). The macrocell DDA costs one cell
// lookup per primary (and light) sample and saves every fetch in an empty cell; when nearly every cell
// is occupied the lookups are pure overhead. The limit sits inside the crossover interval of the
// paired A/B in the lesson-05 gate run (validation/evidence/05-macrocells.json: the routes tie near
// 0.7 occupied and macrocells lose clearly at 0.94), and every gate run re-checks it: the gate fails if
// the rule picks a route the measurement found more than 5 % slower.

/** Occupied-cell fraction above which the macrocell lookups cost more than they save (measured crossover). */
export const MACROCELL_OCCUPANCY_LIMIT = 0.8;

/** Fraction of macrocells whose bound is above zero. */
export const occupiedCellFraction = (bounds) => bounds.reduce((n, b) => n + (b > 0), 0) / bounds.length;

/**
 * @param {{ occupiedCellFraction: number }} evidence
 * @returns {'macrocells' | 'altitudeIntervals'}
 */
export function chooseEmptySpaceSkipping({ occupiedCellFraction: f }) {
  return f < MACROCELL_OCCUPANCY_LIMIT ? 'macrocells' : 'altitudeIntervals';
}
