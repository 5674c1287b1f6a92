// Generated 3D noise volumes, made on the GPU by TSL compute into Storage3DTextures:
//   shape  — Perlin–Worley (Schneider 2015, "The real-time volumetric cloudscapes of Horizon Zero Dawn"):
//            Perlin fBm dilated by an inverted-Worley fBm, so billows have rounded, cellular edges;
//   detail — inverted-Worley fBm at higher frequency, used only to erode.
// Both tile with the texture (period = 1 in uvw), are r32float in [0, 1], linear-filtered with repeat
// wrap and no mipmaps. A recipe (kind, size, seed, octaves, base frequency) fully determines the volume;
// `NoiseVolumeCache` regenerates a volume only when its recipe changes.
import { createResource, describeTexture } from '../resources.js';
import { Fn, instanceIndex, textureStore, uvec3, ivec3, vec3, vec4, float, int, uint, floor, fract, min, max, mix, clamp, dot, Loop, If, Return } from 'three/tsl';

/** Base lattice frequencies (cells per tile) of the first octave; octave k doubles it. */
export const NOISE_BASE_FREQUENCY = { shape: 4, detail: 4 };

/** Fixed contrast window applied to Perlin–Worley so the shape spans [0, 1] (part of the recipe). */
export const SHAPE_CONTRAST = [0.4, 0.9];

/** @typedef {{ kind: 'shape'|'detail', size: number, seed: number, octaves: number }} NoiseRecipe */

/** A canonical string for a recipe (includes the algorithm version, so a change of code is a change of recipe). */
export const recipeKey = (r) => `${r.kind}-v2:size=${r.size}:seed=${r.seed}:octaves=${r.octaves}:f0=${NOISE_BASE_FREQUENCY[r.kind]}`;

// PCG-style integer hash (Jarzynski & Olano 2020, "Hash functions for GPU rendering", pcg).
const pcg = (v) => {
  const state = v.mul(uint(747796405)).add(uint(2891336453));
  const word = state.shiftRight(state.shiftRight(uint(28)).add(uint(4))).bitXor(state).mul(uint(277803737));
  return word.shiftRight(uint(22)).bitXor(word);
};
const hash3 = (c, seed) => pcg(uint(c.x).add(pcg(uint(c.y).add(pcg(uint(c.z).add(pcg(seed)))))));
const toUnit = (h) => float(h.bitAnd(uint(0xffffff))).div(16777216);
const wrapCell = (c, period) => c.mod(period).add(period).mod(period);      // ints, periodic lattice

/** Tileable inverted Worley noise (1 − distance to the nearest feature point, one per cell). */
const worley = (p, period, seed) => {
  const cell = ivec3(floor(p)).toVar(), f = fract(p).toVar();
  const dMin = float(1e9).toVar();
  Loop({ start: int(-1), end: int(2), type: 'int', name: 'ox' }, ({ ox }) => {
    Loop({ start: int(-1), end: int(2), type: 'int', name: 'oy' }, ({ oy }) => {
      Loop({ start: int(-1), end: int(2), type: 'int', name: 'oz' }, ({ oz }) => {
        const o = ivec3(ox, oy, oz);
        const c = wrapCell(cell.add(o), period);
        const h = hash3(c, seed);
        const feature = vec3(toUnit(h), toUnit(pcg(h)), toUnit(pcg(pcg(h))));
        const d = vec3(o).add(feature).sub(f);
        dMin.assign(min(dMin, dot(d, d)));
      });
    });
  });
  return clamp(float(1).sub(dMin.sqrt()), 0, 1);
};

/** Tileable Perlin gradient noise in about [−1, 1] (quintic fade; gradient from the hashed corner). */
const perlin = (p, period, seed) => {
  const cell = ivec3(floor(p)).toVar(), f = fract(p).toVar();
  const u = f.mul(f).mul(f).mul(f.mul(f.mul(6).sub(15)).add(10));
  const corner = (dx, dy, dz) => {
    const o = ivec3(dx, dy, dz);
    const h = hash3(wrapCell(cell.add(o), period), seed);
    const g = vec3(toUnit(h), toUnit(pcg(h)), toUnit(pcg(pcg(h)))).mul(2).sub(1);
    return dot(g, f.sub(vec3(o)));
  };
  const x00 = mix(corner(0, 0, 0), corner(1, 0, 0), u.x), x10 = mix(corner(0, 1, 0), corner(1, 1, 0), u.x);
  const x01 = mix(corner(0, 0, 1), corner(1, 0, 1), u.x), x11 = mix(corner(0, 1, 1), corner(1, 1, 1), u.x);
  return mix(mix(x00, x10, u.y), mix(x01, x11, u.y), u.z).mul(1.5);
};

/** fBm of a tileable noise: octave k at frequency f0·2^k, amplitude 2^−k, normalized to unit total weight. */
const fbm = (noise, uvw, f0, octaves, seed) => {
  let sum = float(0), weight = 0;
  for (let k = 0; k < octaves; k++) {
    const freq = f0 * 2 ** k, a = 0.5 ** k;
    sum = sum.add(noise(uvw.mul(freq), int(freq), seed.add(uint(k * 1013))).mul(a));
    weight += a;
  }
  return sum.div(weight);
};

const remap = (v, lo, hi, a, b) => float(a).add(v.sub(lo).div(hi.sub(lo)).mul(float(b).sub(a)));

/**
 * Build the compute kernel that fills `texture` from `recipe`.
 * @param {import('three/webgpu').Storage3DTexture} texture
 * @param {NoiseRecipe} recipe
 */
export function noiseKernel(texture, recipe) {
  const N = recipe.size, f0 = NOISE_BASE_FREQUENCY[recipe.kind];
  return Fn(() => {
    If(instanceIndex.greaterThanEqual(uint(N * N * N)), () => { Return(); });
    const x = instanceIndex.mod(N), y = instanceIndex.div(N).mod(N), z = instanceIndex.div(N * N);
    const uvw = vec3(float(x), float(y), float(z)).add(0.5).div(N).toVar();
    const seed = uint(recipe.seed);
    let value;
    if (recipe.kind === 'shape') {
      const p = fbm(perlin, uvw, f0, recipe.octaves, seed).mul(0.5).add(0.5);        // Perlin fBm in [0, 1]
      const w = fbm(worley, uvw, f0 * 2, recipe.octaves, seed.add(uint(7919)));       // inverted Worley fBm
      const pw = remap(p, w.sub(1), float(1), 0, 1);                                  // Perlin–Worley, ≈ [0.4, 0.9]
      value = clamp(pw.sub(SHAPE_CONTRAST[0]).div(SHAPE_CONTRAST[1] - SHAPE_CONTRAST[0]), 0, 1);   // stretch to [0, 1]
    } else {
      value = clamp(fbm(worley, uvw, f0 * 2, recipe.octaves, seed), 0, 1);
    }
    textureStore(texture, uvec3(x, y, z), vec4(value, 0, 0, 1)).toWriteOnly();
  })().compute(N * N * N, [64]);
}

/** An explicitly configured r32float, tileable, linear, mip-free 3D texture (resources.js: shapeNoise / detailNoise). */
export const createNoiseTexture = (kind, size) => createResource(kind === 'shape' ? 'shapeNoise' : 'detailNoise', [size, size, size], null, `${kind}Noise`);

/**
 * The generated volumes of a page, shared by every node: one texture per recipe, generated by its
 * kernel once per renderer (on first use) and kept while its recipe is wanted. Asking for a new
 * recipe of a kind drops the unused volumes of that kind; nothing is regenerated while a recipe
 * stays the same.
 */
export class NoiseVolumeCache {
  constructor() { this.entries = new Map(); this.generations = 0; }

  /**
   * A volume for `recipe` (created, not yet generated); pair with release().
   * @param {NoiseRecipe} recipe
   * @returns {{ texture: import('three/webgpu').Storage3DTexture, recipe: NoiseRecipe, key: string }}
   */
  acquire(recipe) {
    const key = recipeKey(recipe);
    let e = this.entries.get(key);
    if (!e) {
      for (const [k, other] of this.entries) if (other.recipe.kind === recipe.kind && other.users === 0) { this._drop(other); this.entries.delete(k); }
      const texture = createNoiseTexture(recipe.kind, recipe.size);
      e = { texture, recipe: { ...recipe }, key, users: 0, kernel: noiseKernel(texture, recipe), renderers: new WeakSet() };
      this.entries.set(key, e);
    }
    e.users++;
    return e;
  }

  release(entry) { entry.users = Math.max(0, entry.users - 1); }

  /** Generate the volume on `renderer` unless it already was (one compute dispatch). */
  prepare(renderer, entry) {
    if (entry.renderers.has(renderer)) return false;
    renderer.compute(entry.kernel);
    entry.renderers.add(renderer);
    this.generations++;
    return true;
  }

  /** The registry entry of a volume this cache made. */
  describe(entry) { return describeTexture(entry.texture, 'NoiseVolumeCache'); }

  _drop(e) { e.texture.dispose(); e.kernel.dispose(); }

  /** Free the volumes no node uses (the cache keeps them for the next node with the same recipe until then). */
  trim() {
    for (const [k, e] of this.entries) if (e.users === 0) { this._drop(e); this.entries.delete(k); }
  }

  /** Dispose every volume no node uses; used ones are regenerated on their next prepare(). */
  reset() {
    for (const [k, e] of this.entries) { if (e.users === 0) { this._drop(e); this.entries.delete(k); } else e.renderers = new WeakSet(); }
  }
}

/** The page's cache of generated volumes. */
export const noiseVolumes = new NoiseVolumeCache();
