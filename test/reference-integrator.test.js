// The CPU float64 reference integrator against closed forms (it is the oracle for the GPU gates,
// so it must itself be right): transmittance, constant-sun segments, the σt → 0 limit, and a
// homogeneous layer seen from below (μ ≠ μ0 and μ = μ0) and from above.
import { describe, it, expect } from 'vitest';
import { integrateRay, renderReference, rayBox, densitySampler, opticalModel } from '../validation/reference/integrator.js';
import { segmentTransmittance, constantSunSegment, layerFromBelow, layerFromAbove } from '../validation/reference/closed-forms.js';
import { phaseHG } from '../examples/webgpu-weather-volume-clouds/medium/phase.js';
import { makeBlob } from '../validation/fixtures/make-blob.js';
import { relativeRmse } from '../validation/metrics.js';

const unit = (v) => { const l = Math.hypot(...v); return v.map((x) => x / l); };
const rel = (a, b) => Math.abs(a - b) / Math.abs(b);

function boxModel({ bmin, bmax, betaS, betaA, sun, E = [3, 3, 3], g = 0, N = 64, M = 4 }) {
  const config = { sun: { directionToSun: unit(sun), irradiance: E },
    medium: { density: { kind: 'box', value: 1, boundsMin: bmin, boundsMax: bmax }, betaS: [betaS, betaS, betaS],
      betaA: [betaA, betaA, betaA], phase: { kind: 'hg', g } } };
  return opticalModel(config, null, { primarySteps: N, lightSteps: M });
}

describe('reference integrator: closed forms', () => {
  it('transmittance of a segment is exp(−σt ℓ)', () => {
    const m = boxModel({ bmin: [0, -10, -10], bmax: [700, 10, 10], betaS: 0.002, betaA: 0.001, sun: [0, 0, 1], N: 7 });
    const r = integrateRay(m, [-5, 0, 0], [1, 0, 0], 0, Infinity);
    expect(rel(r.T, segmentTransmittance(0.003, 700))).toBeLessThan(1e-12);
  });

  it('constant sun transmittance: L = σs p E Ts (1 − e^{−σt ℓ})/σt', () => {
    // Horizontal ray at z = 40 in a slab z ∈ [0, 100], sun overhead: every sample sees 60 m of medium sunward.
    const m = boxModel({ bmin: [0, -1e4, 0], bmax: [500, 1e4, 100], betaS: 0.004, betaA: 0.001, sun: [0, 0, 1], g: 0.3, N: 16 });
    const d = [1, 0, 0], r = integrateRay(m, [-1, 0, 40], d, 0, Infinity);
    const p = phaseHG(0, 0.3), Ts = Math.exp(-0.005 * 60);
    expect(rel(r.L[0], constantSunSegment(0.004, 0.005, p, 3, Ts, 500))).toBeLessThan(1e-12);
  });

  it('the σt → 0 limit is σs p E Ts ℓ (no cancellation blow-up)', () => {
    const m = boxModel({ bmin: [0, -1e4, 0], bmax: [500, 1e4, 100], betaS: 1e-13, betaA: 0, sun: [0, 0, 1], N: 3 });
    const r = integrateRay(m, [-1, 0, 40], [1, 0, 0], 0, Infinity);
    const p = phaseHG(0, 0);
    expect(rel(r.L[0], 1e-13 * p * 3 * 500)).toBeLessThan(1e-9);
    expect(rel(constantSunSegment(1e-13, 1e-13, p, 3, 1, 500), 1e-13 * p * 3 * 500)).toBeLessThan(1e-9);
  });

  const layer = { bmin: [-1e6, -1e6, 1000], bmax: [1e6, 1e6, 2000], betaS: 0.0008, betaA: 0.0002 };   // τ = 1, ω = 0.8
  const tau = 1, omega = 0.8;
  const dirFromZenith = (deg, az = 0) => { const z = (deg * Math.PI) / 180, a = (az * Math.PI) / 180; return [Math.sin(z) * Math.cos(a), Math.sin(z) * Math.sin(a), Math.cos(z)]; };

  it.each([[40, 60], [10, 70], [70, 20]])('camera below, view zenith %i°, sun zenith %i°', (vz, sz) => {
    const sun = dirFromZenith(sz, 120), d = dirFromZenith(vz);
    const m = boxModel({ ...layer, sun, g: 0.6, N: 4000, M: 1 });
    const r = integrateRay(m, [0, 0, 0], d, 0, Infinity);
    const mu = d[2], mu0 = sun[2], p = phaseHG(d[0] * sun[0] + d[1] * sun[1] + d[2] * sun[2], 0.6);
    expect(rel(r.L[0], layerFromBelow(omega, p, 3, tau, mu, mu0))).toBeLessThan(1e-6);
    expect(rel(r.T, Math.exp(-tau / mu))).toBeLessThan(1e-12);
  });

  it('camera below with μ = μ0 matches the limit ω p E (τ/μ0) e^{−τ/μ0}', () => {
    const sun = dirFromZenith(60, 120), d = dirFromZenith(60);
    const m = boxModel({ ...layer, sun, g: 0.6, N: 4000, M: 1 });
    const r = integrateRay(m, [0, 0, 0], d, 0, Infinity);
    const p = phaseHG(d[0] * sun[0] + d[1] * sun[1] + d[2] * sun[2], 0.6);
    expect(rel(r.L[0], omega * p * 3 * (tau / 0.5) * Math.exp(-tau / 0.5))).toBeLessThan(1e-6);
    // and the closed-form helper's general branch approaches its own limit
    expect(rel(layerFromBelow(omega, p, 3, tau, 0.5 + 1e-6, 0.5), layerFromBelow(omega, p, 3, tau, 0.5, 0.5))).toBeLessThan(1e-5);
  });

  it.each([[30, 50], [60, 10]])('camera above looking down, nadir %i°, sun zenith %i°', (nz, sz) => {
    const sun = dirFromZenith(sz, 60), d = dirFromZenith(180 - nz);
    const m = boxModel({ ...layer, sun, g: 0.6, N: 4000, M: 1 });
    const r = integrateRay(m, [0, 0, 3000], d, 0, Infinity);
    const mu = -d[2], mu0 = sun[2], p = phaseHG(d[0] * sun[0] + d[1] * sun[1] + d[2] * sun[2], 0.6);
    expect(rel(r.L[0], layerFromAbove(omega, p, 3, tau, mu, mu0))).toBeLessThan(1e-6);
  });

  it('rays clip to [near, depth]: a far limit inside the layer shortens the path', () => {
    const m = boxModel({ ...layer, sun: [0, 0, 1], N: 64 });
    const r = integrateRay(m, [0, 0, 0], [0, 0, 1], 0, 1500);
    expect(rel(r.T, Math.exp(-0.001 * 500))).toBeLessThan(1e-12);
    expect(rayBox([0, 0, 0], [0, 0, 1], layer.bmin, layer.bmax)).toEqual([1000, 2000]);
  });
});

describe('reference integrator: voxel grid conventions and convergence', () => {
  it('trilinear samples hit voxel centres exactly and clamp over the outer half voxel', () => {
    const dims = [4, 3, 2], data = Float32Array.from({ length: 24 }, (_, i) => i);
    const rho = densitySampler({ kind: 'grid', dims, boundsMin: [0, 0, 0], boundsMax: [4, 3, 2] }, data);
    expect(rho([1.5, 0.5, 0.5])).toBe(1);          // centre of voxel (1,0,0)
    expect(rho([2.5, 1.5, 1.5])).toBe(2 + 4 * (1 + 3 * 1));
    expect(rho([0.1, 0.5, 0.5])).toBe(0);          // outer half voxel: edge value
    expect(rho([2, 0.5, 0.5])).toBeCloseTo(1.5, 12);
  });

  it('converges at second order in step size on the blob (oracle self-check)', () => {
    const config = {
      camera: { position: [-459, -934, 955], target: [450, 520, 1500], up: [0, 0, 1], fovXDeg: 26, width: 10, height: 10, near: 0.1, far: 1e6 },
      sun: { directionToSun: unit([0.45, -0.35, 0.82]), irradiance: [3, 3, 3] },
      medium: { density: { kind: 'grid', dims: [32, 32, 32], boundsMin: [0, 0, 1000], boundsMax: [1000, 1000, 2000] },
        betaS: [0.01, 0.01, 0.01], betaA: [0.0005, 0.0005, 0.0005], phase: { kind: 'hg', g: 0.5 } },
    };
    const data = makeBlob();
    const run = (N, M) => renderReference(config, data, { primarySteps: N, lightSteps: M, subpixel: 1 }).radiance;
    const a = run(64, 16), b = run(128, 32), c = run(256, 64);
    const eAB = relativeRmse(a, c), eBC = relativeRmse(b, c);
    expect(eBC).toBeLessThan(1e-3);                 // the 256/64 oracle is converged far below the 0.5 % gate
    expect(eAB / eBC).toBeGreaterThan(3);           // ≈ 5 for a second-order method measured against 256/64
  });
});
