// The fit's basis images: one float64 march per reference scene gives, per pixel, every term the
// lighting approximations are linear combinations of —
//   sun[i][α][γ][κ] = Σ steps  w · σs · E · p(cosθ; γ·g) · e^{−α τ☉} · P_κ^i
//     (octave i is (i, α = a^i, γ = c^i) with weight b^i; P_κ = (1 − e^{−κτ↑})(1 − e^{−κτ↓}) the chance
//     that scattered light meets the cloud again, κ = ∞ the classic octaves)
//   sky[form][k][γs][up|down] = Σ steps w · σs · P_hemi(μ_out; γs·ḡ) · f_k(τ↑ or τ↓)
// with w = T (1 − e^{−σt h})/σt the energy-conserving step weight of lesson 01, τ↑/τ↓ the optical
// depth straight up/down to the medium's bounds (converged), f_k(τ) = 1/(1 + kτ) ("diffusion") or
// e^{−kτ} ("exp"), and P_hemi the hemisphere's in-scatter (medium/skyLight.js). Node only (workers).
import { Worker, isMainThread, parentPort, workerData } from 'node:worker_threads';
import { availableParallelism } from 'node:os';
import { cameraBasis, rayDirection, stratifiedOffsets } from '../../examples/webgpu-weather-volume-clouds/camera-model.js';
import { evaluatePhase } from '../../examples/webgpu-weather-volume-clouds/medium/phase.js';
import { escapeProbability } from '../../examples/webgpu-weather-volume-clouds/medium/shell.js';
import { densitySampler, rayBox, oneMinusExpOverX, greyExtinction } from '../reference/integrator.js';

export const SUN_ALPHA = [1, 0.7, 0.5, 0.35, 0.25, 0.18, 0.125, 0.09, 0.0625, 0.045, 0.03, 0.02, 0.01, 0.005, 0];
export const SUN_GAMMA = [1, 0.8, 0.6, 0.4, 0.2, 0];
export const OCTAVES = 6;
export const KAPPA = [0.5, 1, 2, 4, Infinity];
/** P_κ: the chance that light scattered at a point with vertical optical depths τ↑, τ↓ scatters again (two-stream escape). */
export const rescatter = escapeProbability;
export const SKY_K = [0.002, 0.005, 0.01, 0.02, 0.05, 0.1, 0.2, 0.3, 0.5, 1];
export const SKY_GAMMA = [0, 0.25, 0.5, 0.75, 1];
export const SKY_FORMS = ['diffusion', 'exp'];
const f = { diffusion: (k, t) => 1 / (1 + k * t), exp: (k, t) => Math.exp(-k * t) };

/** Mean cosine of a phase config (g of HG / Cornette–Shanks is close; the dual lobe's weighted g). */
export const meanCosine = (p) => (p.kind === 'dualLobe' ? p.w1 * p.g1 + p.w2 * p.g2 : p.kind === 'isotropic' ? 0 : p.g);

/** Fraction of an isotropic upper hemisphere's light scattered into a direction with up-component μ (first-moment form, clamped). */
export const hemiUp = (mu, gbar) => Math.min(1, Math.max(0, 0.5 - 0.75 * gbar * mu));

function scalePhase(phase, c) {
  if (phase.kind === 'dualLobe') return { ...phase, g1: phase.g1 * c, g2: phase.g2 * c };
  if (phase.kind === 'isotropic') return phase;
  return { ...phase, g: phase.g * c };
}

export const basisSize = () => ({ sun: OCTAVES * SUN_ALPHA.length * SUN_GAMMA.length * KAPPA.length, sky: SKY_FORMS.length * SKY_K.length * SKY_GAMMA.length * 2 });
export const sunIndex = (ia, ig, i = 0, ik = KAPPA.length - 1) => ((i * SUN_ALPHA.length + ia) * SUN_GAMMA.length + ig) * KAPPA.length + ik;
export const skyIndex = (form, ik, ig, down) => (((SKY_FORMS.indexOf(form) * SKY_K.length + ik) * SKY_GAMMA.length + ig) * 2) + (down ? 1 : 0);

/** Rows [rowStart, rowEnd) of a grid-density config: per pixel the sun and sky basis sums (averaged over sub-pixel rays). */
export function renderBasisRows(config, data, { primarySteps, lightSteps, verticalSteps, subpixel, rowStart, rowEnd }) {
  const cam = config.camera, W = cam.width, m = config.medium, d = m.density;
  const rho = densitySampler(d, data), betaT = greyExtinction(m), betaS = m.betaS[0], E = config.sun.irradiance[0];
  const sun = config.sun.directionToSun, bmin = d.boundsMin, bmax = d.boundsMax, gbar = meanCosine(m.phase);
  const basis = cameraBasis(cam), offsets = stratifiedOffsets(subpixel), B = basisSize();
  const sunOut = new Float64Array((rowEnd - rowStart) * W * B.sun), skyOut = new Float64Array((rowEnd - rowStart) * W * B.sky);
  const phases = SUN_GAMMA.map((g) => scalePhase(m.phase, g));
  const column = (x, dir) => {            // τ straight up (dir = 1) or down (−1) to the box
    const len = dir > 0 ? bmax[2] - x[2] : x[2] - bmin[2], dl = len / verticalSteps;
    let s = 0;
    for (let j = 0; j < verticalSteps; j++) s += rho([x[0], x[1], x[2] + dir * (j + 0.5) * dl]);
    return s * dl * betaT;
  };
  for (let py = rowStart; py < rowEnd; py++) for (let px = 0; px < W; px++) {
    const k = (py - rowStart) * W + px;
    for (const [ox, oy] of offsets) {
      const dir = rayDirection(basis, px + ox, py + oy, W, cam.height), o = basis.origin;
      const cosF = dir[0] * basis.forward[0] + dir[1] * basis.forward[1] + dir[2] * basis.forward[2];
      const [b0, b1] = rayBox(o, dir, bmin, bmax), t0 = Math.max(b0, cam.near / cosF), t1 = Math.min(b1, cam.far / cosF);
      if (!(t1 > t0)) continue;
      const cosT = dir[0] * sun[0] + dir[1] * sun[1] + dir[2] * sun[2];
      const ph = phases.map((p) => evaluatePhase(p, cosT));
      const hemi = SKY_GAMMA.map((g) => hemiUp(-dir[2], g * gbar));
      const h = (t1 - t0) / primarySteps;
      let T = 1;
      for (let i = 0; i < primarySteps; i++) {
        const t = t0 + (i + 0.5) * h, x = [o[0] + dir[0] * t, o[1] + dir[1] * t, o[2] + dir[2] * t];
        const r = rho(x);
        if (r <= 0) continue;
        const sigmaT = r * betaT, w = (T * h * oneMinusExpOverX(sigmaT * h) * r * betaS) / offsets.length;
        const tl = Math.max(rayBox(x, sun, bmin, bmax)[1], 0), dl = tl / lightSteps;
        let tauSun = 0;
        for (let j = 0; j < lightSteps; j++) tauSun += rho([x[0] + sun[0] * (j + 0.5) * dl, x[1] + sun[1] * (j + 0.5) * dl, x[2] + sun[2] * (j + 0.5) * dl]);
        tauSun *= dl * betaT;
        const up = column(x, 1), down = column(x, -1);
        const P = KAPPA.map((kk) => rescatter(kk, up, down));
        SUN_ALPHA.forEach((a, ia) => {
          const e = Math.exp(-a * tauSun) * E * w;
          SUN_GAMMA.forEach((_, ig) => KAPPA.forEach((_, ik) => {
            let pw = e * ph[ig];
            for (let i = 0; i < OCTAVES; i++) { sunOut[k * B.sun + sunIndex(ia, ig, i, ik)] += pw; pw *= P[ik]; }
          }));
        });
        for (const form of SKY_FORMS) SKY_K.forEach((kk, ik) => {
          const fu = f[form](kk, up), fd = f[form](kk, down);
          SKY_GAMMA.forEach((_, ig) => {
            skyOut[k * B.sky + skyIndex(form, ik, ig, false)] += w * hemi[ig] * fu;
            skyOut[k * B.sky + skyIndex(form, ik, ig, true)] += w * (1 - hemi[ig]) * fd;
          });
        });
        T *= Math.exp(-sigmaT * h);
      }
    }
  }
  return { rowStart, rowEnd, sun: sunOut, sky: skyOut };
}

/** All rows on worker threads. */
export async function renderBasis(config, data, opts, threads = availableParallelism()) {
  const H = config.camera.height, W = config.camera.width, B = basisSize(), bands = Math.min(threads, H);
  const parts = await Promise.all(Array.from({ length: bands }, (_, b) => new Promise((ok, fail) => {
    const w = new Worker(new URL(import.meta.url), { workerData: { config, data, opts: { ...opts, rowStart: Math.floor((b * H) / bands), rowEnd: Math.floor(((b + 1) * H) / bands) } } });
    w.once('message', ok); w.once('error', fail);
  })));
  const sun = new Float64Array(W * H * B.sun), sky = new Float64Array(W * H * B.sky);
  for (const p of parts) { sun.set(p.sun, p.rowStart * W * B.sun); sky.set(p.sky, p.rowStart * W * B.sky); }
  return { width: W, height: H, sun, sky };
}

if (!isMainThread && workerData?.opts?.rowEnd !== undefined) parentPort.postMessage(renderBasisRows(workerData.config, workerData.data, workerData.opts));
