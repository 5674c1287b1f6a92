// Weather-shaped density in TSL (lesson 03). Mirrors validation/reference/weather.js term by term;
// see references/weather-volume-and-reconstruction.md §2 for the model. Per layer k at altitude h:
//   hn = (h − base)/(top − base)                       position in the layer
//   P  = smoothstep(0, rampUp, hn)·(1 − smoothstep(1 − rampDown, 1, hn))   vertical profile
//   w  = W_k(weather uv advected)·coverage;  c = w^(1 − 0.7·anvilBias·hn)    coverage, anvil widening
//   S  = shape noise (advected);  shaped = saturate((S − (1 − c))/c)
//   M  = c·P·mix(S, shaped, cloudType)·(1 + precipitation·(1 − hn))          shaped mass
//   e  = erosion·(1 − 0.7·hn)   (declared orientation: erosion strongest at the base → wispy bases)
//   ρk = densityScale·max(0, M − e·D·(1 − saturate(M)))                    detail only erodes
import { float, vec2, vec3, texture, texture3D, smoothstep, saturate, mix, max, pow, select, If } from 'three/tsl';

/** Names of the two horizontal axes and the up axis for a slab shell. */
export const axesFor = (shell) => (shell.kind === 'slab' && shell.up === 'y' ? { up: 'y', h: ['x', 'z'] } : { up: 'z', h: ['x', 'y'] });


/**
 * @param {object} density normalized weather density (config.medium.density)
 * @param {{ weatherMap: import('three/webgpu').Texture, shape: import('three/webgpu').Texture, detail: import('three/webgpu').Texture }} textures
 * @param {{ time: import('three/tsl').UniformNode }} uniforms
 * @returns {{ altitude: (p) => Node, sample: (p) => Node, upperBound: (p) => Node }}
 *   upperBound: densityScale·(1 + precipitation)·c·P — the density with shape and erosion at their
 *   maximum (they only lower it); smooth at weather-map scale, so it is the occupancy signal for adaptive steps
 */
export function weatherDensityNode(density, textures, uniforms) {
  const shell = density.shell, ax = axesFor(shell);
  const t = uniforms.time;
  const A = vec3(...density.advection);
  const altitude = shell.kind === 'sphere'
    ? (p) => p.sub(vec3(...shell.planetCenter)).length().sub(shell.planetRadius)
    : (p) => p[ax.up];
  const horizontal = (p) => vec2(p[ax.h[0]], p[ax.h[1]]);
  const Ah = vec2(density.advection[ax.h[0] === 'x' ? 0 : 1], density.advection[ax.h[1] === 'y' ? 1 : 2]);

  /** Per-layer terms shared by the density and its bound: position in the layer, profile, coverage. */
  const layerTerms = (L, p, hn) => {
    const P = smoothstep(0, Math.max(L.profile.rampUp, 1e-4), hn)
      .mul(float(1).sub(smoothstep(1 - Math.max(L.profile.rampDown, 1e-4), 1, hn)));
    const wOffset = Ah.add(vec2(...L.motion.weather)).mul(t);
    const uvW = horizontal(p).sub(vec2(...density.weatherMap.origin)).sub(wOffset).div(vec2(...density.weatherMap.extent));
    const w = texture(textures.weatherMap, uvW).level(0)[L.channel].mul(L.coverage).max(0);
    const c = select(w.greaterThan(0), pow(w, float(1).sub(hn.mul(0.7 * L.anvilBias))), float(0));
    return { P, c };
  };
  /** Evaluate `perLayer(L, hn)` for the (single) layer containing p's altitude; 0 outside every layer. */
  const inLayer = (p, perLayer) => {
    const h = altitude(p), out = float(0).toVar();
    for (const L of density.layers) {
      const hn = h.sub(L.base).div(L.top - L.base);
      If(hn.greaterThanEqual(0).and(hn.lessThanEqual(1)), () => { out.assign(perLayer(L, hn)); });
    }
    return out;
  };

  const sample = (p) => inLayer(p, (L, hn) => {
    const { P, c } = layerTerms(L, p, hn);
    const S = texture3D(textures.shape, p.sub(A.add(vec3(...L.motion.shape)).mul(t)).div(L.shapeScale)).level(0).r;
    const shaped = saturate(S.sub(float(1).sub(c)).div(max(c, 1e-4)));
    const M = c.mul(P).mul(mix(S, shaped, L.cloudType)).mul(float(1).add(float(1).sub(hn).mul(L.precipitation)));
    const D = texture3D(textures.detail, p.sub(A.add(vec3(...L.motion.detail)).mul(t)).div(L.detailScale)).level(0).r;
    const e = float(1).sub(hn.mul(0.7)).mul(L.erosion);
    return max(M.sub(e.mul(D).mul(float(1).sub(saturate(M)))), 0).mul(L.densityScale);
  });

  const upperBound = (p) => inLayer(p, (L, hn) => {
    const { P, c } = layerTerms(L, p, hn);
    return c.mul(P).mul(L.densityScale * (1 + L.precipitation));
  });
  return { altitude, sample, upperBound };
}
