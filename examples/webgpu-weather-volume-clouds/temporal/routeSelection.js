// `temporal.route: "auto"` (lesson 10): full resolution without history when the clouds' bound covers
// a small part of the image, the sparse route otherwise. The sparse route marches 1/s² of the pixels
// but pays a resolve at every output pixel and a temporal error; the full route pays a march only
// where a ray meets the bound (a ray that misses costs a depth load and a box test) and has no
// temporal error: each frame is a fresh pixel-centre estimate. So below some projected fraction the
// full route is cheaper (for a box or grid it dispatches only the bound's pixel rectangle:
// temporal/routeParts.js) and, from its first frame, within the routes' budget against the same march
// converged (lesson 10 gates both where the rule picks it; at its 2 % and 5 % bounds the sparse route
// is still above the budget 64 frames in, at 10 % within it but above the full route). The limit
// is per tier (TIER_ROUTE_BOUND_LIMITS), the crossover of paired A/B frame timings (ROUTE_AB_EVIDENCE,
// REDUCED_ROUTE_AB_EVIDENCE), re-measured by every run of the lesson-10 gates, which fail when the rule picks the route its own paired frames show slower (outside
// the hysteresis band about the limit, where the routes tie by construction).
import { Vector3 } from 'three/webgpu';
import { shellAxes } from '../majorant/axes.js';
import { crossoverOccupancy } from '../majorant/selection.js';

/**
 * Per image size, [projected bound fraction, p50 full ÷ p50 sparse] of the lesson-10 route A/B run the
 * limit was derived from (validation/gates/route-selection.js, 2026-12-21, the full route scissored to
 * the bound's rectangle; every gate run rewrites the table in validation/evidence/10-error-bounded-tiers.json):
 * crossovers 0.173 at 160×90 and 0.149 at 320×180. Before the scissor (2026-12-17) they were 0.103 and
 * 0.102 (limit 0.10). Runs made while another browser job shared the machine crossed at 0.083 and 0.12: measure alone.
 */
export const ROUTE_AB_EVIDENCE = Object.freeze([
  { width: 160, height: 90, points: [[0.02, 0.24], [0.0488, 0.385], [0.0975, 0.551], [0.2022, 1.175], [0.3957, 2.025], [0.8, 4.301]] },
  { width: 320, height: 180, points: [[0.0194, 0.207], [0.0506, 0.367], [0.0989, 0.737], [0.2004, 1.269], [0.4008, 2.143], [0.8, 4.267]] },
]);

/**
 * The same A/B for the reduced tier (32 steps, sparse ¼): npm run bench:tier-routes, 2026-12-22
 * (validation/evidence/tier-routes.json; the lesson-10 gates rerun it at 160×90): crossovers 0.289 at
 * 160×90 and 0.284 at 320×180. Fewer steps make the full route's march cheaper while the sparse route's
 * resolve at every pixel costs the same, so the full route stays cheaper to a larger bound.
 */
export const REDUCED_ROUTE_AB_EVIDENCE = Object.freeze([
  { width: 160, height: 90, points: [[0.0488, 0.257], [0.0975, 0.443], [0.2022, 0.693], [0.3022, 1.047], [0.3957, 1.273], [0.8, 2.828]] },
  { width: 320, height: 180, points: [[0.0506, 0.268], [0.0989, 0.447], [0.2004, 0.761], [0.3022, 1.051], [0.4008, 1.331], [0.8, 2.912]] },
]);

/** The limit from A/B evidence: the mean over sizes of where p50 full ÷ p50 sparse first reaches 1 (piecewise linear in the fraction). */
export const routeCrossover = (evidence) => evidence.reduce((a, e) => a + crossoverOccupancy(e.points), 0) / evidence.length;

/**
 * Per tier, the projected bound fraction below which "auto" runs the full route (routeCrossover of the
 * tier's evidence, to 0.01). Ultra and high: 0, the full route never. Their light samples are jittered
 * per frame (march.lightOffset "blueNoise") and the full route keeps no history, so its frames are as
 * noisy as one sample. In npm run bench:tier-routes (2026-12-22), at 2–10 % bounds and both sizes, the
 * high tier's full route read 17–19 % against the same march converged and its sparse ½ route 2.1–2.4 %
 * 64 frames in (budget 2 %); ultra's 11–12 % and 1.3–1.6 % (budget 1 %). So they stay sparse even where
 * their full route is the cheaper one (crossovers: high 0.233 and 0.214, ultra 0.116 and 0.107).
 */
export const TIER_ROUTE_BOUND_LIMITS = Object.freeze({ ultra: 0, high: 0, default: 0.16, reduced: 0.29 });

/** The default tier's limit (the one lesson 10's route A/B and its gates are built around). */
export const FULL_ROUTE_BOUND_LIMIT = TIER_ROUTE_BOUND_LIMITS.default;

/** The "auto" limit of a tier (TIER_ROUTE_BOUND_LIMITS); reference quality refuses "auto" (config/rules.js). */
export function routeBoundLimit(quality) {
  const limit = TIER_ROUTE_BOUND_LIMITS[quality];
  if (limit === undefined) throw new Error(`routeBoundLimit: no route limit for quality "${quality}" (one of ${Object.keys(TIER_ROUTE_BOUND_LIMITS).join(', ')})`);
  return limit;
}

/** A decision is only reversed when the fraction moves this factor past the limit (no flicker between routes). */
export const ROUTE_HYSTERESIS = 1.25;

/**
 * World-space box that holds every point a primary ray can march: the density's bounds (box, grid),
 * or for a slab the occupied altitude range within `march.maxDistance` of the eye, which the caller
 * gives as the longest ray's length (longestRay: maxDistance is a view depth). Null for a planet shell
 * (no finite screen bound is worth computing: its rays reach the shell in every direction above the horizon).
 * @param {object} density normalized density
 * @param {{ maxDistance: number }} march the longest ray's length as maxDistance
 * @param {number[]} eye camera position (m, world)
 * @returns {{ min: number[], max: number[] } | null}
 */
export function marchedBound(density, march, eye) {
  if (density.kind === 'box' || density.kind === 'grid') return { min: [...density.boundsMin], max: [...density.boundsMax] };
  if (density.kind !== 'weather' || density.shell.kind !== 'slab') return null;
  const a = shellAxes(density.shell), R = march.maxDistance, lo = [...eye].map((v) => v - R), hi = [...eye].map((v) => v + R);
  lo[a.up] = Math.max(lo[a.up], density.bands[0][0]); hi[a.up] = Math.min(hi[a.up], density.bands[density.bands.length - 1][1]);
  return lo[a.up] < hi[a.up] ? { min: lo, max: hi } : { min: [0, 0, 0], max: [0, 0, 0], empty: true };
}

const _p = /*@__PURE__*/ new Vector3();

/**
 * The longest primary ray (m) a camera's pixels can march: the march stops at a view depth of
 * maxDistance (march/cameraRays.js), so a ray at angle θ to the forward axis runs maxDistance / cos θ,
 * longest through the image's corners (view offsets included: the corners come from the inverse projection).
 */
export function longestRay(march, camera) {
  let cosMin = 1;
  for (let k = 0; k < 4; k++) {
    _p.set(k & 1 ? 1 : -1, k & 2 ? 1 : -1, 0.5).applyMatrix4(camera.projectionMatrixInverse);
    cosMin = Math.min(cosMin, -_p.z / _p.length());
  }
  return march.maxDistance / Math.max(cosMin, 1e-6);
}

/**
 * Fraction of the W×H image a box can cover, from its 8 projected corners (the box is convex: its
 * image lies in their hull). Conservative: a corner at or behind the near plane gives the whole image;
 * all corners there, nothing (the march starts at the near plane). The pixel rectangle is padded by
 * one pixel for sub-pixel ray offsets.
 * @param {{ min: number[], max: number[], empty?: boolean } | null} box world-space bound (null: the whole image)
 * @param {import('three/webgpu').PerspectiveCamera} camera with current matrixWorldInverse and projectionMatrix
 * @returns {{ fraction: number, rect: number[] | null, why: string }}
 */
export function projectedBoundFraction(box, camera, width, height) {
  if (!box) return { fraction: 1, rect: null, why: 'no finite bound' };
  if (box.empty) return { fraction: 0, rect: null, why: 'no occupied altitude within maxDistance' };
  let behind = 0, x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity;
  for (let k = 0; k < 8; k++) {
    _p.set(k & 1 ? box.max[0] : box.min[0], k & 2 ? box.max[1] : box.min[1], k & 4 ? box.max[2] : box.min[2]).applyMatrix4(camera.matrixWorldInverse);
    if (_p.z >= -camera.near) { behind++; continue; }
    _p.applyMatrix4(camera.projectionMatrix);
    const px = ((_p.x + 1) / 2) * width, py = ((1 - _p.y) / 2) * height;     // pixel (0, 0) is the top-left (march/cameraRays.js)
    x0 = Math.min(x0, px); x1 = Math.max(x1, px); y0 = Math.min(y0, py); y1 = Math.max(y1, py);
  }
  if (behind === 8) return { fraction: 0, rect: null, why: 'the bound is behind the near plane' };
  if (behind > 0) return { fraction: 1, rect: null, why: 'the bound reaches behind the near plane' };
  const rx0 = Math.max(0, Math.floor(x0) - 1), ry0 = Math.max(0, Math.floor(y0) - 1), rx1 = Math.min(width, Math.ceil(x1) + 1), ry1 = Math.min(height, Math.ceil(y1) + 1);
  if (rx1 <= rx0 || ry1 <= ry0) return { fraction: 0, rect: null, why: 'the bound is outside the view' };
  return { fraction: ((rx1 - rx0) * (ry1 - ry0)) / (width * height), rect: [rx0, ry0, rx1, ry1], why: 'projected corners' };
}

// #region lesson-10-route
/**
 * The node's per-frame decision for `temporal.route: "auto"`, with its evidence and reason.
 * @param {number} fraction projected bound fraction (projectedBoundFraction)
 * @param {'full' | 'sparse' | null} current the route running now (null: first decision)
 * @param {string} why how the fraction was found
 * @returns {{ choice: 'full' | 'sparse', evidence: object, reason: string }}
 */
export function decideTemporalRoute(fraction, current = null, why = '', limit = FULL_ROUTE_BOUND_LIMIT) {
  if (limit === 0) {
    return { choice: 'sparse', evidence: { projectedBoundFraction: +fraction.toFixed(4), limit, hysteresis: ROUTE_HYSTERESIS, boundBy: why },
      reason: 'no bound is small enough for this tier (limit 0): its full route, with light samples jittered per frame and no history, misses the tier\'s budget (lesson 10): the sparse route (a pixel of each block per frame, with history)' };
  }
  const toFull = current === 'full' ? limit * ROUTE_HYSTERESIS : current === 'sparse' ? limit / ROUTE_HYSTERESIS : limit;
  const choice = fraction < toFull ? 'full' : 'sparse';
  const kept = current !== null && choice === current && (fraction < limit) !== (choice === 'full');
  return {
    choice, evidence: { projectedBoundFraction: +fraction.toFixed(4), limit, hysteresis: ROUTE_HYSTERESIS, boundBy: why },
    reason: `projected bound ${(fraction * 100).toFixed(1)} % of the image ${choice === 'full' ? '<' : '≥'} ${(toFull * 100).toFixed(1)} %`
      + (kept ? ` (kept: within the ×${ROUTE_HYSTERESIS} hysteresis of the ${(limit * 100).toFixed(1)} % limit)` : '')
      + (choice === 'full' ? ': full resolution, no history (the lesson-10 A/B: the sparse route\'s resolve at every pixel costs more than marching so few)'
        : ': the sparse route (a pixel of each block per frame, with history)'),
  };
}
// #endregion
