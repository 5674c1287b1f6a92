// The optically thick slab of issue 11 §1 (lesson 01, "Thick steps"): a homogeneous layer 1 km
// thick and 200 km wide, the camera 10 m off one face looking straight at it through a narrow field
// of view, the sun on the camera's side at μ0 = 0.5, HG g = 0.5, βa = 0. Single scattering off such a
// half-space has the closed form L = ω p(cosθ) E μ0/(μ0 + μ) (1 − e^{−τ(1/μ0 + 1/μ)}), so a march whose
// source lags the sun's attenuation across thick steps shows up as a relative error of L.
// "above": camera above the top face, sun above; "below": camera under the bottom face, sun below it
// (the same reflection geometry seen from underneath, through the other face and the other sign of z).
// Browser-safe (no Node imports): the gate and the lesson's live example both use it.
import { cameraBasis, rayDirection, stratifiedOffsets } from '../examples/webgpu-weather-volume-clouds/camera-model.js';
import { evaluatePhase } from '../examples/webgpu-weather-volume-clouds/medium/phase.js';
import { layerFromAbove } from './reference/closed-forms.js';

export const THICK_SLAB = Object.freeze({ base: 1000, top: 2000, halfWidth: 1e5, offset: 10, mu0: 0.5, g: 0.5, size: 4, fovXDeg: 2 });
/** The extinctions of the sweep (m⁻¹): ordinary cumulus is 0.05–0.3; the reference is held to 1 % up to 10. */
export const THICK_BETAS = Object.freeze([0.01, 0.03, 0.1, 0.3, 1, 3, 10]);
/** The range every real-time tier must meet its budget over. */
export const REALTIME_BETAS = Object.freeze([0.01, 0.03, 0.1, 0.3]);

/**
 * A raw cloud config of the slab (validate it with validateCloudConfig).
 * @param {number} betaS scattering coefficient (m⁻¹), βa = 0
 * @param {'above' | 'below'} side
 * @param {string} quality a quality tier
 * @param {object} [march] march overrides (e.g. { thickSteps: 'midpoint' })
 */
export function thickSlabConfig(betaS, side, quality, march = {}) {
  const S = THICK_SLAB, up = side === 'above' ? 1 : -1;
  const z = side === 'above' ? S.top + S.offset : S.base - S.offset, sinS = Math.sqrt(1 - S.mu0 * S.mu0);
  return {
    camera: { position: [0, 0, z], target: [0, 1e-3, z - up * 100], up: [0, 1, 0], fovXDeg: S.fovXDeg, width: S.size, height: S.size, near: 0.1, far: 1e5 },
    sun: { directionToSun: [sinS, 0, up * S.mu0], irradiance: [1, 1, 1] },
    medium: { density: { kind: 'box', value: 1, boundsMin: [-S.halfWidth, -S.halfWidth, S.base], boundsMax: [S.halfWidth, S.halfWidth, S.top] },
      betaS, betaA: 0, phase: { kind: 'hg', g: S.g } },
    quality, march,
    // The closed form is single scattering: the real-time tiers' lighting approximations are off, their march is as shipped.
    ...(quality === 'reference' ? {} : { lighting: { multipleScattering: { enabled: false }, skyLight: { enabled: false }, powder: { enabled: false } } }),
  };
}

/** Closed-form L per pixel (rgb, row-major), averaged over the config's stratified sub-pixel rays. */
export function thickSlabClosedForm(config) {
  const cam = config.camera, W = cam.width, H = cam.height, basis = cameraBasis(cam), offs = stratifiedOffsets(config.march.subpixel);
  const m = config.medium, s = config.sun.directionToSun, mu0 = Math.abs(s[2]);
  const tau = (m.betaS[0] + m.betaA[0]) * (m.density.boundsMax[2] - m.density.boundsMin[2]);
  const L = new Float64Array(W * H * 3);
  for (let py = 0; py < H; py++) for (let px = 0; px < W; px++) for (const [ox, oy] of offs) {
    const d = rayDirection(basis, px + ox, py + oy, W, H), mu = Math.abs(d[2]);
    const p = evaluatePhase(m.phase, d[0] * s[0] + d[1] * s[1] + d[2] * s[2]);
    for (let c = 0; c < 3; c++) L[3 * (py * W + px) + c] += layerFromAbove(m.betaS[c] / (m.betaS[c] + m.betaA[c]), p, config.sun.irradiance[c], tau, mu, mu0) / offs.length;
  }
  return L;
}

/** Signed relative error of the image's total radiance against the closed form. */
export function fluxError(L, ref) {
  let a = 0, b = 0;
  for (let i = 0; i < ref.length; i++) { a += L[i]; b += ref[i]; }
  return a / b - 1;
}
