// The density field of a normalized medium as TSL functions of a camera-relative position:
// `sample(x)` → ρ (dimensionless; σ = ρ·β), `majorant(x)` → an upper bound of ρ around x that is
// smooth at weather-map scale (used to grow steps), `globalMajorant` → max ρ anywhere (a number or
// a uniform node; early exit bounds what the rest of a ray can add with it).
import { texture3D } from 'three/tsl';
import { weatherDensity } from './weatherDensity.js';
import { weatherGlobalMajorant } from '../state/CloudState.js';
import { dataMaximum } from './gridMajorant.js';

/**
 * @param {object} density normalized medium.density
 * @param {{ densityGrid?, weatherMap?, shape?, detail? }} textures
 * @param {import('../state/CloudState.js').CloudState} state
 */
export function densityField(density, textures, state) {
  const g = state.geometry;
  if (density.kind === 'grid') {
    // Voxel centres at (i + ½)/n of the box; the sampler clamps to the edge value over the outer half voxel.
    const uvw = (x) => x.sub(g.boxMin).div(g.boxMax.sub(g.boxMin));
    const sample = (x) => texture3D(textures.densityGrid, uvw(x)).level(0).r;
    // The majorant from the data (medium/gridMajorant.js, nearest): bounds ρ over one voxel around x, for any range of ρ.
    const majorant = textures.densityGridMajorant ? (x) => texture3D(textures.densityGridMajorant, uvw(x)).level(0).r : sample;
    return { sample, majorant, globalMajorant: dataMaximum(density.data ?? []) };
  }
  if (density.kind === 'box') {
    const u = state.uniforms.boxValue;
    return { sample: () => u, majorant: () => u, globalMajorant: u };
  }
  const w = weatherDensity(density, textures, state);
  return { sample: w.sample, majorant: w.majorant, globalMajorant: weatherGlobalMajorant(density) };
}
