// Debug views, one per stage, compiled only when shown (the spec's "debug mode for each density,
// march and shadow stage"). Each is a display node an app puts in its pipeline in place of
// `sky.over(scene)` (set `pipeline.needsUpdate = true` after switching); it builds the clouds node
// first, so the clouds still update every frame, then dispatches its own slice kernel:
//   densitySlice   — ρ on a horizontal plane at `altitude`, a square of `extent` metres around the camera
//   majorantSlice  — the majorant there: the macrocell grid's cell bound when the route has one,
//                    otherwise the smooth coverage × profile bound that adaptive steps use
//   shadowProduct  — the shadow product's transmittance e^{−τ} from that plane to the sun
//   stepsPerPixel  — density fetches per pixel (cost counters) as a heat map, saturating at `scale`
//   historyReason  — temporal routes: why each pixel's history was kept or dropped this frame (lesson 08):
//                    grey accepted, yellow clipped, red disoccluded, blue off screen, orange too fast,
//                    white reset, magenta non-finite, cyan no history yet
//   historyAge     — temporal routes: fresh samples behind each pixel's history, saturating at `scale`
// Slices are written by a compute kernel into an r32float texture (`debugSlice` in the registry)
// each frame the view is shown; colours are linear, so the app's output transform applies to them.
import { TempNode, NodeUpdateType } from 'three/webgpu';
import { Fn, instanceIndex, textureStore, texture, screenUV, uniform, uvec2, vec2, vec3, vec4, float, uint, If, Return, exp, mix, clamp, select } from 'three/tsl';
import { createResource } from '../resources.js';
import { CloudParamsError } from '../config/index.js';
import { axisNames } from '../majorant/axes.js';

export const DEBUG_VIEWS = Object.freeze(['densitySlice', 'majorantSlice', 'shadowProduct', 'stepsPerPixel', 'historyReason', 'historyAge']);

/** historyReason colours, in temporal/resetCauses.js HISTORY_REASONS order. */
export const REASON_COLOURS = Object.freeze([[0.25, 0.25, 0.25], [0.1, 0.3, 1], [1, 0.1, 0.1], [1, 0.5, 0], [1, 1, 1], [1, 0, 1], [1, 0.9, 0.1], [0, 0.9, 0.9]]);

/** A perceptually ordered ramp (dark blue → teal → yellow) for t ∈ [0, 1]. */
const ramp = (t) => {
  const x = clamp(t, 0, 1);
  return mix(mix(vec3(0.02, 0.02, 0.12), vec3(0.0, 0.45, 0.55), clamp(x.mul(2), 0, 1)), vec3(1.0, 0.92, 0.2), clamp(x.mul(2).sub(1), 0, 1));
};

/** The display node of a debug view: the clouds update (built first), then the slice kernel, then the colours. */
class DebugViewNode extends TempNode {
  static get type() { return 'DebugViewNode'; }
  constructor(sky, display, kernel) {
    super('vec4');
    this.sky = sky; this.display = display; this.kernel = kernel;
    this.updateBeforeType = NodeUpdateType.FRAME;
  }
  updateBefore({ renderer }) { if (this.kernel) renderer.compute(this.kernel); }
  setup(builder) { this.sky.build(builder); return this.display; }
}

/**
 * @param {import('../CloudsNode.js').CloudsNode} sky
 * @param {'densitySlice' | 'majorantSlice' | 'shadowProduct' | 'stepsPerPixel'} kind
 * @param {{ altitude?: number, extent?: number, scale?: number, size?: number }} [o]
 * @returns {{ node, altitude, extent, scale, dispose() }} the uniforms are public; put `node` in the pipeline
 */
export function debugView(sky, kind, o = {}) {
  if (!DEBUG_VIEWS.includes(kind)) throw new CloudParamsError([{ path: 'debugView', code: 'bad-enum', message: `debugView: must be one of ${DEBUG_VIEWS.join(', ')}, got ${JSON.stringify(kind)}` }]);
  const view = { kind, altitude: uniform(o.altitude ?? 1500), extent: uniform(o.extent ?? 20000), scale: uniform(o.scale ?? (kind === 'historyAge' ? 16 : 200)), kernel: null, slice: null };
  if (kind === 'stepsPerPixel') {
    if (!sky.counterTarget) throw new CloudParamsError([{ path: 'debug.counters', code: 'required', message: 'debug.counters: stepsPerPixel reads the cost counters: set debug.counters to true' }]);
    view.node = new DebugViewNode(sky, vec4(ramp(texture(sky.counterTarget, screenUV).r.div(view.scale)), 1), null);
    return Object.assign(view, { dispose() { view.node.dispose(); } });
  }
  if (kind === 'historyReason' || kind === 'historyAge') {
    if (!sky.history) throw new CloudParamsError([{ path: 'temporal.route', code: 'unsupported', message: `temporal.route: the ${kind} view reads the temporal history: set temporal.route to "sparse" or "reduced" (with "auto" the node is on the full route now, which has no history)` }]);
    const aux = sky.historyAuxLookup();
    let colour;
    if (kind === 'historyAge') colour = ramp(aux.g.div(view.scale));
    else {
      colour = vec3(...REASON_COLOURS[0]);
      REASON_COLOURS.forEach((c, i) => { if (i) colour = select(aux.b.equal(i), vec3(...c), colour); });
    }
    view.node = new DebugViewNode(sky, vec4(colour, 1), null);
    return Object.assign(view, { dispose() { view.node.dispose(); } });
  }
  const d = sky.params.medium.density;
  if (d.kind !== 'weather') throw new CloudParamsError([{ path: 'medium.density.kind', code: 'unsupported', message: `medium.density.kind: the ${kind} view slices a weather density` }]);
  if (kind === 'shadowProduct' && !sky.shadowMap) throw new CloudParamsError([{ path: 'shadow.mode', code: 'unsupported', message: 'shadow.mode: the shadowProduct view reads the shadow product: set shadow.mode to "map"' }]);
  const N = o.size ?? 256, ax = axisNames(d.shell), state = sky.state, parts = sky._parts;
  view.slice = createResource('debugSlice', [N, N]);
  const value = (x) => {
    if (kind === 'densitySlice') return parts.field.sample(x);
    if (kind === 'majorantSlice') return parts.macro ? parts.macro.lookup(x, vec3(0, 0, 1)).majorant : parts.field.majorant(x);
    const tau = parts.shadow.opticalDepthNode(x);
    return select(tau.lessThan(0), float(-1), exp(tau.negate()));
  };
  view.kernel = Fn(() => {
    If(instanceIndex.greaterThanEqual(uint(N * N)), () => { Return(); });
    const i = instanceIndex.mod(N), j = instanceIndex.div(N);
    const u = float(i).add(0.5).div(N).sub(0.5).mul(view.extent), v = float(j).add(0.5).div(N).sub(0.5).mul(view.extent);
    const p = {};
    p[ax.h[0]] = u; p[ax.h[1]] = v; p[ax.up] = view.altitude.sub(state.geometry.cameraAltitude);
    textureStore(view.slice, uvec2(i, j), vec4(value(vec3(p.x, p.y, p.z)), 0, 0, 1)).toWriteOnly();
  })().compute(N * N, [64]);
  // Full screen: the slice's u to the right, v down, the camera at the centre.
  const s = texture(view.slice, vec2(screenUV.x, screenUV.y)).r;
  const display = kind === 'shadowProduct'
    ? vec4(select(s.lessThan(0), vec3(0.4, 0, 0.4), vec3(s)), 1)        // magenta: outside every cascade
    : vec4(ramp(s.div(kind === 'densitySlice' ? 1 : view.scale.div(200))), 1);
  view.node = new DebugViewNode(sky, display, view.kernel);
  view.dispose = () => { view.node.dispose(); view.kernel.dispose(); view.slice.dispose(); };
  return view;
}
