// Ray intervals in TSL (mirrors validation/reference/intervals.js), camera-relative: the segments a
// primary ray marches, and the distance a light ray marches toward the sun. Each helper returns
// plain JS arrays of TSL nodes, unrolled at build time over the shell's CPU-merged altitude bands.
import { vec3, float, dot, max, min, select, abs } from 'three/tsl';
import { rayBoxNode } from './rayBox.js';
import { sphereRoots, altitudeNode } from '../medium/shellNode.js';
import { axisNames } from '../majorant/axes.js';

/**
 * Primary-ray segments from the eye along unit `d`, clipped to [tMin, tMax].
 * @param {object} density normalized density whose `bands` are the marched bands
 * @param {import('../state/CloudState.js').CloudState} state
 * @returns {Array<{ t0: Node, t1: Node }>} a segment is empty when t1 <= t0
 */
export function primarySegments(density, state, d, tMin, tMax) {
  const g = state.geometry;
  const clip = (a, b, hi = tMax) => ({ t0: max(a, tMin), t1: min(b, hi) });
  if (density.kind !== 'weather') {
    const hit = rayBoxNode(vec3(0), d, g.boxMin, g.boxMax);
    return [clip(hit.x, hit.y)];
  }
  const shell = density.shell, out = [];
  if (shell.kind === 'sphere') {
    const b = dot(g.centreToCamera, d).toVar();
    const edge = (a) => g.edgeC[state.sphereEdges.indexOf(a)];
    const planet = sphereRoots(b, g.k0);
    const hi = select(planet.y.greaterThan(planet.x).and(planet.x.greaterThan(0)), min(tMax, planet.x), tMax);   // the planet is opaque
    for (const [lo, top] of density.bands) {
      const outer = sphereRoots(b, edge(top)), inner = sphereRoots(b, edge(lo));
      const hitsInner = inner.y.greaterThan(inner.x);
      out.push(clip(outer.x, select(hitsInner, min(outer.y, inner.x), outer.y), hi));
      out.push(clip(select(hitsInner, max(outer.x, inner.y), float(1e30)), outer.y, hi));
    }
    return out;
  }
  // #region lesson-03-segments
  const up = axisNames(shell).up, du = d[up], alt = g.cameraAltitude;
  const dSafe = select(abs(du).lessThan(1e-12), float(1e-12), du);   // parallel rays: huge ± t, inside or empty
  for (const [lo, top] of density.bands) {
    const ta = float(lo).sub(alt).div(dSafe), tb = float(top).sub(alt).div(dSafe);
    out.push(clip(min(ta, tb), max(ta, tb)));
  }
  // #endregion
  return out;
}

/**
 * Distance from camera-relative x toward the sun to where the light ray leaves the medium;
 * −1 when the planet blocks it.
 * @param {Node} sun unit direction to the sun
 * @param {number} cap maximum light-march distance (m)
 */
export function sunExitNode(density, state, x, sun, cap) {
  const g = state.geometry;
  if (density.kind !== 'weather') return max(rayBoxNode(x, sun, g.boxMin, g.boxMax).y, 0);
  const shell = density.shell, top = density.bands[density.bands.length - 1][1];
  if (shell.kind === 'sphere') {
    const R = shell.planetRadius, w = g.centreToCamera;
    const kx = g.k0.add(dot(w, x).mul(2)).add(dot(x, x));            // |w + x|² − R²
    const b = dot(w, sun).add(dot(x, sun));
    const planet = sphereRoots(b, kx), outer = sphereRoots(b, kx.sub(top * (2 * R + top)));
    const blocked = planet.y.greaterThan(planet.x).and(planet.x.greaterThan(0)).and(planet.x.lessThan(outer.y));
    return select(blocked, float(-1), min(max(outer.y, 0), cap));
  }
  const up = axisNames(shell).up, alt = altitudeNode(shell, g)(x);
  return select(sun[up].greaterThan(1e-6), min(max(float(top).sub(alt).div(sun[up]), 0), cap), float(cap));
}
