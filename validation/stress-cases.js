// The stress matrix of issue 11 §4 as configs plus a closed form per ray: a homogeneous slab (a box
// wide enough to be a plane-parallel layer along the rays that matter), lit by a collimated sun, seen
// from above, below, inside and along a 200 km horizontal path, with extinctions 1e-9…1e2 m⁻¹, steps
// 1 mm…10 km, g ±0.99, the sun below the horizon, density 100 and a camera 6.37e6 m from the origin.
// Along a straight ray through a plane-parallel layer both the view and the sun optical depths are
// linear in t, so single scattering integrates in closed form (slabRayClosedForm). Browser-safe.
import { cameraBasis, rayDirection, stratifiedOffsets } from '../examples/webgpu-weather-volume-clouds/camera-model.js';
import { evaluatePhase } from '../examples/webgpu-weather-volume-clouds/medium/phase.js';
import { rayBox } from './reference/integrator.js';

const E1 = (x) => (x < 1e-8 ? 1 - x / 2 : -Math.expm1(-x) / x);

/**
 * Closed-form single scattering and transmittance of one ray through a homogeneous slab.
 * @returns {{ L: number, T: number }} L per unit irradiance and phase already applied (E = 1 per channel)
 */
export function slabRayClosedForm(o, d, box, sigmaS, sigmaT, p, sun, far) {
  const [a, b] = rayBox(o, d, box.min, box.max), t0 = Math.max(a, 0), t1 = Math.min(b, far);
  if (!(t1 > t0)) return { L: 0, T: 1 };
  const len = t1 - t0, z0 = o[2] + d[2] * t0;
  // τ☉(t) = c0 + c1 (t − t0): the distance to the face the sun ray leaves by, over |sun_z|.
  const up = sun[2] > 0, c0 = sigmaT * (up ? box.max[2] - z0 : z0 - box.min[2]) / Math.abs(sun[2]);
  const c1 = sigmaT * (up ? -d[2] : d[2]) / Math.abs(sun[2]);
  const X = (sigmaT + c1) * len;
  const L = sigmaS * p * len * Math.exp(-c0 - Math.min(X, 0)) * E1(Math.abs(X));
  return { L, T: Math.exp(-sigmaT * len) };
}

/**
 * A raw config of one stress case.
 * @param {object} k case: { id, betaT, rho?, thickness?, halfWidth?, camera: 'above'|'below'|'inside'|'horizon', sunZ?, g?, steps?, shift?, quality?, lighting? }
 */
export function stressConfig(k) {
  const thickness = k.thickness ?? 1000, hw = k.halfWidth ?? 1e5, base = 1000, top = base + thickness, shift = k.shift ?? 0;
  const sz = k.sunZ ?? 0.5, sun = [0, Math.sqrt(1 - sz * sz), sz];
  const cams = {
    above: { position: [shift, 0, top + 10], target: [shift, 1e-3, top - 100] },
    below: { position: [shift, 0, base - 10], target: [shift, 1e-3, base + 100] },
    inside: { position: [shift, 0, base + thickness / 2], target: [shift, 1e-3, base] },
    horizon: { position: [shift - hw + 1, 0, base + thickness / 2], target: [shift, 0, base + thickness / 2] },
  };
  const c = cams[k.camera];
  return {
    camera: { ...c, up: k.camera === 'horizon' ? [0, 0, 1] : [0, 1, 0], fovXDeg: k.camera === 'horizon' ? 0.5 : 2, width: 4, height: 4, near: 0.1, far: k.far ?? 3e5 },
    sun: { directionToSun: sun, irradiance: [1, 1, 1] },
    medium: { density: { kind: 'box', value: k.rho ?? 1, boundsMin: [shift - hw, -hw, base], boundsMax: [shift + hw, hw, top] },
      betaS: k.betaT / (k.rho ?? 1), betaA: 0, phase: { kind: 'hg', g: k.g ?? 0.5 } },
    quality: k.quality ?? 'reference',
    march: { maxLightDistance: 1e6, ...(k.steps ? { primarySteps: k.steps } : {}), ...(k.march ?? {}) },
    ...(k.lighting ? { lighting: k.lighting } : {}),
  };
}

/** Closed-form L (rgb) and T per pixel of a normalized stress config, over its sub-pixel rays. */
export function stressClosedForm(config) {
  const cam = config.camera, W = cam.width, H = cam.height, basis = cameraBasis(cam), offs = stratifiedOffsets(config.march.subpixel);
  const m = config.medium, dn = m.density, box = { min: dn.boundsMin, max: dn.boundsMax }, s = config.sun.directionToSun;
  const sigmaT = dn.value * (m.betaS[0] + m.betaA[0]), sigmaS = dn.value * m.betaS[0];
  const L = new Float64Array(W * H * 3), T = new Float64Array(W * H);
  for (let py = 0; py < H; py++) for (let px = 0; px < W; px++) for (const [ox, oy] of offs) {
    const d = rayDirection(basis, px + ox, py + oy, W, H);
    const cosF = d[0] * basis.forward[0] + d[1] * basis.forward[1] + d[2] * basis.forward[2];
    const p = evaluatePhase(m.phase, d[0] * s[0] + d[1] * s[1] + d[2] * s[2]);
    const r = slabRayClosedForm(basis.origin, d, box, sigmaS, sigmaT, p, s, Math.min(cam.far, config.march.maxDistance) / cosF);
    const k = py * W + px;
    for (let c = 0; c < 3; c++) L[3 * k + c] += r.L * config.sun.irradiance[c] / offs.length;
    T[k] += r.T / offs.length;
  }
  return { L, T };
}

/** The matrix: every axis of issue 11 §4 that a closed form covers. */
export const STRESS_CASES = Object.freeze([
  ...[1e-9, 1e-4, 1e-2, 1, 100].map((betaT) => ({ id: `above-bt${betaT}`, betaT, camera: 'above' })),
  ...[1e-4, 1e-3, 1].map((betaT) => ({ id: `below-bt${betaT}`, betaT, camera: 'below' })),
  { id: 'inside-bt0.01', betaT: 0.01, camera: 'inside' },
  { id: 'horizon-200km-bt1e-5', betaT: 1e-5, camera: 'horizon', thickness: 10000, halfWidth: 1e5 },
  { id: 'step-1mm', betaT: 1, camera: 'above', thickness: 1, steps: 1000 },
  { id: 'step-10km', betaT: 1e-4, camera: 'above', thickness: 10000, steps: 1 },
  { id: 'sun-below-horizon', betaT: 1e-3, camera: 'above', sunZ: -0.4 },
  { id: 'g-0.99', betaT: 0.01, camera: 'above', g: 0.99 },
  { id: 'g--0.99', betaT: 0.01, camera: 'above', g: -0.99 },
  { id: 'rho-100', betaT: 1, rho: 100, camera: 'above' },
  { id: 'camera-6.37e6', betaT: 0.01, camera: 'above', shift: 6.37e6 },
]);
