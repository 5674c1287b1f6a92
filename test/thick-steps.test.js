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

  it('a split step costs m + 2 density samples (its sample, its centre, m substeps) and m sun marches; m + 1 and 2 at the ends for the sample-decided variants', () => {
    const model = { rho: () => 1, betaS: [1, 1, 1], betaT: 1, sunDir: [0, 0, 1], E: [1, 1, 1], phase: { kind: 'hg', g: 0 },
      primarySteps: 1, lightSteps: 2, segments: () => [[0, 1]], sunExit: () => 1, thick: { split: true, maxStepOpticalDepth: 0.25, maxSubsteps: 3 } };
    // One step of optical depth 1: ⌈1/0.25⌉ = 4 substeps, capped at 3 → 1 + 3 density + 3 × 2 light fetches (decided at the sample),
    // one density fetch more where the step's centre decides ("split").
    expect(integrateRay({ ...model, thick: { ...model.thick, atCentre: true } }, [0, 0, 0], [0, 0, -1], 0, 1, 0.3).fetches).toBe(2 + 3 + 3 * 2);
    // At ξ = ½ (a fixed offset) the sample is the centre: no decision fetch, as on the GPU.
    expect(integrateRay({ ...model, thick: { ...model.thick, atCentre: true } }, [0, 0, 0], [0, 0, -1], 0, 1, 0.5).fetches).toBe(1 + 3 + 3 * 2);
    expect(integrateRay(model, [0, 0, 0], [0, 0, -1], 0, 1).fetches).toBe(1 + 3 + 3 * 2);
    expect(integrateRay({ ...model, thick: { ...model.thick, sunAtEnds: true } }, [0, 0, 0], [0, 0, -1], 0, 1).fetches).toBe(1 + 3 + 2 * 2);
    const mid = integrateRay({ ...model, thick: { ...model.thick, split: false } }, [0, 0, 0], [0, 0, -1], 0, 1);
    expect(mid.fetches).toBe(1 + 2);
  });

  it('marching the sun at every substep is exact for any first-sample offset where τ☉ is linear (the slab, camera above and below)', () => {
    for (const side of ['above', 'below']) for (const b of [0.1, 0.3, 3]) for (const xi of [0.02, 0.3, 0.97]) {
      const r = validateCloudConfig(thickSlabConfig(b, side, 'reference', { offset: 'fixed', adaptive: false, earlyExit: false }));
      const c = { ...r.normalized, march: { ...r.normalized.march, subpixel: 1 } };
      const ref = renderReference(c, null, { primarySteps: c.march.primarySteps, lightSteps: c.march.lightSteps, subpixel: 1, firstSampleOffset: () => xi });
      expect(Math.abs(fluxError(ref.radiance, thickSlabClosedForm(c))), `βt ${b}, ${side}, ξ ${xi}`).toBeLessThan(0.01);
    }
  });

  // τ☉ curved along the ray (a sun path whose length grows with depth): one chord between the step's fixed
  // ends ("splitEnds") misses the same amount every frame, so the average over offsets keeps it (lesson 04,
  // "The split step under jitter"); τ☉ marched at each substep's own sample leaves a fraction of it.
  const curved = (sunAtEnds, N) => ({ rho: () => 1, betaS: [2, 2, 2], betaT: 2, sunDir: [1, 0, 0], E: [1, 1, 1], phase: { kind: 'hg', g: 0 },
    primarySteps: N, lightSteps: 4, segments: () => [[0, 1]], sunExit: (x) => 1 + x[2] * x[2],
    thick: { split: true, sunAtEnds, maxStepOpticalDepth: 0.25, maxSubsteps: 8 } });
  const jitterAverage = (model, K = 64) => {
    let s = 0;
    for (let i = 0; i < K; i++) s += integrateRay(model, [0, 0, 0], [0, 0, -1], 0, 1, (i + 0.5) / K).L[0];
    return s / K;
  };
  it('under jitter the sun marched per substep keeps under a third of the fixed-ends chord\'s error', () => {
    const converged = integrateRay(curved(false, 4096), [0, 0, 0], [0, 0, -1], 0, 1).L[0];
    for (const N of [1, 2, 4]) {
      const perSubstep = jitterAverage(curved(false, N)) / converged - 1, ends = jitterAverage(curved(true, N)) / converged - 1;
      expect(Math.abs(ends), `N ${N}: the wrong variant must keep its chord error`).toBeGreaterThan(0.015);
      expect(Math.abs(perSubstep), `N ${N}`).toBeLessThan(Math.abs(ends) / 3);
    }
  });

  it('the per-substep line is clamped at τ☉ ≥ 0 where it extrapolates below zero', () => {
    // Sun path shrinking fast towards the top: the first substep's one-sided slope runs negative before its sample.
    const model = { ...curved(false, 1), sunExit: (x) => Math.max(0.02 + 8 * x[2] * x[2], 0), thick: { split: true, maxStepOpticalDepth: 1, maxSubsteps: 2 } };
    for (const xi of [0.9, 0.99]) {
      const r = integrateRay(model, [0, 0, 0], [0, 0, -1], 0, 1, xi);
      // Bound: no sun attenuation at all, T·σs·E·p over the step = (1 − e^{−2})/(4π).
      expect(r.L[0]).toBeGreaterThan(0);
      expect(r.L[0]).toBeLessThanOrEqual((1 - Math.exp(-2)) / (4 * Math.PI) * (1 + 1e-12));
    }
  });

  it('a substep beside the planet\'s shadow takes its slope from its lit side (exact where τ☉ is constant)', () => {
    // One step down through a unit-density slab lit sideways (τ☉ = 2 wherever lit); the planet blocks the
    // sun below z = −0.5, a substep boundary of the 8 substeps. Closed form: σs·p·e^{−2}·∫₀^½ e^{−2s} ds.
    const model = (blockedNeighbours) => ({ rho: () => 1, betaS: [2, 2, 2], betaT: 2, sunDir: [1, 0, 0], E: [1, 1, 1], phase: { kind: 'hg', g: 0 },
      primarySteps: 1, lightSteps: 4, segments: () => [[0, 1]], sunExit: (x) => (x[2] > -0.5 ? 1 : -1),
      thick: { split: true, maxStepOpticalDepth: 0.25, maxSubsteps: 8, blockedNeighbours } });
    const exact = Math.exp(-2) * (1 - Math.exp(-1)) / (4 * Math.PI);
    for (const xi of [0.1, 0.5, 0.9]) {
      const L = integrateRay(model(undefined), [0, 0, 0], [0, 0, -1], 0, 1, xi).L[0];
      expect(Math.abs(L / exact - 1), `ξ ${xi}`).toBeLessThan(1e-12);
      // The wrong variant ('zero'): the blocked sample's τ☉ = 0 enters the lit neighbour's slope (+8.6 %, +0.35 %, −5.2 % at these ξ).
      const wrong = integrateRay(model('zero'), [0, 0, 0], [0, 0, -1], 0, 1, xi).L[0];
      expect(Math.abs(wrong / exact - 1), `ξ ${xi}, 'zero'`).toBeGreaterThan(1e-3);
      // The other side: up from the shadow into the light (the lit substep's previous neighbour is the blocked one).
      const up = integrateRay(model(undefined), [0, 0, -1], [0, 0, 1], 0, 1, xi).L[0];
      const exactUp = Math.exp(-2) * Math.exp(-1) * (1 - Math.exp(-1)) / (4 * Math.PI);
      expect(Math.abs(up / exactUp - 1), `ξ ${xi}, upward`).toBeLessThan(1e-12);
      expect(Math.abs(integrateRay(model('zero'), [0, 0, -1], [0, 0, 1], 0, 1, xi).L[0] / exactUp - 1), `ξ ${xi}, upward, 'zero'`).toBeGreaterThan(1e-3);
    }
  });

  // A step that straddles a cloud's edge (ρ = 1 between z = −0.05 and −0.37, 0.02 elsewhere; sun from above).
  // Decided at the jittered sample, the dense offsets go to the split, which integrates the whole step, and
  // the thin estimate sees only the sparse ones: the average over offsets runs low (lesson 04, "Which steps split").
  const edge = (atCentre, N) => ({ rho: (x) => (x[2] < -0.05 && x[2] > -0.37 ? 1 : 0.02), betaS: [2, 2, 2], betaT: 2, sunDir: [0.6, 0, 0.8], E: [1, 1, 1],
    phase: { kind: 'hg', g: 0 }, primarySteps: N, lightSteps: 4, segments: () => [[0, 1]], sunExit: (x) => -x[2] / 0.8,
    thick: { split: true, atCentre, maxStepOpticalDepth: 0.1, maxSubsteps: 8 } });
  it('a split decided at the step\'s centre keeps the jittered average at a cloud\'s edge; decided at the sample it runs low', () => {
    const converged = integrateRay(edge(true, 8192), [0, 0, 0], [0, 0, -1], 0, 1).L[0];
    for (const N of [4, 8]) {
      const centre = jitterAverage(edge(true, N), 512) / converged - 1, sample = jitterAverage(edge(false, N), 512) / converged - 1;
      // Measured: 4 steps −2.5 % against −22 %; 8 steps −0.21 % against −9.2 %.
      expect(Math.abs(centre), `N ${N}`).toBeLessThan(N === 4 ? 0.03 : 0.005);
      expect(sample, `N ${N}, decided at the sample`).toBeLessThan(-0.05);
    }
  });

  // What the centre leaves (a step whose centre is thin but part of it dense keeps the one-sample estimate,
  // whose 1 − e^{−σt h} saturates at the dense sample): a sharp edge of ρ = 1 over nothing, βt 8 m⁻¹, 16 steps.
  // Measured: −3.29 % decided at the centre, −10.6 % at the sample (lesson 04, "Which steps split").
  it('at a sharp dense edge the centre decision keeps the one-sample estimate\'s saturation, well under the sample decision\'s bias', () => {
    const sharp = (atCentre, N) => ({ ...edge(atCentre, N), rho: (x) => (x[2] < -0.3 && x[2] > -0.75 ? 1 : 0), betaS: [8, 8, 8], betaT: 8 });
    const converged = integrateRay(sharp(true, 8192), [0, 0, 0], [0, 0, -1], 0, 1).L[0];
    const centre = jitterAverage(sharp(true, 16), 512) / converged - 1, sample = jitterAverage(sharp(false, 16), 512) / converged - 1;
    expect(centre).toBeLessThan(0);
    expect(Math.abs(centre)).toBeLessThan(Math.abs(sample) / 2);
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
