// Ray intervals in TSL (mirrors validation/reference/intervals.js): the segments a primary ray
// marches, and the distance a light ray marches toward the sun. Each helper returns plain JS arrays
// of TSL nodes, unrolled at build time over the shell's CPU-merged occupied altitude bands.
import { vec2, vec3, float, dot, max, min, select, abs } from 'three/tsl';
import { rayBoxNode } from './rayBoxNode.js';

/** Ray/sphere intersection as vec2(t0, t1); empty when t1 < t0. */
export function raySphereNode(o, d, centre, radius) {
  const oc = o.sub(centre);
  const b = dot(oc, d);
  const disc = b.mul(b).sub(dot(oc, oc).sub(radius * radius));
  const s = max(disc, 0).sqrt();
  return select(disc.lessThan(0), vec2(1e30, -1e30), vec2(b.negate().sub(s), b.negate().add(s)));
}

/**
 * Primary-ray segments for a normalized density, clipped to [tMin, tMax].
 * @returns {Array<{ t0: Node, t1: Node }>} a segment is empty when t1 <= t0
 */
export function primarySegments(density, o, d, tMin, tMax) {
  const clip = (a, b, hi = tMax) => ({ t0: max(a, tMin), t1: min(b, hi) });
  if (density.kind !== 'weather') {
    const hit = rayBoxNode(o, d, vec3(...density.boundsMin), vec3(...density.boundsMax));
    return [clip(hit.x, hit.y)];
  }
  const shell = density.shell, out = [];
  if (shell.kind === 'sphere') {
    const c = vec3(...shell.planetCenter), R = shell.planetRadius;
    const planet = raySphereNode(o, d, c, R);
    const hi = select(planet.y.greaterThan(planet.x).and(planet.x.greaterThan(0)), min(tMax, planet.x), tMax);   // the planet is opaque
    for (const [lo, top] of density.bands) {
      const a = raySphereNode(o, d, c, R + top), b = raySphereNode(o, d, c, R + lo);
      const hitsInner = b.y.greaterThan(b.x);
      out.push(clip(a.x, select(hitsInner, min(a.y, b.x), a.y), hi));
      out.push(clip(select(hitsInner, max(a.x, b.y), float(1e30)), a.y, hi));
    }
    return out;
  }
  const up = shell.up === 'y' ? 'y' : 'z';
  const du = d[up], ou = o[up];
  const dSafe = select(abs(du).lessThan(1e-12), float(1e-12), du);   // parallel rays: huge ± t, inside or empty
  for (const [lo, top] of density.bands) {
    const ta = float(lo).sub(ou).div(dSafe), tb = float(top).sub(ou).div(dSafe);
    out.push(clip(min(ta, tb), max(ta, tb)));
  }
  return out;
}

/**
 * Distance from x toward the sun to where the light ray leaves the medium; −1 when the planet blocks it.
 * @param {Node} sun unit direction to the sun
 * @param {number} cap maximum light-march distance (m)
 */
export function sunExitNode(density, x, sun, cap) {
  if (density.kind !== 'weather') {
    return max(rayBoxNode(x, sun, vec3(...density.boundsMin), vec3(...density.boundsMax)).y, 0);
  }
  const shell = density.shell, top = density.bands[density.bands.length - 1][1];
  if (shell.kind === 'sphere') {
    const c = vec3(...shell.planetCenter), R = shell.planetRadius;
    const planet = raySphereNode(x, sun, c, R), outer = raySphereNode(x, sun, c, R + top);
    const blocked = planet.y.greaterThan(planet.x).and(planet.x.greaterThan(0)).and(planet.x.lessThan(outer.y));
    return select(blocked, float(-1), min(max(outer.y, 0), cap));
  }
  const up = shell.up === 'y' ? 'y' : 'z';
  return select(sun[up].greaterThan(1e-6), min(max(float(top).sub(x[up]).div(sun[up]), 0), cap), float(cap));
}
