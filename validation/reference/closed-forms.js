import { cameraBasis, rayDirection, stratifiedOffsets } from '../../examples/webgpu-weather-volume-clouds/camera-model.js';
import { evaluatePhase } from '../../examples/webgpu-weather-volume-clouds/medium/phase.js';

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

/**
 * Closed-form pixel values for a homogeneous layer, averaged over the same stratified sub-pixel rays
 * the GPU uses. `side`: 'below' | 'above' | 'below-mu-eq-mu0' (the μ = μ0 limit formula).
 */
export function layerClosedFormImage(config, side) {
  const cam = config.camera, W = cam.width, H = cam.height;
  const basis = cameraBasis(cam), offs = stratifiedOffsets(config.march.subpixel);
  const m = config.medium, d = m.density, s = config.sun.directionToSun;
  const sigmaT = d.value * (m.betaS[0] + m.betaA[0]);
  const tau = sigmaT * (d.boundsMax[2] - d.boundsMin[2]);
  const mu0 = s[2];
  const L = new Float64Array(W * H * 3), T = new Float64Array(W * H);
  let maxMuOffset = 0;
  for (let py = 0; py < H; py++) for (let px = 0; px < W; px++) {
    const k = py * W + px;
    for (const [ox, oy] of offs) {
      const dir = rayDirection(basis, px + ox, py + oy, W, H);
      const mu = side === 'above' ? -dir[2] : dir[2];
      const p = evaluatePhase(m.phase, dir[0] * s[0] + dir[1] * s[1] + dir[2] * s[2]);
      for (let c = 0; c < 3; c++) {
        const omega = m.betaS[c] / (m.betaS[c] + m.betaA[c]), E = config.sun.irradiance[c];
        let v;
        if (side === 'above') v = layerFromAbove(omega, p, E, tau, mu, mu0);
        else if (side === 'below') v = layerFromBelow(omega, p, E, tau, mu, mu0);
        else { v = layerFromBelow(omega, p, E, tau, mu0, mu0); maxMuOffset = Math.max(maxMuOffset, Math.abs(mu - mu0)); }
        L[3 * k + c] += v / offs.length;
      }
      T[k] += Math.exp(-tau / mu) / offs.length;
    }
  }
  return { L, T, tau, mu0, maxMuOffset };
}
