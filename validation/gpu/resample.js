// Browser side of lesson 08's history-resample gate: the resolve kernel's own history fetch
// (temporal/resolveKernel.js historyLoad) run over a known image at known positions, read back for
// validation/gates/history-resample.js, which resamples the same image in float64.
import { DataTexture, StorageTexture, RGBAFormat, FloatType, NearestFilter, Vector2 } from 'three/webgpu';
import { Fn, instanceIndex, textureStore, textureLoad, uint, int, ivec2, uvec2, vec4, float, uniform, If, Return } from 'three/tsl';
import { historyLoad } from '../../examples/webgpu-weather-volume-clouds/temporal/resolveKernel.js';
import { readTexture } from './readback.js';

/** An rgba32float texture read with textureLoad only (no filtering, no mips). */
function floatTexture(values, w, h) {
  const t = new DataTexture(Float32Array.from(values), w, h, RGBAFormat, FloatType);
  t.minFilter = t.magFilter = NearestFilter; t.generateMipmaps = false; t.needsUpdate = true;
  return t;
}
function storageTarget(w, h) {
  const t = new StorageTexture(w, h);
  t.type = FloatType; t.format = RGBAFormat; t.minFilter = t.magFilter = NearestFilter; t.generateMipmaps = false;
  return t;
}

export const RESAMPLE_SCENARIOS = {
  /**
   * historyLoad at each position of `positions` ([x, y] pairs, pixels, top-left origin) over `image`
   * (rgba, width×height) with ray ends aux.x and sample counts aux.y (`aux`, rgba), for every filter in
   * `filters`. Returns per filter the values (rgba) and [weight, count, 0, 0] per position.
   */
  async historyResample(renderer, { width, height, image, aux, positions, lnEnd, tolerance, filters }) {
    const n = positions.length / 2;
    const tex = floatTexture(image, width, height), auxTex = floatTexture(aux, width, height);
    const at = floatTexture(Array.from({ length: n * 4 }, (_, i) => (i % 4 < 2 ? positions[(i >> 2) * 2 + (i % 4)] : 0)), n, 1);
    const size = uniform(new Vector2(width, height)), out = {};
    for (const filter of filters) {
      const value = storageTarget(n, 1), extra = storageTarget(n, 1);
      const kernel = Fn(() => {
        If(instanceIndex.greaterThanEqual(uint(n)), () => { Return(); });
        const i = int(instanceIndex), p = textureLoad(at, ivec2(i, 0)).xy;
        const r = historyLoad(tex, auxTex, p, size, float(lnEnd), float(tolerance), filter);
        textureStore(value, uvec2(i, 0), r.value).toWriteOnly();
        textureStore(extra, uvec2(i, 0), vec4(r.weight, r.count, 0, 0)).toWriteOnly();
      })().compute(n, [64]);
      renderer.compute(kernel);
      out[filter] = { value: await readTexture(renderer, value, n, 1), extra: await readTexture(renderer, extra, n, 1) };
      kernel.dispose?.(); value.dispose(); extra.dispose();
    }
    tex.dispose(); auxTex.dispose(); at.dispose();
    return out;
  },
};
