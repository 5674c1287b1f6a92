// A host TAA jitters the camera: three's TRAANode calls camera.setViewOffset(w, h, dx, dy, w, h) with
// Halton offsets |dx|, |dy| ≤ ½ px before the render pipeline and clears it after, so every node of
// the frame sees the jittered projection. The cloud history would then be resampled by the jitter's
// change every frame, as if the camera moved (lesson 08: repeated sub-pixel resampling blurs and lags
// the history), so the clouds follow the camera without it: their own sub-pixel lattice already
// integrates each pixel's area.
import { PerspectiveCamera } from 'three/webgpu';

// #region lesson-09-host-jitter
/**
 * True when the camera's view offset is a whole-frame shift under one pixel (a TAA jitter), not a
 * tile of a larger frame (multi-monitor, tiled renders), which the clouds must follow.
 * @param {import('three/webgpu').Camera} camera
 */
export function isHostJitter(camera) {
  const v = camera.view;
  return !!(v && v.enabled && v.width === v.fullWidth && v.height === v.fullHeight && Math.abs(v.offsetX) <= 1 && Math.abs(v.offsetY) <= 1);
}

/**
 * The camera the clouds follow this frame: the app's, or, under a host jitter with
 * temporal.hostJitter "remove", `scratch` made a copy of it without the offset (the app's camera
 * is not touched).
 * @param {import('three/webgpu').Camera} camera the app's, world matrix up to date
 * @param {'remove' | 'follow'} mode
 * @param {PerspectiveCamera} scratch the node's own copy
 */
export function followedCamera(camera, mode, scratch) {
  if (mode !== 'remove' || !camera.isPerspectiveCamera || !isHostJitter(camera)) return camera;
  scratch.copy(camera, false);
  scratch.matrixWorld.copy(camera.matrixWorld);
  scratch.matrixWorldInverse.copy(camera.matrixWorldInverse);
  scratch.clearViewOffset();     // the copy's projection without the offset (updateProjectionMatrix)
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
