// Composite: linear HDR cloud radiance over the linear host scene, before the one output transform.
//   C = C_scene · T + L      (premultiplied: L already carries the cloud's coverage)
import { vec4 } from 'three/tsl';

/**
 * @param {import('three/tsl').Node} sceneColor linear scene radiance (vec4)
 * @param {import('three/tsl').Node} cloud vec4(L.rgb, T)
 */
export const compositeCloudOverScene = (sceneColor, cloud) => vec4(sceneColor.rgb.mul(cloud.a).add(cloud.rgb), 1);
