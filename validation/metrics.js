// Image metrics for the gates. All sums in float64.

/** Relative RMSE: sqrt(Σ(a − b)² / Σ b²) over all given values (b is the reference). */
export function relativeRmse(a, b) {
  let num = 0, den = 0;
  for (let i = 0; i < b.length; i++) { const d = a[i] - b[i]; num += d * d; den += b[i] * b[i]; }
  return den > 0 ? Math.sqrt(num / den) : Math.sqrt(num);
}

/** Flux bias: (Σa − Σb)/Σb. */
export function fluxBias(a, b) {
  let sa = 0, sb = 0;
  for (let i = 0; i < b.length; i++) { sa += a[i]; sb += b[i]; }
  return (sa - sb) / sb;
}

/** Largest |a − b| / |b| over values whose reference magnitude is at least `floor`. */
export function maxRelativeError(a, b, floor = 0) {
  let m = 0;
  for (let i = 0; i < b.length; i++) if (Math.abs(b[i]) >= floor) m = Math.max(m, Math.abs(a[i] - b[i]) / Math.abs(b[i]));
  return m;
}

export function maxAbsError(a, b) {
  let m = 0;
  for (let i = 0; i < b.length; i++) m = Math.max(m, Math.abs(a[i] - b[i]));
  return m;
}

/** min/max/mean and NaN/Inf counts of a float array. */
export function stats(values) {
  let min = Infinity, max = -Infinity, sum = 0, n = 0, nanCount = 0, infCount = 0;
  for (const v of values) {
    if (Number.isNaN(v)) { nanCount++; continue; }
    if (!Number.isFinite(v)) { infCount++; continue; }
    if (v < min) min = v; if (v > max) max = v; sum += v; n++;
  }
  return { min: n ? min : 0, max: n ? max : 0, mean: n ? sum / n : 0, nanCount, infCount };
}

/** Split interleaved rgba (L.rgb, T) into radiance rgb and transmittance arrays. */
export function splitRadianceT(rgba) {
  const n = rgba.length / 4, L = new Float64Array(n * 3), T = new Float64Array(n);
  for (let i = 0; i < n; i++) { L[3 * i] = rgba[4 * i]; L[3 * i + 1] = rgba[4 * i + 1]; L[3 * i + 2] = rgba[4 * i + 2]; T[i] = rgba[4 * i + 3]; }
  return { L, T };
}

/** Nearest-rank percentile of samples (p in 0..100). */
export function percentile(samples, p) {
  const s = [...samples].sort((x, y) => x - y);
  if (!s.length) return NaN;
  return s[Math.min(s.length - 1, Math.max(0, Math.ceil((p / 100) * s.length) - 1))];
}

export const mean = (a) => { let s = 0; for (const v of a) s += v; return a.length ? s / a.length : 0; };
