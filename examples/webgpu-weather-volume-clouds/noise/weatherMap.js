// Procedural weather maps, generated in the library (browser-safe, deterministic from a seed). Each
// rgba channel holds either a layer's coverage or a cloud-type field. Everything tiles: every lattice
// is periodic over the map, so opposite edges match.
//
// Recipe "weather-pw-v2" (the default):
//   coverage — Perlin–Worley (Schneider 2015): a tileable Perlin fBm dilated by an inverted-Worley
//              fBm, PW = W + P·(1 − W), thresholded at its (1 − q) quantile so a fraction q of the
//              map is covered, with a soft ramp over the top 20 % of the range above the threshold;
//   type     — a low-frequency Perlin fBm (2 octaves) mapped through its own ranks to a uniform
//              [0, 1] field: 0 stratiform … 1 cumuliform (a layer reads it with `typeChannel`).
// Recipe "weather-fbm-v1": value-noise fBm coverage (kept for fixtures rendered with it).
import { mulberry32 } from './blueNoise.js';

export const WEATHER_MAP_ALGORITHMS = Object.freeze(['pw-v2', 'fbm-v1']);

const fade = (t) => t * t * t * (t * (t * 6 - 15) + 10);
const wrap = (i, n) => ((i % n) + n) % n;

/** Tileable fBm of a per-octave lattice function `octave(f, rnd) → (u, v) ↦ value`, normalized by Σ amplitudes. */
function fbm(size, seed, octaves, f0, octave) {
  const out = new Float64Array(size * size);
  let norm = 0;
  for (let o = 0; o < octaves; o++) {
    const f = f0 << o, amp = 0.5 ** o, at = octave(f, mulberry32(seed * 7919 + o));
    for (let y = 0; y < size; y++) for (let x = 0; x < size; x++) out[x + size * y] += amp * at(((x + 0.5) / size) * f, ((y + 0.5) / size) * f);
    norm += amp;
  }
  return out.map((v) => v / norm);
}

/** Value noise (v1): smoothstep-interpolated lattice values in [0, 1]. */
const valueOctave = (f, rnd) => {
  const L = Float64Array.from({ length: f * f }, () => rnd()), at = (i, j) => L[wrap(i, f) + f * wrap(j, f)];
  return (u, v) => {
    const i = Math.floor(u), j = Math.floor(v), a = u - i, b = v - j, sa = a * a * (3 - 2 * a), sb = b * b * (3 - 2 * b);
    return (at(i, j) * (1 - sa) + at(i + 1, j) * sa) * (1 - sb) + (at(i, j + 1) * (1 - sa) + at(i + 1, j + 1) * sa) * sb;
  };
};

/** Perlin gradient noise mapped to [0, 1] (quintic fade, unit gradients from a seeded lattice). */
const perlinOctave = (f, rnd) => {
  const G = Array.from({ length: f * f }, () => { const t = 2 * Math.PI * rnd(); return [Math.cos(t), Math.sin(t)]; });
  const dotAt = (i, j, dx, dy) => { const g = G[wrap(i, f) + f * wrap(j, f)]; return g[0] * dx + g[1] * dy; };
  return (u, v) => {
    const i = Math.floor(u), j = Math.floor(v), a = u - i, b = v - j, sa = fade(a), sb = fade(b);
    const n0 = dotAt(i, j, a, b) * (1 - sa) + dotAt(i + 1, j, a - 1, b) * sa;
    const n1 = dotAt(i, j + 1, a, b - 1) * (1 - sa) + dotAt(i + 1, j + 1, a - 1, b - 1) * sa;
    return Math.min(1, Math.max(0, 0.5 + 0.7071 * (n0 * (1 - sb) + n1 * sb)));   // |n| ≤ √2/2 in 2-D
  };
};

/** Inverted Worley: 1 − distance to the nearest of one seeded feature point per cell (clamped to [0, 1]). */
const worleyOctave = (f, rnd) => {
  const P = Array.from({ length: f * f }, () => [rnd(), rnd()]);
  return (u, v) => {
    const i = Math.floor(u), j = Math.floor(v);
    let d2 = Infinity;
    for (let dj = -1; dj <= 1; dj++) for (let di = -1; di <= 1; di++) {
      const p = P[wrap(i + di, f) + f * wrap(j + dj, f)], dx = i + di + p[0] - u, dy = j + dj + p[1] - v;
      d2 = Math.min(d2, dx * dx + dy * dy);
    }
    return Math.max(0, 1 - Math.sqrt(d2));
  };
};

/** Threshold a field at its (1 − q) quantile with a soft ramp: a fraction q of the texels end above 0. */
function thresholdToCoverage(field, q) {
  const sorted = Float64Array.from(field).sort();
  const lo = sorted[0], hi = sorted[sorted.length - 1];
  const thr = q >= 1 ? lo - 1e-6 * ((hi - lo) || 1) : sorted[Math.min(sorted.length - 1, Math.floor((1 - q) * sorted.length))];   // q = 1: every texel above 0
  const span = (hi - thr) || 1;
  return field.map((v) => Math.min(1, Math.max(0, (v - thr) / (0.2 * span))));
}

// #region lesson-07-weather
/** The Perlin–Worley field before thresholding: W + P·(1 − W) (Perlin fBm dilated by inverted-Worley fBm). */
export function perlinWorleyField(size, seed, octaves = 4, f0 = 4) {
  const P = fbm(size, seed, octaves, f0, perlinOctave), W = fbm(size, seed + 7, Math.max(1, octaves - 1), f0, worleyOctave);
  return P.map((p, i) => W[i] + p * (1 - W[i]));
}

/** Coverage channel (size², x fastest) with a fraction q of texels above zero. */
export function coverageChannel(size, seed, q, octaves = 4, f0 = 4, algorithm = 'pw-v2') {
  return thresholdToCoverage(algorithm === 'fbm-v1' ? fbm(size, seed, octaves, f0, valueOctave) : perlinWorleyField(size, seed, octaves, f0), q);
}
// #endregion

/** Cloud-type channel: a uniform [0, 1] field at one or two cells per tile (stratiform 0 … cumuliform 1). */
export function cloudTypeChannel(size, seed, f0 = 2) {
  const f = fbm(size, seed, 2, f0, perlinOctave);
  const order = Array.from(f.keys()).sort((a, b) => f[a] - f[b]), out = new Float64Array(f.length);
  order.forEach((idx, rank) => { out[idx] = (rank + 0.5) / f.length; });
  return out;
}

/**
 * @param {number} size texels per side (square map)
 * @param {Array<{ seed: number, coverage?: number, type?: boolean, octaves?: number, f0?: number } | null>} channels r, g, b, a
 * @param {{ algorithm?: 'pw-v2' | 'fbm-v1' }} [o]
 * @returns {Float32Array} size²·4 values in [0, 1], x fastest
 */
export function makeWeatherMap(size, channels, { algorithm = 'pw-v2' } = {}) {
  if (!WEATHER_MAP_ALGORITHMS.includes(algorithm)) throw new RangeError(`weatherMap algorithm: must be one of ${WEATHER_MAP_ALGORITHMS.join(', ')}, got ${algorithm}`);
  const out = new Float32Array(size * size * 4);
  channels.forEach((c, k) => {
    if (!c) return;
    const ch = c.type ? cloudTypeChannel(size, c.seed, c.f0 ?? 2) : c.coverage > 0 ? coverageChannel(size, c.seed, c.coverage, c.octaves, c.f0, algorithm) : null;
    if (ch) for (let i = 0; i < size * size; i++) out[4 * i + k] = ch[i];
  });
  return out;
}

const CHANNELS = ['r', 'g', 'b', 'a'];

/**
 * The map of a normalized `weatherMap.procedural` recipe ({ seed, octaves, cellsPerTile, coverage[4],
 * typeChannel? }) at `size` (square maps). The channel named by `typeChannel` holds the cloud-type field.
 */
export function proceduralWeatherMap(recipe, size) {
  const n = size[0];
  if (size[1] !== n) throw new RangeError(`weatherMap.size: procedural maps are square, got ${size.join('×')}`);
  return makeWeatherMap(n, recipe.coverage.map((q, k) => (CHANNELS[k] === recipe.typeChannel
    ? { seed: recipe.seed + 101 * k, type: true }
    : { seed: recipe.seed + 101 * k, coverage: q, octaves: recipe.octaves, f0: recipe.cellsPerTile })), { algorithm: recipe.algorithm ?? 'pw-v2' });
}
