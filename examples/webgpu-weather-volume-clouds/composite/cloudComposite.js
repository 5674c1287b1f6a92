// Composite: linear HDR cloud radiance over the linear host scene, before the app's one output transform.
//   C = C_scene · T + L      (premultiplied: L already carries the cloud's coverage)
//   α = 1 − T·(1 − α_scene)  (the clouds cover what the scene left transparent)
import { vec4, float } from 'three/tsl';

/**
 * @param {import('three/tsl').Node} sceneColor linear scene radiance (vec4)
 * @param {import('three/tsl').Node} cloud vec4(L.rgb, T)
 */
// #region lesson-01-composite
export const compositeCloudOverScene = (sceneColor, cloud) =>
  vec4(sceneColor.rgb.mul(cloud.a).add(cloud.rgb), float(1).sub(cloud.a.mul(float(1).sub(sceneColor.a))));
// #endregion
