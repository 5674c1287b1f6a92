// Composite: linear HDR cloud radiance over the linear host scene, before the app's one output transform.
//   C = C_scene · T + L      (premultiplied: L already carries the cloud's coverage)
//   α = 1 − T·(1 − α_scene)  (the clouds cover what the scene left transparent)
// The scene is clamped to the half-float maximum first: an HDR sun disc (three's SkyMesh) overflows an
// rgba16float scene target to Inf, and Inf · T = NaN behind an opaque cloud (T = 0).
import { vec4, vec3, float, min } from 'three/tsl';

/**
 * @param {import('three/tsl').Node} sceneColor linear scene radiance (vec4)
 * @param {import('three/tsl').Node} cloud vec4(L.rgb, T)
 */
// #region lesson-01-composite
export const compositeCloudOverScene = (sceneColor, cloud) =>
  vec4(min(sceneColor.rgb, vec3(65504)).mul(cloud.a).add(cloud.rgb), float(1).sub(cloud.a.mul(float(1).sub(sceneColor.a))));
// #endregion
