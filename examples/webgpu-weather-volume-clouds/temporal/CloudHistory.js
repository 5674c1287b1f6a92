// The temporal state of one clouds() node (lessons 08–09): the lattice's depth target, the
// full-resolution history (ping-pong), the previous camera, the reset causes and the resolve kernel.
// Per frame (CloudsNode.updateBefore): `beginFrame` picks this frame's lattice pixel and decides on a
// reset before the march; `resolve` runs the resolve kernel after it and swaps the ping-pong.
import { Vector2, Vector3, Matrix4 } from 'three/webgpu';
import { uniform, texture, screenUV } from 'three/tsl';
import { createResource, describeTexture } from '../resources.js';
import { latticeOffset, blockCentre, latticeSize } from './jitter.js';
import { resetCause } from './resetCauses.js';
import { shellAxes } from '../majorant/axes.js';
import { LIMITS } from '../config/schema.js';
import { buildResolveKernel } from './resolveKernel.js';

/** Layers a weather density may have: one relative shift and altitude band each. */
const MAX_LAYERS = LIMITS.maxLayers;

const _m = /*@__PURE__*/ new Matrix4(), _p = /*@__PURE__*/ new Matrix4();

/**
 * The count decay's length λ in this image's pixels (resolveKernel.js: n·e^{−|Δp|/λ}): temporal.motionPixels,
 * or temporal.motionDegrees of view turned into pixels at the image centre, λ = θ·f with f = P₁₁·H/2 the
 * focal length in pixels. An angle keeps the decay's reach in the view, so it grows with the image: the
 * best length measured for ultra was 2 px at 64×36, 4 at 128×72 and 8 or more at 256×144
 * (validation/evidence/tier-motion-floor.json), one angle at a 60° field of view.
 * @param {{ motionPixels?: number, motionDegrees?: number }} t normalized temporal params
 * @param {number} p11 the projection's [1][1] (1 / tan of half the vertical field of view)
 * @param {number} height the image's height (pixels)
 */
export function countDecayPixels(t, p11, height) {
  // Normalized params hold one of the two (config/rules.js temporal): both means a caller patched one in beside the other.
  if ((t.motionDegrees != null) === (t.motionPixels != null)) throw new TypeError(`temporal: exactly one of motionPixels (${t.motionPixels}) and motionDegrees (${t.motionDegrees}) must be set`);
  const lambda = t.motionDegrees != null ? (t.motionDegrees * Math.PI / 180) * (p11 * height / 2) : t.motionPixels;
  // A non-positive length would make the count grow with motion (or NaN): refuse it (a projection with P₁₁ ≤ 0).
  if (!(lambda > 0 && Number.isFinite(lambda))) throw new RangeError(`temporal: the count decay's length is ${lambda} px (motionPixels ${t.motionPixels}, motionDegrees ${t.motionDegrees}, P11 ${p11}, height ${height}): it must be a finite length > 0`);
  return lambda;
}

export class CloudHistory {
  /**
   * @param {object} temporal normalized temporal params (route "reduced" or "sparse")
   * @param {import('../state/CloudState.js').CloudState} state
   */
  constructor(temporal, state) {
    this.params = temporal; this.state = state; this.scale = temporal.scale;
    /** Uniforms the march (lattice) and the resolve read; the tunables follow setParams. */
    this.uniforms = {
      lattice: uniform(new Vector2(1, 1)), jitter: uniform(new Vector2()),
      previousViewProjection: uniform(new Matrix4()), eyeDelta: uniform(new Vector3()), cloudShift: uniform(new Vector3()),
      depthTolerance: uniform(0.1), maxVelocity: uniform(64), clipGamma: uniform(3), alphaFresh: uniform(0.5), reset: uniform(1), motionPixels: uniform(2), driftPixels: uniform(0.25),
      // Per weather layer: its altitude band (m) and its own drift relative to the air over the clock
      // step (m, world; −motion.weather·Δt on the shell's horizontal axes), added to cloudShift for the
      // pixels whose cloud point lies in that layer.
      layerBand: Array.from({ length: MAX_LAYERS }, () => uniform(new Vector2(0, -1))), layerShift: Array.from({ length: MAX_LAYERS }, () => uniform(new Vector3())),
      // Per layer: how far its noise (shape or detail, whichever slides farther) moved against its outline over the step (m, world).
      layerSlide: Array.from({ length: MAX_LAYERS }, () => uniform(new Vector3())),
    };
    this.sampleDepth = createResource('cloudSampleDepth', [1, 1]);
    this.histories = [createResource('history', [1, 1], null, 'history.0'), createResource('history', [1, 1], null, 'history.1')];
    this.auxes = [createResource('historyAux', [1, 1], null, 'historyAux.0'), createResource('historyAux', [1, 1], null, 'historyAux.1')];
    this.current = 0;                       // index of the history written last frame (read by the composite)
    /** The composite's lookup and the debug views' aux lookup: their textures follow the ping-pong. */
    this.outputNode = texture(this.histories[0], screenUV);
    this.previous = null;                   // the previous frame's record (temporal/resetCauses.js)
    /** Why the history was last reset, and counts. */
    this.info = { lastReset: null, resets: 0, frames: 0 };
    this._forceReset = 'first-frame';
    this.setParams(temporal);
  }

  setParams(t) {
    this.params = t; const u = this.uniforms;
    // The kernel divides by it wherever a layer's noise slides: a length that is not finite and > 0 would put NaN in every accepted pixel.
    if (!(Number.isFinite(t.driftPixels) && t.driftPixels >= 1e-6)) throw new RangeError(`CloudHistory: temporal.driftPixels must be a finite number ≥ 1e-6 px, got ${t.driftPixels}`);
    u.depthTolerance.value = t.depthTolerance; u.maxVelocity.value = t.maxVelocity; u.clipGamma.value = t.clipGamma; u.driftPixels.value = t.driftPixels;   // motionPixels: set every frame (beginFrame)
  }

  /** Build the two resolve kernels (A→B, B→A) for the march's sample target. */
  build(sampleTarget, depthTexture) {
    this.kernels?.forEach((k) => k.dispose());
    this.kernels = [0, 1].map((w) => buildResolveKernel({ state: this.state, temporal: this.params, u: this.uniforms, depthTexture,
      textures: { sample: sampleTarget, sampleDepth: this.sampleDepth, historyIn: this.histories[1 - w], auxIn: this.auxes[1 - w], historyOut: this.histories[w], auxOut: this.auxes[w] } }));
    this._resize(this.width ?? 1, this.height ?? 1);   // (re)sets the new kernels' dispatch count
  }

  /** The march's lattice: its uniforms and block size. */
  get lattice() { return { size: this.uniforms.lattice, jitter: this.uniforms.jitter, scale: this.scale }; }

  /** Drop the history on the next frame (an app's camera cut, a teleport it knows of). */
  reset(cause = 'app') { this._forceReset = cause; }

  /** Full-resolution size (the node's); the lattice follows. */
  setSize(width, height) { if (width !== this.width || height !== this.height) this._resize(width, height); }

  _resize(width, height) {
    const [lw, lh] = latticeSize(width, height, this.scale);
    this.sampleDepth.setSize(lw, lh);
    for (const t of [...this.histories, ...this.auxes]) t.setSize(width, height);
    this.uniforms.lattice.value.set(lw, lh);
    if (this.kernels) for (const k of this.kernels) k.count = width * height;
    this.width = width; this.height = height;
    return lw * lh;
  }

  /**
   * Before the march: size, this frame's lattice pixel, the previous camera relative to this eye, the
   * cloud's shift over the clock step, the response α and whether the history survives.
   * @returns {number} marched samples (the march kernel's dispatch count)
   */
  beginFrame({ cameraView, width, height, frameIndex, deltaTime, displacement, structure, weather }) {
    const u = this.uniforms, st = this.state, t = this.params, s = this.scale;
    const samples = width === this.width && height === this.height ? u.lattice.value.x * u.lattice.value.y : this._resize(width, height);
    const [jx, jy] = t.route === 'sparse' ? latticeOffset(frameIndex, s) : blockCentre(s);
    u.jitter.value.set(jx, jy);
    // The previous and current views come from the camera owner's CameraViewPublication
    // (boundary/presentation.js): view rotation and projection, camera-relative (no translation).
    const vp = (view, proj) => new Matrix4().multiplyMatrices(_p.fromArray(proj), _m.fromArray(view).setPosition(0, 0, 0));
    const eye = (g) => [-g.matrix[12], -g.matrix[13], -g.matrix[14]];
    const record = { eye: eye(cameraView.globalToRenderCurrent), forward: st.uniforms.forward.value.toArray(), sun: st.uniforms.directionToSun.value.toArray(), irradiance: st.uniforms.irradiance.value.toArray(),
      time: st.uniforms.time.value, coverage: st.uniforms.coverageScale.value, width, height, structure, weather, displacement: displacement ?? [0, 0, 0],
      viewProjection: vp(cameraView.viewMatrixCurrent, cameraView.projectionMatrixCurrent) };
    // #region lesson-08-reset
    const cause = this._forceReset ?? resetCause(this.previous, record, t);
    this._forceReset = null;
    u.reset.value = cause ? 1 : 0;
    if (cause) { this.info.lastReset = { frame: this.info.frames, cause }; this.info.resets++; }
    const prev = this.previous ?? record;
    u.previousViewProjection.value.copy(this.previous ? vp(cameraView.viewMatrixPrevious, cameraView.projectionMatrixPrevious) : record.viewProjection);
    // Float64 on the CPU: this eye relative to the last, and where the cloud at a point now was then
    // (the air displacement since the last frame: −∫v dt, which is −v·Δt for a constant wind).
    const prevEye = this.previous ? eye(cameraView.globalToRenderPrevious) : record.eye;
    u.eyeDelta.value.set(record.eye[0] - prevEye[0], record.eye[1] - prevEye[1], record.eye[2] - prevEye[2]);
    const D = record.displacement, D0 = prev.displacement;
    u.cloudShift.value.set(-(D[0] - D0[0]), -(D[1] - D0[1]), -(D[2] - D0[2]));
    this._setLayerShifts(record.time - prev.time);
    u.motionPixels.value = countDecayPixels(t, cameraView.projectionMatrixCurrent[5], height);
    // A pixel is marched once every s² frames: its fresh-sample weight covers that much time.
    u.alphaFresh.value = t.route === 'sparse' ? 1 - Math.exp(-(s * s * Math.max(deltaTime, 0)) / t.responseTime) : 1;
    // #endregion
    this.previous = record;
    this.info.frames++;
    return samples;
  }

  /**
   * Each layer's drift relative to the air over a clock step dt (s): −(e_h0·v0 + e_h1·v1)·dt with
   * v = motion.weather (m/s) and e_h the shell's horizontal axes — the weather map moves the layer's
   * clouds, so their history moves with it (temporal.layerMotion false: the common advection only).
   * And how far the noise inside the outline slid against it: (v_w − v_n)·dt, v_n = motion.shape or
   * motion.detail (relative to the air, world axes), whichever is farther from the weather's drift.
   */
  _setLayerShifts(dt) {
    const d = this.state.params.medium.density, u = this.uniforms, on = this.params.layerMotion !== false && d.kind === 'weather';
    const ax = d.kind === 'weather' ? shellAxes(d.shell) : null;
    for (let k = 0; k < MAX_LAYERS; k++) {
      const L = on ? d.layers[k] : undefined;
      if (!L) { u.layerBand[k].value.set(0, -1); u.layerShift[k].value.set(0, 0, 0); u.layerSlide[k].value.set(0, 0, 0); continue; }
      const w = [0, 0, 0]; w[ax.h[0]] = L.motion.weather[0]; w[ax.h[1]] = L.motion.weather[1];
      const slide = [L.motion.shape, L.motion.detail].map((n) => w.map((x, i) => (x - n[i]) * dt)).reduce((a, b) => (Math.hypot(...b) > Math.hypot(...a) ? b : a));
      u.layerBand[k].value.set(L.base, L.top); u.layerShift[k].value.fromArray(w.map((x) => 0 - x * dt)); u.layerSlide[k].value.fromArray(slide);
    }
  }

  /** After the march: the resolve kernel writes the other history, which the composite then reads. */
  resolve(renderer) {
    const w = 1 - this.current;
    renderer.compute(this.kernels[w]);
    this.current = w;
    this.outputNode.value = this.histories[w];
  }

  get outputTexture() { return this.histories[this.current]; }
  get auxTexture() { return this.auxes[this.current]; }

  resources() {
    return [this.sampleDepth, ...this.histories, ...this.auxes].map((t) => describeTexture(t, 'CloudHistory'));
  }

  dispose() {
    this.kernels?.forEach((k) => k.dispose());
    for (const t of [this.sampleDepth, ...this.histories, ...this.auxes]) t.dispose();
  }
}
