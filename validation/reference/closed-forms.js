// Closed forms for a homogeneous plane-parallel layer (single scattering, collimated sun).
// ω = βs/(βs+βa) single-scattering albedo, p phase value in sr⁻¹, E collimated irradiance (W m⁻²),
// τ vertical optical depth of the layer, μ camera-ray cosine to the layer normal, μ0 sun cosine.

/** Transmittance of a straight segment of length ℓ in a medium of extinction σt: e^{−σt ℓ}. */
export const segmentTransmittance = (sigmaT, length) => Math.exp(-sigmaT * length);

/** Constant sun transmittance Ts along a segment: L = σs p E Ts (1 − e^{−σt ℓ})/σt → σs p E Ts ℓ as σt → 0. */
export function constantSunSegment(sigmaS, sigmaT, p, E, Ts, length) {
  const x = sigmaT * length;
  const f = x < 1e-8 ? length * (1 - x / 2) : -Math.expm1(-x) / sigmaT;
  return sigmaS * p * E * Ts * f;
}

/**
 * Camera below the layer looking up (μ > 0):
 * L = ω p E μ0/(μ0 − μ) [e^{−τ/μ0} − e^{−τ/μ}], with the limit ω p E (τ/μ0) e^{−τ/μ0} at μ = μ0.
 */
export function layerFromBelow(omega, p, E, tau, mu, mu0) {
  if (Math.abs(mu - mu0) < 1e-9 * mu0) return omega * p * E * (tau / mu0) * Math.exp(-tau / mu0);
  return ((omega * p * E * mu0) / (mu0 - mu)) * (Math.exp(-tau / mu0) - Math.exp(-tau / mu));
}

/** Camera above the layer looking down (μ = |cos| of the nadir angle): L = ω p E μ0/(μ0 + μ) [1 − e^{−τ(1/μ0 + 1/μ)}]. */
export function layerFromAbove(omega, p, E, tau, mu, mu0) {
  return ((omega * p * E * mu0) / (mu0 + mu)) * -Math.expm1(-tau * (1 / mu0 + 1 / mu));
}
