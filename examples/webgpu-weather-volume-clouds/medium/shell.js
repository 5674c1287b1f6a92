// Shell helpers shared by the GPU kernel and the CPU reference (pure JS).

/**
 * The altitude bands the primary march visits. "altitudeIntervals": the CPU-merged occupied bands
 * (gaps between layers are skipped). "none": one band from the lowest base to the highest top.
 * @param {object} density normalized weather density
 * @param {{ emptySpaceSkipping?: string }} march
 * @returns {Array<[number, number]>}
 */
export function marchedBands(density, march) {
  const b = density.bands;
  return march.emptySpaceSkipping === 'none' ? [[b[0][0], b[b.length - 1][1]]] : b.map(([lo, hi]) => [lo, hi]);
}

/** Octaves of the multiple-scattering approximation (Wrenninge 2013): [extinction, scattering, phase-g] scales. */
// #region lesson-02-octaves
export function scatteringOctaves(lighting) {
  const ms = lighting?.multipleScattering;
  if (!ms?.enabled) return [[1, 1, 1]];
  return Array.from({ length: ms.octaves }, (_, i) => [ms.a ** i, ms.b ** i, ms.c ** i]);
}

/** Powder blend weight in [0, 1] (0 = off): source ×= mix(1, 1 − e^{−2τ☉}, weight). An approximation. */
export const powderWeight = (lighting) => (lighting?.powder?.enabled ? lighting.powder.strength : 0);   // validated to [0, 1]
// #endregion
