// Weather-shaped density in TSL (lesson 03), camera-relative. Mirrors validation/reference/weather.js
// term by term; references/weather-volume-and-reconstruction.md §2 states the model. Per layer k at
// normalized height hn (layer terms in medium/layerTerms.js):
//   c  = coverageAt(scaledCoverage(W_k(uv advected)))         coverage, anvil widening
//   q  = x + turbulence(x)                                    bounded distortion of the noise lookups only
//   S  = shape noise at q (advected);  shaped = saturate((S − (1 − c))/c)
//   M  = c·P·mix(S, shaped, t)·(1 + precipitation·(1 − hn))   shaped mass; t = cloudType or the map's typeChannel
//   e  = erosion·(1 − 0.7·hn)   (erosion strongest at the base → wispy bases)
//   ρk = densityScale·max(0, M − e·D(q)·(1 − saturate(M)))                 detail only erodes
// The majorant (coverage × profile × mass ceiling) ignores shape, detail and turbulence: all three
// only move or lower ρ inside it, so it stays an upper bound whatever they do.
import { float, vec2, vec3, texture, texture3D, saturate, mix, max, If } from 'three/tsl';
import { profile, coverageAt, scaledCoverage, massCeiling } from './layerTerms.js';
import { altitudeNode, horizontalNode } from './shellNode.js';

/** Offsets (uvw) of the detail volume giving the three components of the turbulence vector. */
export const TURBULENCE_OFFSETS = [[0, 0, 0], [0.31, 0.57, 0.13], [0.71, 0.19, 0.47]];

/**
 * @param {object} density normalized weather density (config.medium.density)
 * @param {{ weatherMap, shape, detail }} textures
 * @param {import('../state/CloudState.js').CloudState} state
 * @returns {{ altitude, sample, majorant }} functions of a camera-relative position node
 */
export function weatherDensity(density, textures, state) {
  const altitude = altitudeNode(density.shell, state.geometry), horizontal = horizontalNode(density.shell);
  const ext = vec2(...density.weatherMap.extent), scale = state.uniforms.coverageScale;

  /** The weather texel of layer k at x (its coverage channel, and its cloud-type channel when it has one). */
  const texel = (k, x) => texture(textures.weatherMap, horizontal(x).div(ext).add(state.layers[k].weather)).level(0);
  const coverage = (L, w, hn) => coverageAt(L, scaledCoverage(L, w[L.channel], scale), hn);
  /** Evaluate `perLayer(L, k, hn)` for the (single) layer holding x's altitude; 0 outside every layer. */
  const inLayer = (x, perLayer) => {
    const h = altitude(x), out = float(0).toVar();
    density.layers.forEach((L, k) => {
      const hn = h.sub(L.base).div(L.top - L.base);
      If(hn.greaterThanEqual(0).and(hn.lessThanEqual(1)), () => { out.assign(perLayer(L, k, hn)); });
    });
    return out;
  };
  const detailAt = (L, k, q) => texture3D(textures.detail, q.div(L.detailScale).add(state.layers[k].detail)).level(0).r;
  const turbulent = (L, k, x) => {
    if (!(L.turbulence.amplitude > 0)) return x;
    const uvw = x.div(L.turbulence.scale).add(state.layers[k].turbulence);
    const comp = TURBULENCE_OFFSETS.map((o) => texture3D(textures.detail, uvw.add(vec3(...o))).level(0).r.mul(2).sub(1));
    return x.add(vec3(...comp).mul(L.turbulence.amplitude));
  };

  // #region lesson-03-density
  const sample = (x) => inLayer(x, (L, k, hn) => {
    const w = texel(k, x), c = coverage(L, w, hn), q = turbulent(L, k, x);
    const S = texture3D(textures.shape, q.div(L.shapeScale).add(state.layers[k].shape)).level(0).r;
    const shaped = saturate(S.sub(float(1).sub(c)).div(max(c, 1e-4)));
    // mix(S, shaped, t) ≤ 1 for t in [0, 1], so the majorant holds; an app's own weather texture is not validated, so t is clamped.
    const type = L.typeChannel ? saturate(w[L.typeChannel]) : float(L.cloudType);
    const M = c.mul(profile(L, hn)).mul(mix(S, shaped, type)).mul(float(1).add(float(1).sub(hn).mul(L.precipitation)));
    const e = float(1).sub(hn.mul(0.7)).mul(L.erosion);
    return max(M.sub(e.mul(detailAt(L, k, q)).mul(float(1).sub(saturate(M)))), 0).mul(L.densityScale);
  });
  // #endregion

  const majorant = (x) => inLayer(x, (L, k, hn) => coverage(L, texel(k, x), hn).mul(profile(L, hn)).mul(massCeiling(L)));
  return { altitude, sample, majorant };
}
