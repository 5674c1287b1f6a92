// Camera rays in the camera-relative frame (origin = the eye), from a three camera's basis and
// projection (state/CloudState.js#setCamera), and the opaque scene's depth along them.
// Pixel (0, 0) is the top-left; px = x + ½ is the centre of column x.
import { float, int, ivec2, normalize, dot, select, min, floor, textureLoad } from 'three/tsl';

/**
 * Unit direction through image position (px, py) of a W×H target, and cos of its angle to the
 * forward axis (view depth = distance · cosF).
 * View space: x/−z = (x_ndc + P₀₂)/P₀₀, y/−z = (y_ndc + P₁₂)/P₁₁, so offsets and jitter are honoured.
 */
export function pixelRay(state, px, py) {
  const u = state.uniforms;
  const ndcX = px.mul(2).div(u.size.x).sub(1), ndcY = float(1).sub(py.mul(2).div(u.size.y));
  const vx = ndcX.add(u.rayOffset.x).mul(u.rayScale.x), vy = ndcY.add(u.rayOffset.y).mul(u.rayScale.y);
  const dir = normalize(u.forward.add(u.right.mul(vx)).add(u.up.mul(vy))).toVar();
  return { dir, cosF: dot(dir, u.forward) };
}

/**
 * View depth (m along the forward axis) of the opaque scene at pixel (x, y) of the cloud target:
 * the depth texture's texel under the pixel centre, perspective [0, 1] depth with the camera's own
 * near/far; depth 1 (nothing drawn) marches to maxDistance. Never beyond maxDistance.
 * @param {import('three/webgpu').Texture | null} depthTexture
 */
export function opaqueViewDepth(state, depthTexture, x, y) {
  const u = state.uniforms;
  if (!depthTexture) return u.maxDistance;
  // #region lesson-01-depth
  const dx = floor(float(x).add(0.5).mul(u.depthSize.x).div(u.size.x)), dy = floor(float(y).add(0.5).mul(u.depthSize.y).div(u.size.y));
  const d = textureLoad(depthTexture, ivec2(int(dx), int(dy))).x;
  const z = u.near.mul(u.cameraFar).div(u.cameraFar.sub(d.mul(u.cameraFar.sub(u.near))));   // −viewZ for WebGPU [0,1] depth
  return select(d.greaterThanEqual(1), u.maxDistance, min(z, u.maxDistance));
  // #endregion
}
