// The clouds node, in the shape of three's display nodes (GTAONode, TRAANode):
//
//   const scenePass = pass(scene, camera);
//   const sky = clouds(scenePass.getTextureNode('depth'), camera, params);
//   renderPipeline.outputNode = sky.over(scenePass.getTextureNode());   // C·T + L, linear HDR
//
// Per frame (updateBefore, after the app's scene pass, which it depends on): size from the drawing
// buffer (targets reallocate, the kernel does not recompile), camera and sun read into the one
// physical state (state/CloudState.js, camera-relative, float64 phases), the majorant grid and the
// shadow product on their cadence, then the march kernel. Run-time tunables are uniforms
// (`time`, `coverage`, `sunDirection`, `sunIrradiance`); a structural change of params rebuilds once
// (`info.builds`). The node never touches tone mapping, exposure or the output colour space.
import { TempNode, NodeUpdateType, Vector2, Vector3 } from 'three/webgpu';
import { texture, screenUV } from 'three/tsl';
import { validateCloudParams, CloudParamsError, canonicalJSON, lightAsSky } from './config/index.js';
import { irradianceBound } from './config/rules.js';
import { CloudState } from './state/CloudState.js';
import { CloudCapabilityError, watchDeviceLoss, deviceLostError } from './capability.js';
import { createResource, describeTexture } from './resources.js';
import { densityField } from './medium/densityField.js';
import { noiseVolumes } from './noise/noiseVolumes.js';
import { blueNoiseTile } from './noise/blueNoise.js';
import { proceduralWeatherMap } from './noise/weatherMap.js';
import { MacrocellGrid } from './majorant/MacrocellGrid.js';
import { decideAutoRoutes } from './majorant/selection.js';
import { marchedBound, projectedBoundFraction, decideTemporalRoute, longestRay, routeBoundLimit } from './temporal/routeSelection.js';
import { gridMajorant } from './medium/gridMajorant.js';
import { CloudShadowMap } from './shadow/CloudShadowMap.js';
import { compositeCloudOverScene } from './composite/cloudComposite.js';
import { buildRouteParts, fitRouteParts, warmRouteParts, disposeRouteParts, otherRoute, scissorRouteParts } from './temporal/routeParts.js';
import { CameraViewPublisher, checkCameraView } from './boundary/presentation.js';
import { physicsInstant } from './boundary/time.js';
import { followBoundary, standaloneSnapshots, boundaryPhysics } from './boundary/nodeBinding.js';
import { classifyChange } from './boundary/qualityTransition.js';
import { CloudBoundaryError } from './boundary/errors.js';
import { followedCamera, jitterScratch, nonFiniteCamera, noCloudTexture } from './state/hostJitter.js';

const _size = /*@__PURE__*/ new Vector2();
const _a = /*@__PURE__*/ new Vector3(), _b = /*@__PURE__*/ new Vector3();
const issue = (path, code, text) => ({ path, code, message: `${path}: ${text}` });

/** Identity of data arrays and textures in params: a new array is a new map (and a rebuild). */
const objectIds = new WeakMap();
let nextObjectId = 0;

/** What of normalized params is compiled into the kernels (everything else is a uniform). */
export function structureKey(p) {
  const strip = (v, key) => {
    if (v && typeof v === 'object' && (ArrayBuffer.isView(v) || v.isTexture)) { if (!objectIds.has(v)) objectIds.set(v, ++nextObjectId); return `object#${objectIds.get(v)}`; }
    if (Array.isArray(v)) return v.map((x) => strip(x));
    if (v && typeof v === 'object') return Object.fromEntries(Object.entries(v).map(([k, x]) => [k, strip(x, k)]));
    return v;
  };
  const s = strip(p);
  delete s.sun; delete s.sky;                                   // uniforms (the sky's radiances, the ground's follow the sun)
  if (s.lighting?.skyLight) { delete s.lighting.skyLight.diffusion; delete s.lighting.skyLight.anisotropy; }
  delete s.medium.betaS; delete s.medium.betaA;
  s.medium.phase = { kind: s.medium.phase.kind === 'cornetteShanks' ? 'cornetteShanks' : 'lobes' };
  delete s.medium.density.time; delete s.medium.density.coverageScale; delete s.medium.density.value;
  // Wind enters only the CPU-side phases and the majorant window: a change is a uniform update.
  delete s.medium.density.advection;
  for (const L of s.medium.density.layers ?? []) delete L.motion;
  for (const k of ['primarySteps', 'lightSteps', 'subpixel', 'radianceBudget', 'emptyDensity', 'maxStepStretch', 'maxStepOpticalDepth', 'maxSubsteps', 'frameIndex', 'maxDistance']) delete s.march[k];
  // The temporal route, block size and variants are compiled in; its tolerances and reset thresholds are uniforms or CPU-side.
  if (s.temporal) s.temporal = { route: s.temporal.route, ...(s.temporal.route === 'full' ? {} : { scale: s.temporal.scale, upsample: s.temporal.upsample, reprojection: s.temporal.reprojection, historyFilter: s.temporal.historyFilter, clipPixels: s.temporal.clipPixels }) };
  return canonicalJSON(s);
}

export class CloudsNode extends TempNode {
  static get type() { return 'CloudsNode'; }

  /**
   * @param {import('three/tsl').TextureNode | null} depthNode the app's opaque depth (e.g. `pass.getTextureNode('depth')`), or null
   * @param {import('three/webgpu').PerspectiveCamera} camera the app's camera, read every frame
   * @param {object} [params] config without camera (validateCloudParams); `sun` may be a DirectionalLight
   */
  constructor(depthNode, camera, params = {}) {
    super('vec4');
    if (!camera || camera.isPerspectiveCamera !== true) {
      throw new CloudParamsError([issue('camera', 'not-perspective', `must be a THREE.PerspectiveCamera (the march unprojects its frustum), got ${camera?.type ?? typeof camera}`)]);
    }
    if (depthNode != null && !(depthNode.isTextureNode === true && depthNode.value?.isDepthTexture === true)) {
      throw new CloudParamsError([issue('depthNode', 'not-depth-texture', 'must be a depth texture node (pass(scene, camera).getTextureNode("depth")) or null')]);
    }
    this.depthNode = depthNode ?? null;
    this.camera = camera;
    this.updateBeforeType = NodeUpdateType.FRAME;
    const r = validateCloudParams(params);
    if (!r.ok) throw new CloudParamsError(r.errors);
    this.rawParams = params; this.params = this._decideRoutes(r.normalized, !!r.sunLight); this.sunLight = r.sunLight; this.skyLight = r.skyLight;
    this.state = new CloudState(this.params);
    const u = this.state.uniforms;
    /** Public uniforms: change `.value` at run time, no rebuild. */
    this.time = u.time; this.coverage = u.coverageScale; this.sunDirection = u.directionToSun; this.sunIrradiance = u.irradiance;
    /** The blue-noise offset follows the renderer's frame id; set false to hold `params.march.frameIndex`. */
    this.advanceFrameIndex = true;
    this.state.setFrameIndex(this.params.march.frameIndex);
    this.radianceTarget = createResource('cloudRadiance', [1, 1]);
    this.counterTarget = null;
    /** Temporal routes (lessons 08–09): the history, or null for route "full". */
    this.history = null;
    /** Seconds per frame for the history's response; null: the renderer's frame delta. */
    this.frameDeltaTime = null;
    /** The composite's lookup: the march target (route "full") or the latest history. */
    this._outputNode = texture(this.radianceTarget, screenUV);
    /**
     * builds: structural (re)compiles; resizes: target reallocations; dispatches: march kernels run; routeSwitches: temporal.route "auto"
     * changes; dispatchedPixels: the last march's invocations (the full route's scissor rectangle, or the lattice, or every pixel);
     * skippedFrames: frames not marched because the camera's projection or world matrix was not finite (lastSkip says why).
     */
    this.info = { builds: 0, resizes: 0, dispatches: 0, routeSwitches: 0, dispatchedPixels: 0, skippedFrames: 0, width: 0, height: 0 };
    /** The last frame skipped for a camera with no rays ({ frameId, dispatches: marches before it, reason }), or null. */
    this.lastSkip = null;
    this._parts = null;
    /** temporal.route "auto": the route not in use, built and warm (temporal/routeParts.js); a switch swaps it in. */
    this._spare = null;
    /** Bound to an environment boundary (bindBoundary): wind, clock and sun come from its committed state. */
    this.boundary = null;
    /**
     * The camera owner's CameraViewPublication for this frame, read by the temporal pass; null: the
     * node publishes one from its camera (standalone). Set it every frame when the app publishes.
     */
    this.cameraView = null;
    this._cameraPublisher = new CameraViewPublisher();
    this._usedCameraViews = new WeakSet();
    this._lastCameraView = null;
    /** Bound and with a shadow product: the scheduler's record of it (version, `cloud.shadow@v`, excluded atmospheric ids). */
    this.shadowOutput = null;
    this._build();
  }

  /**
   * Bind to a CloudBoundaryScheduler (boundary/scheduler.js): from then on the clock, the air
   * displacement and velocity, the coverage scale and the sun come from its last presentation
   * (`scheduler.present(instant)`, called by the coordinator before each render); the params' wind,
   * time and sun are not used. `unbindBoundary()` returns to standalone.
   */
  bindBoundary(scheduler) {
    if (this.params.medium.density.kind !== 'weather') throw new CloudBoundaryError('params.medium.density.kind', 'unsupported', 'only a weather density can be bound to an environment boundary');
    const differ = classifyChange(boundaryPhysics(this.params), boundaryPhysics(scheduler.params)).physics;
    if (differ.length) throw new CloudBoundaryError('boundary', 'physics-mismatch', `the scheduler's params differ from the node's in ${differ.join(', ')}: build both from the same params`);
    this.boundary = scheduler; return this;
  }

  unbindBoundary() {
    this.boundary = null; this.state.displacementOffset = [0, 0, 0]; this.setParams(this.rawParams); return this;
  }

  /**
   * Standalone: the snapshots this node renders from, built from its params (wind = advection, the
   * clock = sky.time, the sun as the node lights with it). Binding a scheduler fed with these
   * reproduces the standalone image (lesson 11's gate).
   * @param {object} context PhysicsContext
   */
  standaloneSnapshots(context, revision = 0) { this._followSun(); return standaloneSnapshots(this, context, revision); }

  /**
   * Change params. Numbers go to uniforms (and a changed `medium.density.time`, `coverageScale` or
   * `march.frameIndex` is written to `sky.time`, `sky.coverage`, the frame offset); a structural change
   * rebuilds the kernels once. Invalid params throw before anything changes. Bound to a boundary
   * scheduler, a change of the medium needs `{ transition }` (a QualityTransition covering it).
   */
  setParams(params, { transition = null } = {}) {
    const r = validateCloudParams(params);
    if (!r.ok) throw new CloudParamsError(r.errors);
    // Bound: the scheduler holds the physics; a physics-authoritative change goes through its
    // QualityTransition check first (a refusal leaves the node and the scheduler unchanged).
    if (this.boundary) this.boundary.setParams(params, { transition });
    const before = this.params;
    this.rawParams = params; this.params = this._decideRoutes(r.normalized, !!r.sunLight); this.sunLight = r.sunLight; this.skyLight = r.skyLight;
    const key = structureKey(this.params);
    if (this._autoRoute && key !== this._builtKey && key === this._spare?.key) { this._swapRoute(); this.info.routeSwitches++; }   // "auto" decided the other route
    if (key === this._builtKey) { this.state.setParams(this.params); this._parts.macro?.setDensity(this.params.medium.density); this.history?.setParams(this.params.temporal); this._syncSpare(); }
    else this._build();
    const d0 = before.medium.density, d1 = this.params.medium.density, u = this.state.uniforms;
    if (d1.kind === 'weather' && d0.kind === 'weather') {
      if (d1.time !== d0.time) u.time.value = d1.time;
      if (d1.coverageScale !== d0.coverageScale) u.coverageScale.value = d1.coverageScale;
    }
    if (this.params.march.frameIndex !== before.march.frameIndex) this.state.setFrameIndex(this.params.march.frameIndex);
    this._parts.shadow?.refreshAll();          // coefficients may have changed: rebuild every cascade next frame
    return this;
  }

  /**
   * Routes left to the node ("auto") decided from workload evidence, each logged in `lastDecision`
   * with its evidence and reason (never from a device label).
   */
  _decideRoutes(p, sunIsLight) {
    let { params, decisions } = decideAutoRoutes(p, { sunIsLight });
    // temporal.route "auto": decided now from the camera as it is, and again every frame (updateBefore).
    this._autoRoute = params.temporal?.route === 'auto';
    if (this._autoRoute) {
      const W = this.info?.width || 1024, H = this.info?.height || Math.max(1, Math.round(1024 / (this.camera.aspect || 1)));
      const d = this._routeDecision(params, W, H, this.params?.temporal?.route ?? null);
      params = { ...params, temporal: { ...params.temporal, route: d.choice } };
      decisions = Object.freeze({ ...decisions, temporalRoute: d });
    }
    /** The last route decisions ("auto" fields): { [field]: { choice, evidence, reason } }. */
    this.lastDecision = decisions;
    return params;
  }

  /** The temporal route for this camera and size (temporal.route "auto"; temporal/routeSelection.js). */
  _routeDecision(p, width, height, current, b = this._projectedBound(p, width, height)) {
    return decideTemporalRoute(b.fraction, current === 'full' || current === 'sparse' ? current : null, b.why, routeBoundLimit(p.quality));
  }

  /**
   * The image rectangle of what a ray can march, and its fraction (temporal/routeSelection.js): the auto
   * route's evidence and the full route's scissor. Per frame, of the camera the march follows (a host
   * TAA's jitter removed: state/hostJitter.js), so the rectangle is the marched rays'.
   */
  _projectedBound(p, width, height, camera = null) {
    // Per frame (a camera given): the eye from the world matrix the march read (state.setCamera); the
    // followed copy's is copied, not composed, so getWorldPosition would recompose it from its identity
    // pose. At a build (none given): the app's camera, whose pose may not be composed yet.
    const eye = camera ? _a.setFromMatrixPosition(camera.matrixWorld) : this.camera.getWorldPosition(_a);
    camera ??= this.camera;
    // A slab's bound holds what the longest ray reaches (the corners' maxDistance / cos θ), not maxDistance alone.
    const reach = { ...p.march, maxDistance: longestRay(p.march, camera) };
    return projectedBoundFraction(marchedBound(p.medium.density, reach, eye.toArray()), camera, width, height);
  }

  /**
   * Per frame, for temporal.route "auto": when the decision changes, swap in the spare route (built
   * with the node, its kernels compiled on the first frame): no build, counted in info.routeSwitches.
   */
  _followRoute(bound) {
    const d = this._routeDecision(this.params, this.info.width, this.info.height, this.params.temporal.route, bound);
    if (d.reason !== this.lastDecision.temporalRoute?.reason) this.lastDecision = Object.freeze({ ...this.lastDecision, temporalRoute: d });
    if (d.choice === this.params.temporal.route) return;
    this.params = { ...this.params, temporal: { ...this.params.temporal, route: d.choice } };
    if (this._spare && this._spare.key === structureKey(this.params)) this._swapRoute(); else this._build();
    this.info.routeSwitches++;
  }

  /**
   * temporal.route "auto" on a box or grid keeps the route it is not running built (the spare), for the
   * params as they are now; any other node keeps none. A slab's or a shell's bound surrounds the eye
   * (the whole image) in all but rare views, so it runs sparse, keeps no spare, and a switch there rebuilds.
   */
  _syncSpare() {
    const p = this.params, d = p.medium.density;
    // A tier whose limit is 0 (ultra, high) never runs the full route: nothing to keep built.
    const want = this._autoRoute && (d.kind === 'box' || d.kind === 'grid') && routeBoundLimit(p.quality) > 0 ? structureKey(otherRoute(p)) : null;
    if (this._spare?.key === want) return;
    if (this._spare) { disposeRouteParts(this._spare); this._spare = null; }
    if (want === null) return;
    const { field, textures, macro, shadow } = this._parts;
    this._spare = { ...buildRouteParts({ params: otherRoute(p), state: this.state, medium: { field, textures, macro, shadow }, depthTexture: this.depthNode?.value ?? null,
      width: Math.max(1, this.info.width), height: Math.max(1, this.info.height) }), key: want };
  }

  /** The active route's parts, as routeParts.js holds them. */
  get _route() {
    return { route: this.history?.params.route ?? 'full', kernel: this._parts.kernel, scissor: this._parts.scissor, history: this.history, radianceTarget: this.radianceTarget, counterTarget: this.counterTarget, warm: this._parts.warm };
  }

  _setRoute(r) {
    Object.assign(this._parts, { kernel: r.kernel, scissor: r.scissor, warm: r.warm }); this.history = r.history; this.radianceTarget = r.radianceTarget; this.counterTarget = r.counterTarget;
  }

  /** Make the spare route the active one (this.params already name it) and keep the active one as the spare. */
  _swapRoute() {
    const spare = this._spare;
    this._spare = { ...this._route, key: this._builtKey };
    this._setRoute(spare);
    this.state.setRoute(this.params);               // the sub-pixel cycle is the route's (temporal.pixelJitter)
    // Its history was last written when this route was left (or never): the camera has moved since.
    this.history?.setParams(this.params.temporal);
    this.history?.reset('route-switch');
    fitRouteParts(spare, Math.max(1, this.info.width), Math.max(1, this.info.height));
    this._builtKey = structureKey(this.params);
    this._pointLookups();
  }

  get quality() { return this.params.quality; }
  set quality(q) { this.setParams({ ...this.rawParams, quality: q }); }

  /** Size of the cloud target (pixels): from the drawing buffer every frame; reallocates, never recompiles. */
  setSize(width, height) {
    if (width === this.info.width && height === this.info.height) return;
    // Temporal routes march one pixel per scale×scale block: the march targets are the lattice's size.
    if (this._parts) fitRouteParts(this._route, width, height);
    if (this._spare) fitRouteParts(this._spare, width, height);     // so its warm-up and resources() see this size
    this.state.uniforms.size.value.set(width, height);
    this.info.width = width; this.info.height = height; this.info.resizes++;
  }

  /**
   * Build (or rebuild) everything the structure of the params decides; GPU work waits for the first
   * frame. The new parts are made before the old ones are released. The shadow product survives a
   * rebuild when its own layout is unchanged (its kernels are remade), so receivers keep working.
   */
  _build() {
    const p = this.params, d = p.medium.density, state = this.state, old = this._parts;
    state.setStructure(p);
    const textures = {}, owned = [], noise = [], inputs = new Map();
    // A data texture made from the same source as last build's (the same array, the same recipe) is
    // kept: a rebuild (a route switch, a tier change) neither uploads it again nor recomputes it (a
    // 256³ grid's majorant is over a second of main thread). A new array is a new structure (structureKey).
    const input = (name, source, dims, values) => {
      const prev = old?.inputs?.get(name), size = dims.join('×');
      const texture = prev && prev.source === source && prev.size === size ? prev.texture : createResource(name, dims, values());
      inputs.set(name, { source, size, texture }); owned.push(texture);
      return texture;
    };
    if (d.kind === 'grid') {
      textures.densityGrid = input('densityGrid', d.data, d.dims, () => d.data);
      if (p.march.adaptive) textures.densityGridMajorant = input('densityGridMajorant', d.data, d.dims, () => gridMajorant(d.data, d.dims));
    }
    if (d.kind === 'weather') {
      const wm = d.weatherMap;
      if (wm.texture) textures.weatherMap = wm.texture;
      else textures.weatherMap = input('weatherMap', wm.data ?? canonicalJSON(wm.procedural), wm.size, () => wm.data ?? proceduralWeatherMap(wm.procedural, wm.size));
      noise.push(noiseVolumes.acquire({ kind: 'shape', ...d.noise.shape }), noiseVolumes.acquire({ kind: 'detail', ...d.noise.detail }));
      [textures.shape, textures.detail] = noise.map((e) => e.texture);
    }
    if (p.march.offset === 'blueNoise' || p.march.lightOffset === 'blueNoise') {
      const bn = blueNoiseTile();
      textures.blueNoise = input('blueNoise', bn.values, [bn.size, bn.size], () => bn.values);
    }
    const field = densityField(d, textures, state);
    const macro = p.march.emptySpaceSkipping === 'macrocells' ? new MacrocellGrid(d, p.march, textures.weatherMap, state) : null;
    let shadow = null;
    if (d.kind === 'weather' && p.shadow.mode === 'map') {
      shadow = old?.shadow && old.shadow.layoutKey === CloudShadowMap.layoutKey(p) ? old.shadow.rebuild(p, field, textures.weatherMap) : new CloudShadowMap(p, field, state, textures.weatherMap);
    }
    // The route's parts: the temporal state is kept across rebuilds while its route and block size stay (its kernels are remade).
    const medium = { field, textures, macro, shadow }, depthTexture = this.depthNode?.value ?? null;
    const W = Math.max(1, this.info.width), H = Math.max(1, this.info.height);
    const route = buildRouteParts({ params: p, state, medium, depthTexture, width: W, height: H, reuse: { history: this.history, radianceTarget: this.radianceTarget } });
    if (this.history && this.history !== route.history) this.history.dispose();
    const retired = this.radianceTarget !== route.radianceTarget ? this.radianceTarget : null;
    if (old) this._disposeParts(shadow, new Set(owned));
    this.history = route.history; this.radianceTarget = route.radianceTarget;
    this._pointLookups();
    retired?.dispose();
    this.counterTarget = route.counterTarget;
    this._parts = { textures, owned, inputs, noise, field, macro, shadow, kernel: route.kernel, scissor: route.scissor, warm: false };
    // temporal.route "auto": the other route built now beside it, sharing the medium's parts; its kernels compile on the first frame.
    this._syncSpare();
    this._builtKey = structureKey(p);
    this.info.builds++;
  }

  /**
   * The sun for this frame: a DirectionalLight (direction from its target to it, E = colour ×
   * intensity) or the public uniforms (normalized here). Refuses irradiance that could overflow the
   * half-float cloud target of the real-time tiers, naming the field, rather than writing Inf.
   */
  _followSun() {
    const u = this.state.uniforms, light = this.sunLight;
    if (light) {
      light.updateMatrixWorld(); light.target.updateMatrixWorld();
      const dir = light.getWorldPosition(_a).sub(light.target.getWorldPosition(_b));
      if (dir.lengthSq() > 0) this.state.setSun(dir.normalize().toArray(), light.color.toArray().map((c) => c * light.intensity));
    } else if (u.directionToSun.value.lengthSq() > 0) u.directionToSun.value.normalize();
    // The sky: a HemisphereLight read every frame, or the params' sky; a ground given by albedo follows the sun.
    if (this.skyLight) this.state.sky = lightAsSky(this.skyLight);
    this._checkIrradiance(light);
  }

  _checkIrradiance(light) {
    this.state.updateSky();
    const E = this.state.uniforms.irradiance.value.toArray();
    if (this.params.quality !== 'reference' && irradianceBound(this.params.medium.phase, this.params.lighting, E) > 60000) {
      const field = this.boundary ? 'lighting.channels.solarIrradiance' : light ? 'sun.intensity' : 'sunIrradiance';
      throw new CloudParamsError([issue(field, 'out-of-range', `irradiance ${Math.max(...E)} W m⁻² × the phase peak could overflow the rgba16float cloud target; lower ${this.boundary ? "the lighting snapshot's solarIrradiance" : light ? "the light's intensity" : 'sky.sunIrradiance'} and raise the exposure`)]);
    }
  }

  /** Per-frame work: sizes, camera, sun, clock → state; majorants and shadows on their cadence; the march. */
  updateBefore(frame) {
    const renderer = frame.renderer;
    if (renderer.backend?.isWebGPUBackend !== true) {
      throw new CloudCapabilityError('webgpu-backend', 'clouds() needs the WebGPU backend (compute shaders and storage textures); this renderer runs on the WebGL fallback.');
    }
    watchDeviceLoss(renderer);
    const lost = deviceLostError(renderer);
    if (lost) throw lost;                       // typed: the app re-creates the renderer and the node
    if (this.depthNode && (renderer.reversedDepthBuffer || renderer.logarithmicDepthBuffer)) {
      throw new CloudCapabilityError('depth-buffer', 'clouds() reads standard [0, 1] perspective depth; this renderer uses a reversed or logarithmic depth buffer.');
    }
    renderer.getDrawingBufferSize(_size);
    this.setSize(Math.max(1, _size.x), Math.max(1, _size.y));
    if (this.depthNode) { const img = this.depthNode.value.image; this.state.uniforms.depthSize.value.set(img.width, img.height); }
    if (this.camera.parent === null && this.camera.matrixWorldAutoUpdate) this.camera.updateMatrixWorld();
    if (this.boundary) { followBoundary(this); this._checkIrradiance(null); } else this._followSun();
    // A host TAA's sub-pixel jitter is taken out (state/hostJitter.js): march and history follow the still camera.
    const followed = followedCamera(this.camera, this.params.temporal?.hostJitter ?? 'remove', this._jitterScratch ??= jitterScratch(), this.info.width, this.info.height);
    // A camera whose projection is not finite has no rays: skip the frame (history and targets kept)
    // rather than march NaN. three r185's TRAANode gives one on its first frame: it sets the view
    // offset from its beauty target's size before that target has one, so camera.aspect is NaN.
    const bad = nonFiniteCamera(followed);
    if (bad) {
      this.info.skippedFrames++; this.lastSkip = Object.freeze({ frameId: frame.frameId, dispatches: this.info.dispatches, reason: bad });
      this._pointLookups();
      // Nothing marched into these targets yet (first frame, resize, rebuild): show no cloud, not their zeros (T = 0 is black).
      if (this._marchedKey !== this._targetsKey()) this._outputNode.value = (this._noCloud ??= noCloudTexture());
      return;
    }
    this.state.setCamera(followed);
    if (this.advanceFrameIndex) this.state.setFrameIndex(frame.frameId);
    const W = this.info.width, H = this.info.height;
    const bound = this._autoRoute || this._parts.scissor ? this._projectedBound(this.params, W, H, followed) : null;
    if (this._autoRoute) this._followRoute(bound);
    const { noise, macro, shadow, kernel, scissor } = this._parts;
    if (this.history) {
      const d = this.params.medium.density;
      if (!this.cameraView && this._lastCameraView) this._cameraPublisher.cut();   // the app stopped publishing: no stale previous view
      if (this.cameraView && this._usedCameraViews.has(this.cameraView)) {
        throw new CloudBoundaryError('cameraView', 'stale', `publication ${this.cameraView.publicationId} was already used in an earlier frame: publish one per frame (CameraViewPublisher.publish), or set sky.cameraView = null`);
      }
      const view = this.cameraView ? checkCameraView(this.cameraView) : this._cameraPublisher.publish(followed, physicsInstant('render', this.state.uniforms.time.value));
      this._lastCameraView = this.cameraView;
      if (this.cameraView) this._usedCameraViews.add(this.cameraView);
      kernel.count = this.history.beginFrame({ cameraView: view, width: this.info.width, height: this.info.height, frameIndex: this.state.frameIndex,
        deltaTime: this.frameDeltaTime ?? frame.deltaTime ?? 0, displacement: this.state.airDisplacement(),
        structure: this._builtKey + canonicalJSON({ quality: this.params.quality, march: this.params.march, lighting: this.params.lighting }), weather: d.kind === 'weather' ? (d.weatherMap.texture?.version ?? 0) : 0 });
    }
    for (const e of noise) noiseVolumes.prepare(renderer, e);
    macro?.update(renderer);
    shadow?.update(renderer);
    if (this.boundary && shadow) this.shadowOutput = this.boundary.noteShadowOutput();
    // The full route of a box or grid marches the bound's rectangle only (slabs and shells are not scissored: routeParts.js).
    this.info.dispatchedPixels = scissor ? scissorRouteParts(this._parts, bound.rect ?? (bound.fraction === 0 ? [] : null), W, H) : kernel.count;
    renderer.compute(kernel);
    this._parts.warm = true;
    this.info.dispatches++;
    this._marchedKey = this._targetsKey();
    if (this.history) this.history.resolve(renderer);
    if (this._spare && !this._spare.warm) warmRouteParts(this._spare, renderer);
    this._pointLookups();
  }

  /** Which targets the output reads: they change on a resize, a rebuild and a route switch. */
  _targetsKey() { return `${this.info.resizes}/${this.info.builds}/${this.info.routeSwitches}`; }

  /**
   * Point the composite's and the debug views' lookups at live textures. Called every frame (ping-pong)
   * and right after a build: a lookup left on a texture a rebuild disposed is re-created by three when
   * the next material compiles (a leaked texture per route change).
   */
  _pointLookups() {
    this._outputNode.value = this.outputTarget;
    if (this._auxNode) this._auxNode.value = this.history ? this.history.auxTexture : this.radianceTarget;
  }

  /**
   * A screen-space lookup of this frame's history aux texture (ln ray end, samples, reason) for the
   * history debug views. One node owned by the clouds node and pointed at the current history every
   * frame, so it follows ping-pong and a history rebuilt by a route change (a lookup bound to one
   * history kept its disposed textures alive: three re-created them on use, a texture per rebuild).
   */
  historyAuxLookup() {
    if (!this.history) return null;
    this._auxNode ??= texture(this.history.auxTexture, screenUV);
    return this._auxNode;
  }

  /** The composited lookup: cloud radiance (rgb, linear) and transmittance (a) at this screen position. */
  setup(builder) {
    // Build the app's depth pass first, so its updateBefore (the scene render) runs before ours.
    if (this.depthNode) this.depthNode.build(builder);
    return this._outputNode;
  }

  /** The full-resolution cloud texture the composite reads this frame: the march target, or the latest history. */
  get outputTarget() { return this.history ? this.history.outputTexture : this.radianceTarget; }

  /** Drop the temporal history on the next frame (a camera cut the app knows of); a no-op for route "full". */
  resetHistory(cause = 'app') { this.history?.reset(cause); return this; }

  /** C = C_scene·T + L in linear HDR: put this before the app's single output transform. */
  over(sceneColorNode) { return compositeCloudOverScene(sceneColorNode, this); }

  /**
   * TSL: cloud-shadow transmittance at a world-space receiver (needs shadow.mode "map"). Receivers are
   * drawn in the app's pass, before the clouds update: they read the previous frame's product. The
   * node keeps the product across rebuilds unless its layout (shadow.*, the layers' altitude range)
   * changes; then call this again and set the material's needsUpdate.
   */
  shadowTransmittance(positionWorld) {
    if (this.params.shadow.mode !== 'map') throw new CloudParamsError([issue('shadow.mode', 'unsupported', 'shadowTransmittance() reads the shadow product: set shadow.mode to "map"')]);
    return this._parts.shadow.transmittanceNode(positionWorld);
  }

  /** The march compute kernel. */
  get marchKernel() { return this._parts?.kernel ?? null; }
  /** The textures the kernels sample (density grid, weather map, shape/detail noise, blue noise). */
  get textures() { return this._parts?.textures ?? {}; }
  /** The majorant grid (march.emptySpaceSkipping "macrocells") and the shadow product (shadow.mode "map"), once built. */
  get macrocells() { return this._parts?.macro ?? null; }
  get shadowMap() { return this._parts?.shadow ?? null; }

  /** Every GPU resource this node uses, with its registry entry (owner, format, size, bytes). */
  resources() {
    const out = [describeTexture(this.radianceTarget, 'CloudsNode')];
    if (this.counterTarget) out.push(describeTexture(this.counterTarget, 'CloudsNode'));
    {
      for (const t of this._parts.owned) out.push(describeTexture(t, 'CloudsNode'));
      for (const e of this._parts.noise) out.push(noiseVolumes.describe(e));
      if (this._parts.macro) out.push(...this._parts.macro.resources());
      if (this._parts.shadow) out.push(...this._parts.shadow.resources());
      if (this.history) out.push(...this.history.resources());
      // temporal.route "auto": the spare route's targets are allocated too.
      const sp = this._spare;
      if (sp) out.push(...[sp.radianceTarget, sp.counterTarget].filter(Boolean).map((t) => describeTexture(t, 'CloudsNode')), ...(sp.history?.resources() ?? []));
    }
    return out;
  }

  /** Release the current parts (keeping `keep`, a shadow product carried into the next build, and `kept`, its data textures). */
  _disposeParts(keep = null, kept = new Set()) {
    if (!this._parts) return;
    const { owned, noise, macro, shadow, kernel } = this._parts;
    for (const t of owned) if (!kept.has(t)) t.dispose();
    for (const e of noise) noiseVolumes.release(e);
    macro?.dispose(); if (shadow !== keep) shadow?.dispose(); kernel.dispose();
    this.counterTarget?.dispose(); this.counterTarget = null;
    if (this._spare) { disposeRouteParts(this._spare); this._spare = null; }
    this._parts = null;
  }

  dispose() {
    this._disposeParts();
    this.history?.dispose(); this.history = null;
    this.radianceTarget.dispose();
    this._noCloud?.dispose(); this._noCloud = null;
    super.dispose();
  }
}

/**
 * Clouds over an app's scene: `clouds(depthNode, camera, params).over(sceneColorNode)`.
 * @param {import('three/tsl').TextureNode | null} depthNode
 * @param {import('three/webgpu').PerspectiveCamera} camera
 * @param {object} [params]
 */
export const clouds = (depthNode, camera, params) => new CloudsNode(depthNode, camera, params);
