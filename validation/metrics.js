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

/**
 * Where an image's error sits in scale (the motion error's anatomy, npm run bench:tier-motion): each of
 * L's three channels (interleaved rgb, W×H) filtered separably with clamped edges — a (2r+1)² box, or a
 * Gaussian of σ pixels (taps to 3σ). Filtering both images before the relative RMSE keeps only the error
 * coarser than the filter; comparing against the filtered reference alone asks whether the image is a
 * blurred copy of it.
 */
export function filteredRgb(L, W, H, { box = 0, sigma = 0 } = {}) {
  if (!(L.length === 3 * W * H)) throw new RangeError(`filteredRgb: ${L.length} values is not 3 × ${W} × ${H}`);
  const r = box > 0 ? box : Math.ceil(3 * sigma), w = [];
  for (let k = -r; k <= r; k++) w.push(box > 0 ? 1 : sigma > 0 ? Math.exp(-(k * k) / (2 * sigma * sigma)) : k === 0 ? 1 : 0);
  const ws = w.reduce((a, b) => a + b, 0), tmp = new Float64Array(L.length), out = new Float64Array(L.length);
  const at = (v, n) => Math.min(n - 1, Math.max(0, v));
  for (let y = 0; y < H; y++) for (let x = 0; x < W; x++) for (let c = 0; c < 3; c++) {
    let s = 0; for (let k = -r; k <= r; k++) s += w[k + r] * L[3 * (y * W + at(x + k, W)) + c]; tmp[3 * (y * W + x) + c] = s / ws;
  }
  for (let y = 0; y < H; y++) for (let x = 0; x < W; x++) for (let c = 0; c < 3; c++) {
    let s = 0; for (let k = -r; k <= r; k++) s += w[k + r] * tmp[3 * (at(y + k, H) * W + x) + c]; out[3 * (y * W + x) + c] = s / ws;
  }
  return out;
}
