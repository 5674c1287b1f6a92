// The density field of a normalized medium as TSL functions of a camera-relative position:
// `sample(x)` → ρ (dimensionless; σ = ρ·β), `majorant(x)` → an upper bound of ρ around x that is
// smooth at weather-map scale (used to grow steps), `globalMajorant` → max ρ anywhere (a number or
// a uniform node; early exit bounds what the rest of a ray can add with it).
import { texture3D } from 'three/tsl';
import { weatherDensity } from './weatherDensity.js';
import { weatherGlobalMajorant } from '../state/CloudState.js';

/**
 * @param {object} density normalized medium.density
 * @param {{ densityGrid?, weatherMap?, shape?, detail? }} textures
 * @param {import('../state/CloudState.js').CloudState} state
 */
export function densityField(density, textures, state) {
  const g = state.geometry;
  if (density.kind === 'grid') {
    // Voxel centres at (i + ½)/n of the box; the sampler clamps to the edge value over the outer half voxel.
    const sample = (x) => texture3D(textures.densityGrid, x.sub(g.boxMin).div(g.boxMax.sub(g.boxMin))).level(0).r;
    // Trilinear interpolation never exceeds the largest voxel: the data's maximum bounds ρ everywhere.
    let max = 0;
    for (const v of density.data ?? [1]) if (v > max) max = v;
    return { sample, majorant: sample, globalMajorant: max };
  }
  if (density.kind === 'box') {
    const u = state.uniforms.boxValue;
    return { sample: () => u, majorant: () => u, globalMajorant: u };
  }
  const w = weatherDensity(density, textures, state);
  return { sample: w.sample, majorant: w.majorant, globalMajorant: weatherGlobalMajorant(density) };
}
