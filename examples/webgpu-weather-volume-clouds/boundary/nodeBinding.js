// The clouds() node at the boundary: standalone it builds the snapshots it renders from out of its
// params; bound (sky.bindBoundary(scheduler)) it takes clock, wind, coverage and sun from the
// scheduler's last presentation. Same kernels, same uniforms either way: binding costs no GPU work.
import { lightAsSky } from '../config/index.js';
import { CloudBoundaryError } from './errors.js';
import { physicsInstant } from './time.js';
import { environmentForcingSnapshot } from './forcing.js';
import { lightingTransportSnapshot } from './lighting.js';

/** The part of normalized params the boundary treats as physics: the medium without the wind, clock and coverage it supplies. */
export function boundaryPhysics(p) {
  const { advection, time, coverageScale, ...density } = p.medium.density;
  return { medium: { ...p.medium, density } };
}

/** Standalone snapshots of a node (its sun already followed for this frame). */
export function standaloneSnapshots(node, context, revision = 0) {
  const u = node.state.uniforms, d = node.params.medium.density, t = physicsInstant(context.clockId, u.time.value);
  const range = d.kind === 'weather' ? [Math.min(...d.layers.map((L) => L.base)), Math.max(...d.layers.map((L) => L.top))] : [0, 0];
  return {
    forcing: environmentForcingSnapshot({ context, snapshotId: 'standalone/forcing', revision, publisher: 'clouds-standalone', sampleInstant: t,
      airVelocity: d.kind === 'weather' ? [...d.advection] : [0, 0, 0], altitudeRange: range }),
    // The node's sun is the irradiance at the clouds: no atmospheric factor left to apply.
    lighting: lightingTransportSnapshot({ context, snapshotId: 'standalone/lighting', revision, publisher: 'clouds-standalone', sampleInstant: t,
      directionToSun: u.directionToSun.value.toArray(), solarIrradiance: u.irradiance.value.toArray() }),
  };
}

// #region lesson-11-follow
/**
 * Bound: this frame's presentation → clock, wind, displacement, coverage, sun. A new latched velocity
 * is a uniform change (it re-windows the majorant grid); the displacement the wind has not carried as
 * v·t enters as an offset of the texture phases (CloudState.displacementOffset).
 */
export function followBoundary(node) {
  const pres = node.boundary.lastPresentation;
  if (!pres) throw new CloudBoundaryError('boundary', 'not-presented', 'the bound scheduler has no presentation: call scheduler.present(instant) before rendering');
  const r = pres.render, u = node.state.uniforms, d = node.params.medium.density;
  if (r.airVelocity.some((v, i) => v !== d.advection[i])) {
    const p = { ...node.params, medium: { ...node.params.medium, density: { ...d, advection: [...r.airVelocity] } } };
    node.params = p; node.state.setParams(p); node.macrocells?.setDensity(p.medium.density);
  }
  u.time.value = r.time; u.coverageScale.value = r.coverageScale;
  node.state.displacementOffset = r.airDisplacement.map((x, i) => x - r.airVelocity[i] * r.time);
  node.state.setSun(r.directionToSun, r.irradiance);
  if (node.skyLight) node.state.sky = lightAsSky(node.skyLight);   // the sky light stays the params' (or the HemisphereLight's)
}
// #endregion
