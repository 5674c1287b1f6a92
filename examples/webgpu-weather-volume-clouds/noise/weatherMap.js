// Procedural weather maps, generated in the library (browser-safe, deterministic from a seed):
// one layer coverage per rgba channel. Recipe "weather-fbm-v1": a tileable value-noise fBm (octave k
// at cellsPerTile·2^k lattice cells per tile, amplitude 2^−k, seeded mulberry32 lattice),
// thresholded at its (1 − q) quantile so a fraction q of the map has coverage > 0, with a soft
// 0.2-wide ramp above the threshold. The map tiles: its lattice is periodic, so edges match.
import { mulberry32 } from './blueNoise.js';

function valueNoiseFbm(size, seed, octaves = 4, f0 = 4) {
  const out = new Float64Array(size * size);
  let norm = 0;
  for (let o = 0; o < octaves; o++) {
    const f = f0 << o, amp = 0.5 ** o, rnd = mulberry32(seed * 7919 + o);
    const lattice = Float64Array.from({ length: f * f }, () => rnd());
    const at = (i, j) => lattice[((i % f) + f) % f + f * (((j % f) + f) % f)];
    for (let y = 0; y < size; y++) for (let x = 0; x < size; x++) {
      const u = ((x + 0.5) / size) * f, v = ((y + 0.5) / size) * f;
      const i = Math.floor(u), j = Math.floor(v), a = u - i, b = v - j;
      const sa = a * a * (3 - 2 * a), sb = b * b * (3 - 2 * b);
      out[x + size * y] += amp * ((at(i, j) * (1 - sa) + at(i + 1, j) * sa) * (1 - sb) + (at(i, j + 1) * (1 - sa) + at(i + 1, j + 1) * sa) * sb);
    }
    norm += amp;
  }
  return out.map((v) => v / norm);
}

/** Coverage channel (size², x fastest) with a fraction q of texels above zero. */
export function coverageChannel(size, seed, q, octaves = 4, f0 = 4) {
  const f = valueNoiseFbm(size, seed, octaves, f0);
  const sorted = Float64Array.from(f).sort();
  const thr = q >= 1 ? -Infinity : sorted[Math.min(sorted.length - 1, Math.floor((1 - q) * sorted.length))];
  const span = (sorted[sorted.length - 1] - thr) || 1;
  return f.map((v) => Math.min(1, Math.max(0, (v - thr) / (0.2 * span))));
}

/**
 * @param {number} size texels per side (square map)
 * @param {Array<{ seed: number, coverage: number, octaves?: number, f0?: number } | null>} channels r, g, b, a
 * @returns {Float32Array} size²·4 coverages in [0, 1], x fastest
 */
export function makeWeatherMap(size, channels) {
  const out = new Float32Array(size * size * 4);
  channels.forEach((c, k) => {
    if (!c || !(c.coverage > 0)) return;
    const ch = coverageChannel(size, c.seed, c.coverage, c.octaves, c.f0);
    for (let i = 0; i < size * size; i++) out[4 * i + k] = ch[i];
  });
  return out;
}

/**
 * The map of a normalized `weatherMap.procedural` recipe ({ seed, octaves, cellsPerTile, coverage[4] })
 * at `size` (square maps; size[0] is used for both axes when they differ, so give equal sizes).
 */
export function proceduralWeatherMap(recipe, size) {
  const n = size[0];
  if (size[1] !== n) throw new RangeError(`weatherMap.size: procedural maps are square, got ${size.join('×')}`);
  return makeWeatherMap(n, recipe.coverage.map((q, k) => ({ seed: recipe.seed + 101 * k, coverage: q, octaves: recipe.octaves, f0: recipe.cellsPerTile })));
}
