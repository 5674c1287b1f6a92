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

// #region lesson-07-escape
/**
 * κ of the escape weighting (Infinity: classic octaves). Octave i is weighted by P^i with
 * P = (1 − e^{−κτ↑})(1 − e^{−κτ↓}), the chance that light scattered at a point whose vertical optical
 * depths to the layer's top and base are τ↑, τ↓ is trapped by the cloud on both sides rather than
 * escaping through the nearer face: thin cloud and cloud faces get little multiple scattering, thick
 * cores keep the octaves. (The one-sided form 1 − ½(e^{−κτ↑} + e^{−κτ↓}) keeps P = ½ at a face and
 * leaves the octaves nearly unweighted where a grazing sun deposits all its light, so medium/energy.js's
 * bound forces them weak everywhere.) An approximation.
 */
export const escapeKappa = (lighting) => {
  const ms = lighting?.multipleScattering;
  return ms?.enabled && ms.escapeWeighted ? ms.kappa : Infinity;
};

/** P(κ, τ↑, τ↓) of the escape weighting (1 for classic octaves). */
export const escapeProbability = (kappa, tauUp, tauDown) => (kappa === Infinity ? 1 : -Math.expm1(-kappa * tauUp) * -Math.expm1(-kappa * tauDown));
// #endregion
