// A host TAA jitters the camera: three's TRAANode calls camera.setViewOffset(w, h, dx, dy, w, h) with
// Halton offsets |dx|, |dy| ≤ ½ px before the render pipeline and clears it after, so every node of
// the frame sees the jittered projection. The cloud history would then be resampled by the jitter's
// change every frame, as if the camera moved (lesson 08: repeated sub-pixel resampling blurs and lags
// the history), so the clouds follow the camera without it: their own sub-pixel lattice already
// integrates each pixel's area.
import { PerspectiveCamera, DataTexture, RGBAFormat, HalfFloatType, NearestFilter } from 'three/webgpu';

// #region lesson-09-host-jitter
/**
 * True when the camera's view offset is a whole-frame shift of at most one pixel of the drawing buffer
 * (width × height) — a TAA jitter — not a tile of a larger frame (multi-monitor, tiled renders) or a
 * larger shift, which the clouds must follow.
 * @param {import('three/webgpu').Camera} camera
 * @param {number} width drawing-buffer pixels @param {number} height
 */
export function isHostJitter(camera, width, height) {
  const v = camera.view;
  return !!(v && v.enabled && v.width === v.fullWidth && v.height === v.fullHeight
    && Math.abs(v.offsetX) * width <= v.fullWidth && Math.abs(v.offsetY) * height <= v.fullHeight);
}

/**
 * The camera the clouds follow this frame: the app's, or, under a host jitter with
 * temporal.hostJitter "remove", `scratch` set to it without the offset (only what the node reads:
 * the lens, the view and the world matrices; the app's camera is not touched).
 * @param {import('three/webgpu').Camera} camera the app's, world matrix up to date
 * @param {'remove' | 'follow'} mode
 * @param {PerspectiveCamera} scratch the node's own
 * @param {number} width drawing-buffer pixels @param {number} height
 */
export function followedCamera(camera, mode, scratch, width, height) {
  if (mode !== 'remove' || !camera.isPerspectiveCamera || !isHostJitter(camera, width, height)) return camera;
  for (const k of ['fov', 'zoom', 'near', 'far', 'focus', 'aspect', 'filmGauge', 'filmOffset', 'coordinateSystem']) scratch[k] = camera[k];
  scratch.view = { ...camera.view, enabled: false };
  scratch.matrixWorld.copy(camera.matrixWorld);
  scratch.matrixWorldInverse.copy(camera.matrixWorldInverse);
  scratch.updateProjectionMatrix();     // the projection without the offset
  return scratch;
}
// #endregion

export const jitterScratch = () => new PerspectiveCamera();

/**
 * Why the camera has no rays this frame, or null: a non-finite projection (e.g. camera.aspect NaN)
 * or world matrix, named by field.
 * @param {import('three/webgpu').Camera} camera
 */
export function nonFiniteCamera(camera) {
  if (!camera.projectionMatrix.elements.every(Number.isFinite)) return `camera.projectionMatrix is not finite (camera.aspect ${camera.aspect}, fov ${camera.fov})`;
  if (!camera.matrixWorld.elements.every(Number.isFinite)) return 'camera.matrixWorld is not finite';
  return null;
}

/** One texel of no cloud (L = 0, T = 1), what the composite shows on a skipped frame before any march. */
export function noCloudTexture() {
  const t = new DataTexture(new Uint16Array([0, 0, 0, 0x3c00]), 1, 1, RGBAFormat, HalfFloatType);   // 0x3c00: 1 in half float
  t.minFilter = t.magFilter = NearestFilter; t.generateMipmaps = false; t.name = 'noCloud'; t.needsUpdate = true;
  return t;
}
