// What one temporal route owns inside a clouds() node: its march target (the lattice's size on a
// temporal route), the counter target, the march kernel and the history. The medium's parts (density
// field, data textures, noise volumes, macrocells, shadow product) do not depend on the route and are
// shared. `temporal.route: "auto"` keeps the route it is not using built (a spare) and swaps the two
// when its decision changes, so a switch compiles nothing: before, each switch rebuilt the kernels on
// the main thread (35–114 ms for that frame on SwiftShader, lesson 10).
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
 * @returns {{ route: string, kernel: object, history: CloudHistory|null, radianceTarget: object, counterTarget: object|null, warm: boolean }}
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
  const kernel = buildMarchKernel({ params: p, state, field: medium.field, textures: medium.textures, depthTexture,
    targets: { radiance: radianceTarget, counters: counterTarget, depth: history?.sampleDepth ?? null }, macro: medium.macro, shadow: medium.shadow, lattice: history?.lattice ?? null });
  kernel.count = mw * mh;
  history?.build(radianceTarget, depthTexture);
  history?.setSize(width, height);
  return { route: t.route, kernel, history, radianceTarget, counterTarget, warm: false };
}

/** Size a route's targets for a full-resolution width × height (the lattice's on a temporal route); the kernel's dispatch count follows. */
export function fitRouteParts(r, width, height) {
  const [mw, mh] = r.history ? latticeSize(width, height, r.history.scale) : [width, height];
  r.radianceTarget.setSize(mw, mh);
  r.counterTarget?.setSize(mw, mh);
  r.history?.setSize(width, height);
  r.kernel.count = mw * mh;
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
