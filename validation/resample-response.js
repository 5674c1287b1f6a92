// Closed-form frequency response of one history resample (lesson 10, "What the history loses by being
// carried"): the textbook weights of the resolve kernel's filters (temporal/resolveKernel.js), and how a
// resample at fraction f carries a sinusoid of ω rad/px — its phase speed (carried shift ÷ true shift;
// 1 is exact) and its gain. Used by npm run bench:transport; unit-tested against the closed forms.

import { cardinalWeights } from '../examples/webgpu-weather-volume-clouds/temporal/cardinalSpline.js';

/** Weights of one resample at fraction t ∈ [0, 1): [tap offset from ⌊p − ½⌋, weight], normalized as the kernel does. */
export const RESAMPLE_FILTERS = {
  // Catmull–Rom (Keys 1981, a = −½): 4 taps.
  catmullRom: (t) => { const t2 = t * t, t3 = t2 * t; return [[-1, -0.5 * t3 + t2 - 0.5 * t], [0, 1.5 * t3 - 2.5 * t2 + 1], [1, -1.5 * t3 + 2 * t2 + 0.5 * t], [2, 0.5 * t3 - 0.5 * t2]]; },
  // Lanczos-3: sinc(x)·sinc(x/3), 6 taps.
  lanczos3: (t) => [-2, -1, 0, 1, 2, 3].map((k) => { const x = k - t, px = Math.PI * x; return [k, Math.abs(x) < 1e-9 ? 1 : 3 * Math.sin(px) * Math.sin(px / 3) / (px * px)]; }),
  // Keys' six-point cubic convolution (Keys 1981, §IV, third order): 6 taps, reproduces cubics.
  keys6: (t) => [-2, -1, 0, 1, 2, 3].map((k) => [k, keysKernel(k - t)]),
  // The cardinal cubic spline η³ (Unser et al. 1991) over 6 taps, corrected to reproduce linear ramps.
  cardinal6: (t) => cardinalWeights(t, -2, 6, 2).map((w, i) => [i - 2, w]),
  // η³ over 8 taps, corrected to reproduce cubics.
  cardinal8: (t) => cardinalWeights(t, -3, 8, 4).map((w, i) => [i - 3, w]),
};

/** Keys' third-order kernel W(x) (1981, eq. 27). */
function keysKernel(x) {
  const a = Math.abs(x);
  if (a <= 1) return (4 / 3) * a ** 3 - (7 / 3) * a ** 2 + 1;
  if (a <= 2) return (-7 / 12) * a ** 3 + 3 * a ** 2 - (59 / 12) * a + 5 / 2;
  if (a <= 3) return a ** 3 / 12 - (2 / 3) * a ** 2 + (7 / 4) * a - 3 / 2;
  return 0;
}

/**
 * One resample at fraction f applied to e^{iωx}: H(ω) = Σ w_k e^{−iωk}. speed = −arg H / (ω f), gain = |H|.
 * @param {(t: number) => Array<[number, number]>} weights @param {number} f @param {number} omega rad/px
 */
export function resampleResponse(weights, f, omega) {
  const w = weights(f), s = w.reduce((a, [, x]) => a + x, 0);
  let re = 0, im = 0;
  for (const [k, x] of w) { re += (x / s) * Math.cos(omega * k); im -= (x / s) * Math.sin(omega * k); }
  return { speed: -Math.atan2(im, re) / (omega * f), gain: Math.hypot(re, im) };
}

/** The largest gain of one resample at fraction f over ω ∈ (0, π] (above 1: repeated resampling grows that frequency). */
export const maxResampleGain = (weights, f, n = 200) => Math.max(...Array.from({ length: n }, (_, i) => resampleResponse(weights, f, ((i + 1) / n) * Math.PI).gain));

/** The table bench:transport writes: each filter at f = 0.01, 0.1, 0.25, 0.5 and ω = π/4, π/2, 3π/4. */
export function dispersionTable() {
  const r = (x) => ({ speed: +x.speed.toFixed(3), gain: +x.gain.toFixed(4) });
  return Object.fromEntries(Object.entries(RESAMPLE_FILTERS).map(([name, wf]) => [name, [0.01, 0.1, 0.25, 0.5].map((f) => ({ f,
    quarterPi: r(resampleResponse(wf, f, Math.PI / 4)), halfPi: r(resampleResponse(wf, f, Math.PI / 2)), threeQuarterPi: r(resampleResponse(wf, f, (3 * Math.PI) / 4)),
    maxGain: +maxResampleGain(wf, f).toFixed(4) }))]));
}
