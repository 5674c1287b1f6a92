// Issue 11 §1: optically thick steps. The CPU reference integrator (the GPU gates' oracle) with the
// split-step scheme against the half-space closed form, and the old midpoint source failing it.
import { describe, it, expect } from 'vitest';
import { validateCloudConfig } from '../examples/webgpu-weather-volume-clouds/config/index.js';
import { renderReference, integrateRay } from '../validation/reference/integrator.js';
import { thickSlabConfig, thickSlabClosedForm, fluxError, THICK_BETAS } from '../validation/thick-slab.js';

const render = (betaS, side, quality, march = {}) => {
  const r = validateCloudConfig(thickSlabConfig(betaS, side, quality, { offset: 'fixed', adaptive: false, earlyExit: false, ...march }));
  expect(r.ok).toBe(true);
  const c = { ...r.normalized, march: { ...r.normalized.march, subpixel: 1 } };
  const ref = renderReference(c, null, { primarySteps: c.march.primarySteps, lightSteps: c.march.lightSteps, subpixel: 1 });
  return { err: fluxError(ref.radiance, thickSlabClosedForm(c)), ref, c };
};

describe('thick steps (CPU reference)', () => {
  it.each(['above', 'below'])('reference steps are within 1 %% of the closed form for βt 0.01–10 m⁻¹, camera %s', (side) => {
    for (const b of THICK_BETAS) expect(Math.abs(render(b, side, 'reference').err), `βt ${b}`).toBeLessThan(0.01);
  });

  it('the midpoint source (the old scheme) fails the same comparison from βt 0.1', () => {
    expect(render(0.01, 'above', 'reference', { thickSteps: 'midpoint' }).err).toBeGreaterThan(-0.01);
    expect(render(0.1, 'above', 'reference', { thickSteps: 'midpoint' }).err).toBeLessThan(-0.15);
    expect(render(0.3, 'above', 'reference', { thickSteps: 'midpoint' }).err).toBeLessThan(-0.7);
  });

  it.each(['high', 'default'])('%s step counts are within 1 %% over 0.01–0.3 m⁻¹ with splitting', (q) => {
    for (const b of [0.01, 0.03, 0.1, 0.3]) expect(Math.abs(render(b, 'above', q).err), `βt ${b}`).toBeLessThan(0.01);
  });

  it('a split step costs m density samples and 2 sun marches; substeps stop at maxSubsteps', () => {
    const model = { rho: () => 1, betaS: [1, 1, 1], betaT: 1, sunDir: [0, 0, 1], E: [1, 1, 1], phase: { kind: 'hg', g: 0 },
      primarySteps: 1, lightSteps: 2, segments: () => [[0, 1]], sunExit: () => 1, thick: { split: true, maxStepOpticalDepth: 0.25, maxSubsteps: 3 } };
    // One step of optical depth 1: ⌈1/0.25⌉ = 4 substeps, capped at 3 → 1 + 3 density + 2 × 2 light fetches.
    expect(integrateRay(model, [0, 0, 0], [0, 0, -1], 0, 1).fetches).toBe(1 + 3 + 2 * 2);
    const mid = integrateRay({ ...model, thick: { ...model.thick, split: false } }, [0, 0, 0], [0, 0, -1], 0, 1);
    expect(mid.fetches).toBe(1 + 2);
  });

  it('stays finite where the sun optical depth falls across a step faster than σt grows it', () => {
    // Looking up into a dense slab lit from above: X = σt h + (τB − τA) < 0 in every substep.
    const model = { rho: () => 1, betaS: [10, 10, 10], betaT: 10, sunDir: [0, 0, 1], E: [1, 1, 1], phase: { kind: 'hg', g: 0 },
      primarySteps: 4, lightSteps: 8, segments: () => [[0, 100]], sunExit: (x) => Math.max(100 - x[2], 0), thick: { split: true, maxStepOpticalDepth: 0.1, maxSubsteps: 64 } };
    const r = integrateRay(model, [0, 0, 0], [0, 0, 1], 0, 100);
    expect(Number.isFinite(r.L[0]) && r.L[0] >= 0).toBe(true);
    expect(r.L[0]).toBeLessThan(1e-12);   // the sun is attenuated by τ = 1000 before it reaches the bottom
  });
});

describe('stress matrix closed form (validation/stress-cases.js)', async () => {
  const { STRESS_CASES, stressConfig, stressClosedForm } = await import('../validation/stress-cases.js');
  it('the CPU reference matches the per-ray closed form on every case within 0.5 %', () => {
    for (const k of STRESS_CASES) {
      const r = validateCloudConfig(stressConfig(k));
      expect(r.ok, k.id).toBe(true);
      const c = { ...r.normalized, march: { ...r.normalized.march, subpixel: 1 } };
      const cf = stressClosedForm(c), ref = renderReference(c, null, { primarySteps: c.march.primarySteps, lightSteps: c.march.lightSteps, subpixel: 1 });
      const a = ref.radiance.reduce((s, v) => s + v, 0), b = cf.L.reduce((s, v) => s + v, 0);
      if (b > 1e-20) expect(Math.abs(a / b - 1), k.id).toBeLessThan(0.005); else expect(a, k.id).toBeLessThan(1e-12);
      for (let i = 0; i < cf.T.length; i++) expect(Math.abs(ref.transmittance[i] - cf.T[i]), k.id).toBeLessThan(1e-3);
    }
  });
});
