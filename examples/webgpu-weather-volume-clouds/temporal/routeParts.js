// What one temporal route owns inside a clouds() node: its march target (the lattice's size on a
// temporal route), the counter target, the march kernel and the history. The medium's parts (density
// field, data textures, noise volumes, macrocells, shadow product) do not depend on the route and are
// shared. `temporal.route: "auto"` on a box or grid keeps the route it is not using built (a spare) and
// swaps the two when its decision changes, so a switch compiles nothing: before, each switch rebuilt the kernels on
// the main thread (35–114 ms for that frame on SwiftShader, lesson 10).
import { Vector2, Vector4 } from 'three/webgpu';
import { uniform } from 'three/tsl';
import { createResource } from '../resources.js';
import { buildMarchKernel } from '../march/marchKernel.js';
import { CloudHistory } from './CloudHistory.js';
import { latticeSize } from './jitter.js';

/**
 * Build a route's parts for normalized params `p` over the medium's parts.
 * `reuse` (a rebuild): the history is kept when its route and block size stay (reset as a
 * tier change, its kernels remade), the march target when its resource (precision) stays.
 * @param {{ params: object, state: object, medium: { field, textures, macro, shadow }, depthTexture: object|null,
 *   width: number, height: number, reuse?: { history?: CloudHistory|null, radianceTarget?: object } }} a
 * @returns {{ route: string, kernel: object, history: CloudHistory|null, radianceTarget: object, counterTarget: object|null, scissor: object|null, warm: boolean }}
 */
export function buildRouteParts({ params: p, state, medium, depthTexture, width, height, reuse = {} }) {
  const t = p.temporal ?? { route: 'full' };
  let history = null;
  if (t.route !== 'full') {
    const h = reuse.history;
    if (h && h.scale === t.scale && h.params.route === t.route) { h.setParams(t); h.reset('tier-change'); history = h; }
    else history = new CloudHistory(t, state);
  }
  const [mw, mh] = history ? latticeSize(width, height, history.scale) : [width, height];
  // Reference quality is the offline verification route: its radiance is kept at float32 (a half
  // float holds ~5e-4 relative and flushes small radiance to 0); the real-time tiers write half floats.
  const radianceName = p.quality === 'reference' ? 'cloudRadianceReference' : 'cloudRadiance';
  const radianceTarget = reuse.radianceTarget?.userData.resource === radianceName ? reuse.radianceTarget : createResource(radianceName, [mw, mh]);
  radianceTarget.setSize(mw, mh);
  const counterTarget = p.debug.counters ? createResource('cloudCounters', [mw, mh]) : null;
  // The full route dispatches only the projected bound's rectangle (scissorRouteParts) of a box or grid, whose bound is its
  // own bounds (a slab's surrounds the eye: the whole image), unless skipping is off ("none": the naive march).
  const bounded = p.medium.density.kind === 'box' || p.medium.density.kind === 'grid';
  const scissor = history || !bounded || p.march.emptySpaceSkipping === 'none' ? null
    : { origin: uniform(new Vector2()), size: uniform(new Vector2(width, height)), marched: uniform(new Vector4(0, 0, width, height)), last: null };
  const kernel = buildMarchKernel({ params: p, state, field: medium.field, textures: medium.textures, depthTexture,
    targets: { radiance: radianceTarget, counters: counterTarget, depth: history?.sampleDepth ?? null }, macro: medium.macro, shadow: medium.shadow, lattice: history?.lattice ?? null, scissor });
  kernel.count = mw * mh;
  history?.build(radianceTarget, depthTexture);
  history?.setSize(width, height);
  return { route: t.route, kernel, history, radianceTarget, counterTarget, scissor, warm: false };
}

// #region lesson-10-scissor
/**
 * Per frame, a scissored full route: march the pixels of `rect` (x0, y0, x1, y1; the projected bound's
 * pixels, temporal/routeSelection.js; null: the whole image, [] : none) and dispatch its union with the
 * last frame's, so that the pixels the bound left are cleared (T = 1, L = 0) and the target stays a whole
 * image for every reader. After a resize or a swap (`last` null) the whole image is dispatched once.
 * @returns {number} pixels dispatched
 */
export function scissorRouteParts(r, rect, width, height) {
  const sc = r.scissor, cur = rect ?? [0, 0, width, height], prev = sc.last ?? [0, 0, width, height];
  const empty = (q) => q.length < 4 || q[2] <= q[0] || q[3] <= q[1];
  const parts = [cur, prev].filter((q) => !empty(q));
  // Nothing to march and nothing to clear: one pixel, cleared again (a dispatch of none is not asked of three).
  const d = parts.length ? [Math.min(...parts.map((q) => q[0])), Math.min(...parts.map((q) => q[1])), Math.max(...parts.map((q) => q[2])), Math.max(...parts.map((q) => q[3]))] : [0, 0, 1, 1];
  sc.origin.value.set(d[0], d[1]); sc.size.value.set(d[2] - d[0], d[3] - d[1]);
  if (empty(cur)) sc.marched.value.set(0, 0, 0, 0); else sc.marched.value.set(...cur);
  r.kernel.count = (d[2] - d[0]) * (d[3] - d[1]);
  sc.last = empty(cur) ? [] : cur;
  return r.kernel.count;
}
// #endregion

/** Size a route's targets for a full-resolution width × height (the lattice's on a temporal route); the kernel's dispatch count follows. */
export function fitRouteParts(r, width, height) {
  const [mw, mh] = r.history ? latticeSize(width, height, r.history.scale) : [width, height];
  r.radianceTarget.setSize(mw, mh);
  r.counterTarget?.setSize(mw, mh);
  r.history?.setSize(width, height);
  r.kernel.count = mw * mh;
  // A scissored route's target is reallocated (or was another route's spare): dispatch all of it next frame.
  if (r.scissor) { r.scissor.last = null; r.scissor.origin.value.set(0, 0); r.scissor.size.value.set(width, height); r.scissor.marched.value.set(0, 0, width, height); }
}

/**
 * Compile a spare route's kernels ahead of its first use: one workgroup of each (its own targets,
 * which a swap resets), so three creates their pipelines now, not on the frame that switches.
 */
export function warmRouteParts(r, renderer) {
  renderer.compute(r.kernel, [1, 1, 1]);
  for (const k of r.history?.kernels ?? []) renderer.compute(k, [1, 1, 1]);
  r.warm = true;
}

/** Release a route's own parts (the medium's are not its to release). */
export function disposeRouteParts(r) {
  r.kernel.dispose();
  r.history?.dispose();
  r.radianceTarget.dispose();
  r.counterTarget?.dispose();
}

/** The other route `temporal.route: "auto"` may pick, for normalized params whose route it decided. */
export function otherRoute(p) {
  return { ...p, temporal: { ...p.temporal, route: p.temporal.route === 'full' ? 'sparse' : 'full' } };
}
