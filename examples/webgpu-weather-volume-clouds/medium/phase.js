// Phase functions in sr⁻¹, normalized so that 2π∫₋₁¹ p(μ) dμ = 1.
// cosTheta is the cosine between the direction light travels before and after scattering;
// for a camera ray d and a direction to the sun s this is dot(d, s) (forward peak when looking at the sun).

const INV_4PI = 1 / (4 * Math.PI);

/** Henyey–Greenstein (1941): p(μ) = (1 − g²) / (4π (1 + g² − 2gμ)^{3/2}). g = 0 is isotropic. */
export function phaseHG(cosTheta, g) {
  const denom = 1 + g * g - 2 * g * cosTheta;
  return (INV_4PI * (1 - g * g)) / (denom * Math.sqrt(denom));
}

/**
 * Dual-lobe HG mix: w1·HG(g1) + w2·HG(g2) with w1, w2 ≥ 0 and w1 + w2 = 1.
 * An approximation (a fit to Mie scattering), not a physical law.
 */
export function phaseDualLobe(cosTheta, g1, g2, w1, w2) {
  return w1 * phaseHG(cosTheta, g1) + w2 * phaseHG(cosTheta, g2);
}

/**
 * One evaluator for a normalized phase config ({kind:'hg', g} | {kind:'dualLobe', g1, g2, w1, w2}),
 * expressed as two lobes so the GPU kernel has a single code path.
 * @returns {{ g1: number, g2: number, w1: number, w2: number }}
 */
export function phaseLobes(phase) {
  if (phase.kind === 'dualLobe') return { g1: phase.g1, g2: phase.g2, w1: phase.w1, w2: phase.w2 };
  return { g1: phase.g, g2: 0, w1: 1, w2: 0 };
}

/** p(cosθ) for a normalized phase config. */
export function evaluatePhase(phase, cosTheta) {
  if (phase.kind === 'cornetteShanks') return phaseCornetteShanks(cosTheta, phase.g);
  const l = phaseLobes(phase);
  return phaseDualLobe(cosTheta, l.g1, l.g2, l.w1, l.w2);
}

/** Cornette–Shanks (1992): p(μ) = 3(1 − g²)(1 + μ²) / (8π (2 + g²)(1 + g² − 2gμ)^{3/2}). */
export function phaseCornetteShanks(cosTheta, g) {
  const denom = 1 + g * g - 2 * g * cosTheta;
  return (3 * (1 - g * g) * (1 + cosTheta * cosTheta)) / (8 * Math.PI * (2 + g * g) * denom * Math.sqrt(denom));
}
