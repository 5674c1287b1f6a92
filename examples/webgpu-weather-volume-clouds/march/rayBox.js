// Slab ray/AABB intersection in TSL: returns vec2(tEnter, tExit); the interval is empty when tExit <= tEnter.
import { Fn, vec2, vec3, float, select, abs, max, min } from 'three/tsl';

// A zero direction component would divide by zero (indeterminate in WGSL); nudge it to ±1e-12
// so the slab test still sees "parallel and inside" (huge ± t) or "parallel and outside" (empty).
const safeComponent = (c) => select(abs(c).lessThan(1e-12), float(1e-12), c);

export const rayBoxNode = /*@__PURE__*/ Fn(([origin, dir, boundsMin, boundsMax]) => {
  const d = vec3(safeComponent(dir.x), safeComponent(dir.y), safeComponent(dir.z));
  const a = boundsMin.sub(origin).div(d);
  const b = boundsMax.sub(origin).div(d);
  const lo = min(a, b), hi = max(a, b);
  return vec2(max(max(lo.x, lo.y), lo.z), min(min(hi.x, hi.y), hi.z));
});
