// The cardinal cubic spline η³ (Unser, Aldroubi & Eden 1991, "Fast B-spline transforms for continuous
// image representation and interpolation", IEEE PAMI 13(3), §II): the kernel that interpolates samples
// with a cubic B-spline, η³(x) = √3 Σ_j z^|j| β³(x − j), z = √3 − 2 (the pole of the B-spline's
// prefilter, eq. 2.13). Its support is infinite but it decays as |z|^|x| ≈ 0.27^|x|, so a few taps of it
// carry detail near the pixel scale at nearly its speed (lesson 10, "What the history loses by being
// carried"); truncated, it is corrected (least norm) to reproduce the low-order polynomials exactly,
// so smooth content moves at exactly its speed. The resolve kernel evaluates each tap's weight as a
// cubic in the fraction t, fitted here once in float64.

const Z = Math.sqrt(3) - 2;

/** The cubic B-spline β³(x). */
export function bspline3(x) {
  const a = Math.abs(x);
  return a < 1 ? 2 / 3 - a * a + (a * a * a) / 2 : a < 2 ? ((2 - a) ** 3) / 6 : 0;
}

/** η³(x): the cardinal cubic spline (series to |j| ≤ 40: |z|⁴⁰ < 1e-22). */
export function cardinalCubic(x) {
  let s = 0;
  for (let j = Math.floor(x) - 40; j <= Math.floor(x) + 41; j++) s += Z ** Math.abs(j) * bspline3(x - j);
  return Math.sqrt(3) * s;
}

/** Solve A λ = r (small dense system, partial pivoting). */
function solve(A, r) {
  const n = r.length, a = A.map((row, i) => [...row, r[i]]);
  for (let i = 0; i < n; i++) {
    let p = i;
    for (let j = i + 1; j < n; j++) if (Math.abs(a[j][i]) > Math.abs(a[p][i])) p = j;
    [a[i], a[p]] = [a[p], a[i]];
    for (let j = i + 1; j < n; j++) { const f = a[j][i] / a[i][i]; for (let k = i; k <= n; k++) a[j][k] -= f * a[i][k]; }
  }
  const x = Array(n).fill(0);
  for (let i = n - 1; i >= 0; i--) { let s = a[i][n]; for (let k = i + 1; k < n; k++) s -= a[i][k] * x[k]; x[i] = s / a[i][i]; }
  return x;
}

/**
 * Weights of taps first…first+taps−1 (offsets from ⌊p − ½⌋) at fraction t ∈ [0, 1): η³(k − t), plus
 * the least-norm correction Σ_m λ_m x^m (x = k − t) that makes Σ w x^m = δ_m0 for m < moments.
 * @returns {number[]}
 */
export function cardinalWeights(t, first, taps, moments) {
  const xs = Array.from({ length: taps }, (_, i) => first + i - t), w = xs.map(cardinalCubic);
  const G = Array.from({ length: moments }, (_, i) => Array.from({ length: moments }, (_, j) => xs.reduce((s, x) => s + x ** (i + j), 0)));
  const r = Array.from({ length: moments }, (_, m) => (m === 0 ? 1 : 0) - w.reduce((s, v, n) => s + v * xs[n] ** m, 0));
  const lam = solve(G, r);
  return w.map((v, n) => v + lam.reduce((s, l, m) => s + l * xs[n] ** m, 0));
}

/**
 * Each tap's weight as a polynomial in t (coefficients, constant first), fitted by least squares at
 * degree `degree` on 64 Chebyshev points of [0, 1]. η³ is a cubic in t on each tap's unit interval,
 * and so is the corrected weight (the fit at degree 3 is exact, test/cardinal-spline.test.js); the
 * fit throws if its residual exceeds 1e-9, so a degree too low is an error, not a silent approximation.
 */
export function cardinalPolynomials(first, taps, moments, degree = 3) {
  const ts = Array.from({ length: 64 }, (_, i) => 0.5 - 0.5 * Math.cos((Math.PI * (i + 0.5)) / 64));
  const rows = ts.map((t) => cardinalWeights(t, first, taps, moments));
  // Fit in the variable s = 2t − 1 (well conditioned), then expand to powers of t.
  const V = ts.map((t) => Array.from({ length: degree + 1 }, (_, d) => (2 * t - 1) ** d));
  const VtV = Array.from({ length: degree + 1 }, (_, i) => Array.from({ length: degree + 1 }, (_, j) => V.reduce((s, v) => s + v[i] * v[j], 0)));
  return Array.from({ length: taps }, (_, k) => {
    const cs = solve(VtV, Array.from({ length: degree + 1 }, (_, i) => V.reduce((s, v, n) => s + v[i] * rows[n][k], 0)));
    // (2t − 1)^d = Σ_e C(d, e) 2^e t^e (−1)^{d−e}
    const ct = Array(degree + 1).fill(0);
    for (let d = 0; d <= degree; d++) { let c = 1; for (let e = 0; e <= d; e++) { ct[e] += cs[d] * c * 2 ** e * (-1) ** (d - e); c = (c * (d - e)) / (e + 1); } }
    const worst = Math.max(...ts.map((t, n) => Math.abs(ct.reduceRight((a, c) => a * t + c, 0) - rows[n][k])));
    if (!(worst < 1e-9)) throw new Error(`cardinalPolynomials: tap ${first + k} fits to ${worst.toExponential(2)} at degree ${degree}`);
    return ct;
  });
}
