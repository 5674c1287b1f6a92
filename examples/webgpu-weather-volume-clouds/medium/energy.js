// The energy bound of the lighting approximations: for a homogeneous plane-parallel slab of optical
// depth τ and albedo ≤ 1 under a sun at cosine μ☉, the flux the model sends out of both faces,
//   F_out = ∫_up L(ω) μ dω + ∫_down L(ω) |μ| dω,
// must not exceed the flux that comes in, E μ☉ (the sky term is checked the same way against 2π L).
// Octave i of the multiple-scattering approximation scatters b^i·p(μ; c^i g) with the sun attenuated
// by a^i τ☉; nothing in the model forces Σ_i to conserve energy, so the validator evaluates F_out/F_in
// over a grid of τ and μ☉ for the configured octaves and phase and refuses a ratio above 1.
// Quadrature: Gauss–Legendre in exit cosine, uniform in azimuth, depth on a mesh graded towards both
// faces. With P_κ (escape-weighted octaves) octave i is also weighted by P_κ(t)^i.
import { evaluatePhase } from './phase.js';
import { escapeProbability } from './shell.js';

function gaussLegendre01(n) {
  const x = [], w = [];
  for (let i = 1; i <= n; i++) {
    let z = Math.cos((Math.PI * (i - 0.25)) / (n + 0.5)), dp = 1;
    for (let it = 0; it < 100; it++) {
      let p1 = 1, p2 = 0;
      for (let j = 1; j <= n; j++) { const p3 = p2; p2 = p1; p1 = ((2 * j - 1) * z * p2 - (j - 1) * p3) / j; }
      dp = (n * (z * p1 - p2)) / (z * z - 1);
      const dz = p1 / dp; z -= dz;
      if (Math.abs(dz) < 1e-15) break;
    }
    x.push((1 - z) / 2); w.push(1 / ((1 - z * z) * dp * dp));
  }
  return { x, w };
}
const FULL = { mu: gaussLegendre01(16), depth: gaussLegendre01(12), azimuths: 32 };
/** A cheaper quadrature for parameter searches (validation/mitsuba/fit.js); the validator uses FULL. */
export const COARSE = { mu: gaussLegendre01(8), depth: gaussLegendre01(6), azimuths: 12 };

const scaled = (phase, c) => (phase.kind === 'dualLobe' ? { ...phase, g1: phase.g1 * c, g2: phase.g2 * c } : phase.kind === 'isotropic' ? phase : { ...phase, g: phase.g * c });

/**
 * Depth nodes on [0, τ] graded geometrically towards both faces (Gauss–Legendre on each piece), so
 * e^{−t/μ} is resolved near whichever face the light leaves by, for any τ. @returns {{ t: number[], w: number[] }}
 */
function depthNodes(tau, DEPTH = FULL.depth) {
  const half = tau / 2, cuts = [0];
  for (let b = Math.min(half, 1e-3); ; b = Math.min(half, b * 4)) { cuts.push(b); if (b >= half) break; }
  const t = [], w = [];
  for (let k = 0; k < cuts.length - 1; k++) for (let d = 0; d < DEPTH.x.length; d++) {
    const x = cuts[k] + DEPTH.x[d] * (cuts[k + 1] - cuts[k]), wx = DEPTH.w[d] * (cuts[k + 1] - cuts[k]);
    t.push(x, tau - x); w.push(wx, wx);
  }
  return { t, w };
}

/** P_κ at depth t of a slab of depth τ (medium/shell.js escapeProbability). */
const rescatter = (kappa, t, tau) => escapeProbability(kappa, t, tau - t);

/**
 * The angular part of F_out, which does not depend on τ: per exit direction (face, μ_m) and octave i,
 * (2π/N) Σ_k p_i(cos θ_k) over N azimuths. Computed once per sun cosine, not once per (τ, μ☉).
 * @returns {Float64Array} [(face·M + m)·octaves + i]
 */
function azimuthSums(phase, octaves, muSun, quadrature) {
  const MU = quadrature.mu.x, M = MU.length, N = quadrature.azimuths, nO = octaves.length;
  const sx = Math.sqrt(Math.max(0, 1 - muSun * muSun)), phases = octaves.map(([, , c]) => scaled(phase, c));
  const A = new Float64Array(2 * M * nO);
  for (let f = 0; f < 2; f++) for (let m = 0; m < M; m++) {
    const mu = MU[m], st = Math.sqrt(1 - mu * mu), row = (f * M + m) * nO, sz = f ? -muSun * mu : muSun * mu;
    for (let k = 0; k < N; k++) {
      const cosTheta = -(sx * st * Math.cos(((k + 0.5) / N) * 2 * Math.PI) + sz);   // light travels along −s, leaves along ω
      for (let i = 0; i < nO; i++) A[row + i] += evaluatePhase(phases[i], cosTheta);
    }
    for (let i = 0; i < nO; i++) A[row + i] *= (2 * Math.PI) / N;
  }
  return A;
}

/**
 * The escape part, which does not depend on the sun: per exit direction and depth node,
 * e^{−(optical depth to the face it leaves by)/μ}/μ times the node's weight.
 * @returns {Float64Array} [(face·M + m)·nodes + k]
 */
function escapeWeights(nodes, tau, quadrature) {
  const MU = quadrature.mu.x, M = MU.length, n = nodes.t.length, E = new Float64Array(2 * M * n);
  for (let f = 0; f < 2; f++) for (let m = 0; m < M; m++) {
    const mu = MU[m], row = (f * M + m) * n;
    for (let k = 0; k < n; k++) E[row + k] = (Math.exp(-(f ? tau - nodes.t[k] : nodes.t[k]) / mu) / mu) * nodes.w[k];
  }
  return E;
}

/** F_out / (E μ☉) from the parts: Σ_faces Σ_m μ_m w_m Σ_i A_i Σ_k b^i e^{−a^i t_k/μ☉} P^i E_k. */
function fluxFromParts(nodes, tau, muSun, octaves, kappa, A, E, quadrature) {
  const MU = quadrature.mu, M = MU.x.length, n = nodes.t.length, nO = octaves.length;
  // Per octave and depth node: b^i e^{−a^i t/μ☉} P^i (the source the sun deposits there).
  const src = new Float64Array(nO * n);
  for (let i = 0; i < nO; i++) {
    const [a, b] = octaves[i];
    for (let k = 0; k < n; k++) src[i * n + k] = b * Math.exp((-a * nodes.t[k]) / muSun) * rescatter(kappa, nodes.t[k], tau) ** i;
  }
  let out = 0;
  for (let f = 0; f < 2; f++) for (let m = 0; m < M; m++) {
    const row = (f * M + m) * n;
    let L = 0;
    for (let i = 0; i < nO; i++) {
      let depth = 0;
      for (let k = 0; k < n; k++) depth += src[i * n + k] * E[row + k];
      L += A[(f * M + m) * nO + i] * depth;
    }
    out += L * MU.x[m] * MU.w[m];
  }
  return out / muSun;
}

/**
 * F_out / (E μ☉) of the sun term for a slab (albedo 1, the worst case).
 * @param {{ tau: number, muSun: number, phase: object, octaves: Array<[number, number, number]> }} o octave factors [a^i, b^i, c^i]
 */
export function sunFluxRatio({ tau, muSun, phase, octaves, kappa = Infinity, quadrature = FULL }) {
  const nodes = depthNodes(tau, quadrature.depth);
  return fluxFromParts(nodes, tau, muSun, octaves, kappa, azimuthSums(phase, octaves, muSun, quadrature), escapeWeights(nodes, tau, quadrature), quadrature);
}

/** The grid the validator checks (optical depths and sun cosines of clouds, thin to thick, low to high sun). */
export const ENERGY_GRID = Object.freeze({ tau: [0.1, 0.3, 1, 2, 3, 5, 10, 30, 100, 1000], muSun: [0.005, 0.01, 0.02, 0.05, 0.1, 0.25, 0.5, 0.75, 1] });

/**
 * The largest F_out/F_in of the octaves over ENERGY_GRID, and where. The angular part is computed once
 * per sun cosine and the escape part once per τ (the same sums as sunFluxRatio at each point).
 */
export function worstSunFluxRatio(phase, octaves, kappa = Infinity, { grid = ENERGY_GRID, quadrature = FULL } = {}) {
  const angular = grid.muSun.map((muSun) => azimuthSums(phase, octaves, muSun, quadrature));
  let worst = { ratio: 0, tau: 0, muSun: 0 };
  for (const tau of grid.tau) {
    const nodes = depthNodes(tau, quadrature.depth), E = escapeWeights(nodes, tau, quadrature);
    grid.muSun.forEach((muSun, j) => {
      const ratio = fluxFromParts(nodes, tau, muSun, octaves, kappa, angular[j], E, quadrature);
      if (ratio > worst.ratio) worst = { ratio, tau, muSun };
    });
  }
  return worst;
}

/**
 * F_out / F_in of the sky term for a slab under unit sky radiance above and unit ground radiance
 * below (F_in = 2π), with H = clamp(½ − ¾ gEff μ) and t(τ) = 1/(1 + kτ) (medium/skyLight.js).
 */
export function skyFluxRatio({ tau, gEff, diffusion }) {
  const nodes = depthNodes(tau), MU = FULL.mu;
  let out = 0;
  for (const sign of [1, -1]) for (let m = 0; m < MU.x.length; m++) {
    const mu = MU.x[m], H = Math.min(1, Math.max(0, 0.5 - 0.75 * gEff * sign * mu));
    let L = 0;
    nodes.t.forEach((t, k) => {
      const j = H / (1 + diffusion * t) + (1 - H) / (1 + diffusion * (tau - t));
      L += (j * Math.exp(-(sign > 0 ? t : tau - t) / mu) / mu) * nodes.w[k];
    });
    out += L * mu * MU.w[m] * 2 * Math.PI;
  }
  return out / (2 * Math.PI);
}
