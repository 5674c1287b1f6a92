// Shell geometry in TSL, in the camera-relative frame of state/CloudState.js (origin = the eye).
// Slab: altitude = camera altitude + x_up. Sphere (planet centre C, radius R, w = eye − C):
//   |w + x|² − R² = k0 + 2 w·x + x·x   with k0 = |w|² − R² computed in float64 on the CPU,
//   altitude h = (|w + x|² − R²) / (|w + x| + R)   (no cancellation of two planet-sized numbers).
// Ray/sphere roots use the stable form q = −(b + sign(b)√(b² − c)), roots q and c/q.
import { vec2, float, dot, select, sqrt, max, min } from 'three/tsl';
import { axisNames } from '../majorant/axes.js';

/** @returns {(x: Node) => Node} altitude above the shell's base surface (m) */
export function altitudeNode(shell, geometry) {
  if (shell.kind === 'sphere') {
    const R = shell.planetRadius, w = geometry.centreToCamera;
    return (x) => {
      const k = geometry.k0.add(dot(w, x).mul(2)).add(dot(x, x));
      return k.div(w.add(x).length().add(R));
    };
  }
  const up = axisNames(shell).up;
  return (x) => geometry.cameraAltitude.add(x[up]);
}

/** Weather-map horizontal coordinates (m, camera-relative) of x. */
export function horizontalNode(shell) {
  const h = axisNames(shell).h;
  return (x) => vec2(x[h[0]], x[h[1]]);
}

/**
 * Roots of t² + 2bt + c = 0 (a unit-direction ray against a sphere) as vec2(tNear, tFar);
 * vec2(1e30, −1e30) (empty) when the ray misses.
 */
export function sphereRoots(b, c) {
  const disc = b.mul(b).sub(c);
  const s = sqrt(max(disc, 0));
  const q = b.add(select(b.greaterThanEqual(0), s, s.negate())).negate();
  const safeQ = select(q.equal(0), float(-1e-30), q);
  const r0 = q, r1 = c.div(safeQ);
  return select(disc.lessThan(0), vec2(1e30, -1e30), vec2(min(r0, r1), max(r0, r1)));
}
