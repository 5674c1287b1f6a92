// The density field of a normalized medium as TSL functions of a camera-relative position:
// `sample(x)` → ρ (dimensionless; σ = ρ·β), `majorant(x)` → an upper bound of ρ around x that is
// smooth at weather-map scale (used to grow steps), `ceiling` → max ρ anywhere (a number).
import { texture3D } from 'three/tsl';
import { weatherDensity } from './weatherDensity.js';
import { weatherDensityCeiling } from '../state/CloudState.js';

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
    return { sample, majorant: sample, ceiling: 1 };
  }
  if (density.kind === 'box') {
    const u = state.uniforms.boxValue;
    return { sample: () => u, majorant: () => u, ceiling: density.value };
  }
  const w = weatherDensity(density, textures, state);
  return { sample: w.sample, majorant: w.majorant, ceiling: weatherDensityCeiling(density) };
}
