// Pinhole camera shared by the GPU kernel (as uniforms) and the CPU reference (in float64).
// Conventions (render-CLI contract): pixel (0,0) is the top-left; camera +x is image right;
// the basis matches three's Object3D.lookAt for a camera (right = forward × up).

/** @typedef {[number, number, number]} Vec3 */

const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
const normalize = (a) => { const l = Math.hypot(a[0], a[1], a[2]); return [a[0] / l, a[1] / l, a[2] / l]; };

/**
 * Orthonormal camera basis and half-angle tangents from a normalized config camera.
 * @param {{position: Vec3, target: Vec3, up: Vec3, fovXDeg: number, width: number, height: number}} camera
 */
export function cameraBasis(camera) {
  const forward = normalize(sub(camera.target, camera.position));
  const right = normalize(cross(forward, camera.up));
  const up = cross(right, forward);
  const tanHalfX = Math.tan((camera.fovXDeg * Math.PI) / 360);
  const tanHalfY = (tanHalfX * camera.height) / camera.width;
  return { origin: [...camera.position], forward, right, up, tanHalfX, tanHalfY };
}

/**
 * Unit direction of the ray through image position (px, py) in pixels, measured from the
 * top-left corner (px = x + 0.5 is the centre of column x).
 * @param {ReturnType<typeof cameraBasis>} basis
 */
export function rayDirection(basis, px, py, width, height) {
  const sx = ((2 * px) / width - 1) * basis.tanHalfX;
  const sy = (1 - (2 * py) / height) * basis.tanHalfY;
  const { forward: f, right: r, up: u } = basis;
  return normalize([f[0] + sx * r[0] + sy * u[0], f[1] + sx * r[1] + sy * u[1], f[2] + sx * r[2] + sy * u[2]]);
}

/** Stratified sub-pixel offsets in [0,1)²: centres of an n×n grid (deterministic, converges to the pixel-area mean). */
export function stratifiedOffsets(n) {
  const out = [];
  for (let j = 0; j < n; j++) for (let i = 0; i < n; i++) out.push([(i + 0.5) / n, (j + 0.5) / n]);
  return out;
}

/** Vertical field of view in degrees for three's PerspectiveCamera. */
export const fovYDegFromX = (fovXDeg, width, height) =>
  (360 / Math.PI) * Math.atan((Math.tan((fovXDeg * Math.PI) / 360) * height) / width);
