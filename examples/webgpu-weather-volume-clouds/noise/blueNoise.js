// Deterministic spatiotemporal blue noise: void-and-cluster ranks (Ulichney 1993) on a toroidal grid, with a
// golden-ratio (R1) temporal offset per frame, plus the spectral measurements used to check it.
// Browser-safe: no Node imports, no Math.random, no Date. Every output is a pure function of its arguments.

/** Golden-ratio conjugate φ − 1 = (√5 − 1)/2: the R1 low-discrepancy step. */
export const GOLDEN_RATIO_CONJUGATE = 0.6180339887498949;

/** The one recipe the shipped texture uses; docs and assets cite this object. */
export const BLUE_NOISE_RECIPE = Object.freeze({
  algorithm: 'void-and-cluster',
  size: 64,
  sigma: 1.5,
  seed: 1,
  temporal: 'golden-ratio R1 offset per frame',
});

/**
 * mulberry32 (Tommy Ettinger, public domain): 32-bit state, period 2³², returns uniform floats in [0, 1).
 * Chosen for being tiny, fast and bit-identical in every JS engine (only Math.imul and 32-bit ops).
 * @param {number} seed 32-bit integer seed
 * @returns {() => number}
 */
export function mulberry32(seed) {
  let a = seed >>> 0;
  return function next() {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

function checkSize(size) {
  if (!Number.isInteger(size) || size < 2) throw new RangeError(`size must be an integer ≥ 2, got ${size}`);
}

/**
 * Toroidal Gaussian kernel as a size×size lookup: K[dy·size + dx] = exp(−r²/(2σ²)), r the wrapped distance.
 * @param {number} size @param {number} sigma @returns {Float64Array}
 */
function toroidalKernel(size, sigma) {
  const K = new Float64Array(size * size);
  const inv = 1 / (2 * sigma * sigma);
  for (let dy = 0; dy < size; dy++) {
    const wy = Math.min(dy, size - dy);
    for (let dx = 0; dx < size; dx++) {
      const wx = Math.min(dx, size - dx);
      K[dy * size + dx] = Math.exp(-(wx * wx + wy * wy) * inv);
    }
  }
  return K;
}

/**
 * E[i] += sign · K(i − p) for every texel i (toroidal). O(N), no modulo in the inner loop.
 * @param {Float64Array} E @param {Float64Array} K @param {number} size @param {number} p @param {number} sign
 */
function splat(E, K, size, p, sign) {
  const px = p % size, py = (p / size) | 0;
  for (let y = 0; y < size; y++) {
    let dy = y - py; if (dy < 0) dy += size;
    const row = y * size, krow = dy * size;
    // x ≥ px: dx = x − px ; x < px: dx = x − px + size
    for (let x = px; x < size; x++) E[row + x] += sign * K[krow + x - px];
    for (let x = 0; x < px; x++) E[row + x] += sign * K[krow + x - px + size];
  }
}

/** Index of max E among texels with pattern === value (lowest index wins ties). */
function argMaxWhere(E, pattern, value) {
  let best = -1, bestE = -Infinity;
  for (let i = 0; i < E.length; i++) if (pattern[i] === value && E[i] > bestE) { bestE = E[i]; best = i; }
  return best;
}

/** Index of min E among texels with pattern === value (lowest index wins ties). */
function argMinWhere(E, pattern, value) {
  let best = -1, bestE = Infinity;
  for (let i = 0; i < E.length; i++) if (pattern[i] === value && E[i] < bestE) { bestE = E[i]; best = i; }
  return best;
}

/** Energy field of the texels whose pattern equals `value`. */
function energyOf(pattern, value, K, size) {
  const E = new Float64Array(size * size);
  for (let i = 0; i < pattern.length; i++) if (pattern[i] === value) splat(E, K, size, i, 1);
  return E;
}

/**
 * Void-and-cluster (Ulichney 1993) blue-noise ranks on a toroidal size×size grid, deterministic from seed.
 *
 * Initial binary pattern: ⌊N/10⌋ distinct texels drawn by a seeded (mulberry32) partial Fisher–Yates shuffle.
 * Energy: Σ exp(−r²/(2σ²)) over set texels, toroidal r, maintained incrementally (O(N) per change).
 * Phase 0 relaxes it (move tightest cluster → largest void until the removed point is the void found);
 * phase 1 removes tightest clusters from the prototype assigning ranks count−1 … 0; phase 2 fills largest voids
 * from the prototype assigning ranks count … ⌊N/2⌋−1; phase 3 inverts roles (energy of the zeros, now the
 * minority) and turns the tightest cluster of zeros into a one, assigning ranks ⌊N/2⌋ … N−1.
 * Ties: lowest texel index.
 *
 * @param {number} size grid side (texels)
 * @param {{ seed?: number, sigma?: number }} [options]
 * @returns {Float32Array} (rank + 0.5)/N per texel, row-major, x fastest; every rank used exactly once
 */
export function voidAndCluster(size, { seed = 1, sigma = 1.5 } = {}) {
  checkSize(size);
  if (!(sigma > 0) || !Number.isFinite(sigma)) throw new RangeError(`sigma must be > 0, got ${sigma}`);
  if (!Number.isInteger(seed)) throw new RangeError(`seed must be an integer, got ${seed}`);
  const N = size * size;
  const K = toroidalKernel(size, sigma);
  const rand = mulberry32(seed);

  // Initial binary pattern: ~10% of texels at distinct seeded positions.
  const count = Math.max(1, Math.floor(N * 0.1));
  const perm = new Int32Array(N);
  for (let i = 0; i < N; i++) perm[i] = i;
  const proto = new Uint8Array(N);
  for (let i = 0; i < count; i++) {
    const j = i + Math.floor(rand() * (N - i));
    const t = perm[i]; perm[i] = perm[j]; perm[j] = t;
    proto[perm[i]] = 1;
  }

  // Phase 0: relax the initial pattern into a prototype binary pattern.
  const protoE = energyOf(proto, 1, K, size);
  for (let iter = 0, maxIter = 16 * N; iter < maxIter; iter++) {
    const c = argMaxWhere(protoE, proto, 1);
    proto[c] = 0; splat(protoE, K, size, c, -1);
    const v = argMinWhere(protoE, proto, 0);
    proto[v] = 1; splat(protoE, K, size, v, 1);
    if (v === c) break;
  }

  const rank = new Int32Array(N).fill(-1);

  // Phase 1: remove tightest clusters from the prototype, ranks count−1 … 0.
  {
    const pat = proto.slice(), E = protoE.slice();
    for (let r = count - 1; r >= 0; r--) {
      const c = argMaxWhere(E, pat, 1);
      pat[c] = 0; splat(E, K, size, c, -1);
      rank[c] = r;
    }
  }

  // Phase 2: fill largest voids from the prototype, ranks count … ⌊N/2⌋−1.
  const half = Math.floor(N / 2);
  const pat = proto.slice(), E = protoE.slice();
  for (let r = count; r < half; r++) {
    const v = argMinWhere(E, pat, 0);
    pat[v] = 1; splat(E, K, size, v, 1);
    rank[v] = r;
  }

  // Phase 3: zeros are the minority; their tightest cluster becomes a one, ranks ⌊N/2⌋ … N−1.
  const Ez = energyOf(pat, 0, K, size);
  for (let r = Math.max(half, count); r < N; r++) {
    const c = argMaxWhere(Ez, pat, 0);
    pat[c] = 1; splat(Ez, K, size, c, -1);
    rank[c] = r;
  }

  const out = new Float32Array(N);
  for (let i = 0; i < N; i++) out[i] = (rank[i] + 0.5) / N;
  return out;
}

/** fract(x) ∈ [0, 1) for double x (negative x wraps too). */
function fract(x) {
  return x - Math.floor(x);
}

/**
 * Spatiotemporal sequence: frame k = fract(base + k·φ⁻¹) per texel (the R1 / golden-ratio temporal scramble used
 * for first-sample offsets). Each frame keeps the spatial blue-noise spectrum (it is a cyclic relabelling of the
 * thresholds) and each texel gets a low-discrepancy temporal sequence.
 * @param {ArrayLike<number>} base values in [0, 1) (e.g. voidAndCluster output)
 * @param {number} frameIndex integer frame number
 * @returns {Float32Array} values in [0, 1)
 */
export function blueNoiseFrame(base, frameIndex) {
  if (!Number.isInteger(frameIndex)) throw new RangeError(`frameIndex must be an integer, got ${frameIndex}`);
  const offset = fract(frameIndex * GOLDEN_RATIO_CONJUGATE);
  const out = new Float32Array(base.length);
  for (let i = 0; i < base.length; i++) {
    const v = Math.fround(fract(base[i] + offset));
    out[i] = v < 1 ? v : 0; // float32 rounding can reach 1.0 just below the wrap; wrap it like fract would
  }
  return out;
}

/**
 * 2D power |F(u,v)|² of a mean-removed size×size real field via row DFTs then column DFTs (O(n³)).
 * @param {ArrayLike<number>} values @param {number} size @returns {Float64Array} row-major over (v, u)
 */
function powerSpectrum2D(values, size) {
  checkSize(size);
  const N = size * size;
  if (values.length !== N) throw new RangeError(`values.length ${values.length} ≠ size² ${N}`);
  let mean = 0;
  for (let i = 0; i < N; i++) mean += values[i];
  mean /= N;
  const cos = new Float64Array(size), sin = new Float64Array(size);
  for (let k = 0; k < size; k++) { cos[k] = Math.cos((2 * Math.PI * k) / size); sin[k] = Math.sin((2 * Math.PI * k) / size); }
  // Row DFTs: R[y, u] = Σ_x f(x, y) e^{−2πi ux/n}
  const rr = new Float64Array(N), ri = new Float64Array(N);
  for (let y = 0; y < size; y++) {
    const row = y * size;
    for (let u = 0; u < size; u++) {
      let sr = 0, si = 0;
      for (let x = 0, k = 0; x < size; x++, k = (k + u) % size) {
        const f = values[row + x] - mean;
        sr += f * cos[k]; si -= f * sin[k];
      }
      rr[row + u] = sr; ri[row + u] = si;
    }
  }
  // Column DFTs: F[v, u] = Σ_y R[y, u] e^{−2πi vy/n}
  const P = new Float64Array(N);
  for (let u = 0; u < size; u++) {
    for (let v = 0; v < size; v++) {
      let sr = 0, si = 0;
      for (let y = 0, k = 0; y < size; y++, k = (k + v) % size) {
        const a = rr[y * size + u], b = ri[y * size + u], c = cos[k], s = sin[k];
        // (a + ib)(c − is)
        sr += a * c + b * s; si += b * c - a * s;
      }
      P[v * size + u] = sr * sr + si * si;
    }
  }
  return P;
}

/** Radial frequency (cycles per tile) of DFT bin index k on an n-periodic axis. */
function signedFreq(k, size) {
  return k <= size / 2 ? k : k - size;
}

/**
 * Radially averaged power spectrum of a size×size real field (mean removed), bins 0 … ⌊size/2⌋
 * (bin b averages |F|² over frequencies with round(|f|) = b, |f| in cycles per tile; corners beyond size/2 are dropped).
 * @param {ArrayLike<number>} values @param {number} size @returns {Float64Array}
 */
export function radialPowerSpectrum(values, size) {
  const P = powerSpectrum2D(values, size);
  const nb = Math.floor(size / 2) + 1;
  const sum = new Float64Array(nb), cnt = new Float64Array(nb);
  for (let v = 0; v < size; v++) {
    const fv = signedFreq(v, size);
    for (let u = 0; u < size; u++) {
      const fu = signedFreq(u, size);
      const b = Math.round(Math.hypot(fu, fv));
      if (b < nb) { sum[b] += P[v * size + u]; cnt[b]++; }
    }
  }
  for (let b = 0; b < nb; b++) sum[b] = cnt[b] > 0 ? sum[b] / cnt[b] : 0;
  return sum;
}

/**
 * Fraction of (mean-removed) spectral energy at radial frequencies |f| < cutoff (cycles per tile, e.g. size/8),
 * over the full 2D spectrum (corners included). White noise gives ≈ π·cutoff²/size²; blue noise much less.
 * @param {ArrayLike<number>} values @param {number} size @param {number} cutoff @returns {number}
 */
export function lowFrequencyEnergyFraction(values, size, cutoff) {
  const P = powerSpectrum2D(values, size);
  let low = 0, total = 0;
  for (let v = 0; v < size; v++) {
    const fv = signedFreq(v, size);
    for (let u = 0; u < size; u++) {
      const fu = signedFreq(u, size);
      const p = P[v * size + u];
      total += p;
      if (Math.hypot(fu, fv) < cutoff) low += p;
    }
  }
  return total > 0 ? low / total : 0;
}

/**
 * Seeded uniform white noise (mulberry32) on a size×size grid: the spectral baseline.
 * @param {number} size @param {number} seed @returns {Float32Array}
 */
export function whiteNoiseField(size, seed) {
  checkSize(size);
  const rand = mulberry32(seed);
  const out = new Float32Array(size * size);
  for (let i = 0; i < out.length; i++) out[i] = rand();
  return out;
}

/** White-noise seeds averaged by blueNoiseSpectrumReport. */
export const WHITE_NOISE_SEEDS = Object.freeze([1, 2, 3, 4, 5, 6, 7, 8]);

/**
 * The published spectrum numbers: low-frequency (|f| < size/8 cycles per tile) energy fraction of the recipe's
 * void-and-cluster texture vs. the mean over WHITE_NOISE_SEEDS of seeded white noise of the same size.
 * @param {number} [size=64]
 * @returns {{ blueLowFraction: number, whiteLowFraction: number, cutoff: number, ratio: number }}
 */
export function blueNoiseSpectrumReport(size = BLUE_NOISE_RECIPE.size) {
  const cutoff = size / 8;
  const blue = voidAndCluster(size, { seed: BLUE_NOISE_RECIPE.seed, sigma: BLUE_NOISE_RECIPE.sigma });
  const blueLowFraction = lowFrequencyEnergyFraction(blue, size, cutoff);
  let whiteLowFraction = 0;
  for (const s of WHITE_NOISE_SEEDS) whiteLowFraction += lowFrequencyEnergyFraction(whiteNoiseField(size, s), size, cutoff);
  whiteLowFraction /= WHITE_NOISE_SEEDS.length;
  return { blueLowFraction, whiteLowFraction, cutoff, ratio: blueLowFraction / whiteLowFraction };
}

let tileValues = null;
/** The project's blue-noise tile (void-and-cluster, BLUE_NOISE_RECIPE), generated once per page. */
export function blueNoiseTile() {
  tileValues ??= voidAndCluster(BLUE_NOISE_RECIPE.size, { seed: BLUE_NOISE_RECIPE.seed, sigma: BLUE_NOISE_RECIPE.sigma });
  return { values: tileValues, size: BLUE_NOISE_RECIPE.size };
}
