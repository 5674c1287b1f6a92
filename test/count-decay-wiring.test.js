// CloudHistory.beginFrame sets the resolve kernel's count-decay length (u.motionPixels, in pixels) every
// frame from the tier's temporal section and the frame's projection and height: an angle (ultra, high)
// grows with the image, a length in pixels (default) does not. The kernel reads only this uniform
// (temporal/resolveKernel.js); tier-motion-floor.json has the GPU runs at the lengths it gives.
import { describe, it, expect } from 'vitest';
import { PerspectiveCamera, Vector3 } from 'three/webgpu';
import { CloudHistory } from '../examples/webgpu-weather-volume-clouds/temporal/CloudHistory.js';
import { validateCloudParams } from '../examples/webgpu-weather-volume-clouds/config/index.js';

const temporalOf = (quality, extra = {}) => validateCloudParams({ quality, ...extra }).normalized.temporal;
/** The few parts of a CloudState that beginFrame reads. */
const stubState = () => ({ params: { medium: { density: { kind: 'procedural' } } },
  uniforms: { forward: { value: new Vector3(0, 0, -1) }, directionToSun: { value: new Vector3(0, 1, 0) }, irradiance: { value: new Vector3(1, 1, 1) }, time: { value: 0 }, coverageScale: { value: 1 } } });
/** A CameraViewPublication-shaped view of a 60° camera (no translation). */
function view(aspect) {
  const cam = new PerspectiveCamera(60, aspect, 1, 1e5); cam.updateMatrixWorld(); cam.updateProjectionMatrix();
  const v = cam.matrixWorldInverse.toArray(), p = cam.projectionMatrix.toArray(), g = { matrix: new Array(16).fill(0).map((_, i) => (i % 5 === 0 ? 1 : 0)) };
  return { viewMatrixCurrent: v, projectionMatrixCurrent: p, viewMatrixPrevious: v, projectionMatrixPrevious: p, globalToRenderCurrent: g, globalToRenderPrevious: g };
}
function lengthAt(temporal, width, height) {
  const h = new CloudHistory(temporal, stubState());
  h.beginFrame({ cameraView: view(width / height), width, height, frameIndex: 0, deltaTime: 1 / 60, displacement: [0, 0, 0], structure: 0, weather: 0 });
  const px = h.uniforms.motionPixels.value; h.dispose(); return px;
}

describe('the count decay\'s length, set every frame', () => {
  it('ultra\'s 3.7° is 2.01 / 4.03 / 8.05 px at 36 / 72 / 144 px high; default\'s 4 px stays 4 px', () => {
    expect([[64, 36], [128, 72], [256, 144]].map(([w, h]) => +lengthAt(temporalOf('ultra'), w, h).toFixed(2))).toEqual([2.01, 4.03, 8.05]);
    expect([[64, 36], [256, 144]].map(([w, h]) => lengthAt(temporalOf('default'), w, h))).toEqual([4, 4]);
    // An app's length in pixels on the ultra tier is used as given, at any size.
    expect(lengthAt(temporalOf('ultra', { temporal: { motionPixels: 3 } }), 256, 144)).toBe(3);
  });
});
