// The energy bound of the lighting approximations (medium/energy.js): the quadrature against closed
// forms, the shipped fitted constants inside the bound for every phase over a grid finer than the
// validator's, and a wrong variant (classic octaves) outside it.
import { describe, it, expect } from 'vitest';
import { readFileSync } from 'node:fs';
import { sunFluxRatio, worstSunFluxRatio, skyFluxRatio, ENERGY_GRID } from '../examples/webgpu-weather-volume-clouds/medium/energy.js';
import { MULTIPLE_SCATTERING_FIT, SKY_LIGHT_FIT } from '../examples/webgpu-weather-volume-clouds/config/presets.js';

const ISO = { kind: 'hg', g: 0 };
const octavesOf = (f) => Array.from({ length: f.octaves }, (_, i) => [f.a ** i, f.b ** i, f.c ** i]);
const SHIPPED = octavesOf(MULTIPLE_SCATTERING_FIT), KAPPA = MULTIPLE_SCATTERING_FIT.escapeWeighted ? MULTIPLE_SCATTERING_FIT.kappa : Infinity;
const PHASES = [-0.9, -0.5, -0.2, 0, 0.2, 0.4, 0.6, 0.8, 0.9, 0.99].map((g) => ({ kind: 'hg', g }))
  .concat([{ kind: 'dualLobe', g1: 0.8, g2: -0.3, w1: 0.7, w2: 0.3 }, { kind: 'cornetteShanks', g: 0.8 }]);

describe('slab flux quadrature', () => {
  it('optically thin: all single-scattered light leaves, F_out/F_in → τ/μ☉', () => {
    for (const muSun of [0.2, 0.5, 1]) {
      const tau = 1e-4, r = sunFluxRatio({ tau, muSun, phase: ISO, octaves: [[1, 1, 1]] });
      expect(Math.abs(r / (tau / muSun) - 1)).toBeLessThan(2e-3);
    }
  });
  it('semi-infinite, isotropic single scattering: ½[1 − μ☉ ln((1 + μ☉)/μ☉)]', () => {
    for (const muSun of [0.005, 0.02, 0.1, 0.25, 0.5, 1]) {
      const exact = 0.5 * (1 - muSun * Math.log((1 + muSun) / muSun));
      const r = sunFluxRatio({ tau: 1000, muSun, phase: ISO, octaves: [[1, 1, 1]] });
      expect(Math.abs(r - exact)).toBeLessThan(2e-3 * exact);
    }
  });
  it('escape weighting with κ → 0 leaves only the first octave', () => {
    const oct = [[1, 1, 1], [0.5, 0.8, 0.8]];
    const r = sunFluxRatio({ tau: 5, muSun: 0.5, phase: ISO, octaves: oct, kappa: 1e-9 });
    expect(r).toBeCloseTo(sunFluxRatio({ tau: 5, muSun: 0.5, phase: ISO, octaves: [[1, 1, 1]] }), 6);
  });
});

describe('the shipped approximations conserve energy (albedo 1, every phase)', () => {
  // Finer than the validator's grid, so a peak between its nodes would show.
  const TAU = [0.1, 0.2, 0.5, 1, 1.5, 2, 2.5, 3, 4, 5, 7, 10, 20, 50, 100, 1000], MU = [0.002, 0.007, 0.015, 0.03, 0.05, 0.075, 0.1, 0.15, 0.2, 0.35, 0.5, 0.75, 1];
  it('sun octaves: F_out/F_in ≤ 1 on the validator grid for every phase', () => {
    for (const phase of PHASES) expect(worstSunFluxRatio(phase, SHIPPED, KAPPA).ratio, JSON.stringify(phase)).toBeLessThanOrEqual(1);
  });
  it('sun octaves: ≤ 1 on a finer grid for the worst phases', () => {
    let worst = 0;
    for (const phase of [{ kind: 'hg', g: -0.5 }, ISO]) for (const tau of TAU) for (const muSun of MU) worst = Math.max(worst, sunFluxRatio({ tau, muSun, phase, octaves: SHIPPED, kappa: KAPPA }));
    console.log(`[energy] shipped octaves: worst F_out/F_in ${worst.toFixed(4)} (finer grid, isotropic and g = −0.5)`);
    expect(worst).toBeLessThanOrEqual(1);
  });
  it('wrong variant: classic octaves (3; a 0.5, b 0.6, c 0.5) break the bound', () => {
    const r = worstSunFluxRatio({ kind: 'dualLobe', g1: 0.8, g2: -0.3, w1: 0.7, w2: 0.3 }, octavesOf({ octaves: 3, a: 0.5, b: 0.6, c: 0.5 }));
    expect(r.ratio).toBeGreaterThan(1.2);
  });
  it('sky term: F_out/F_in ≤ 1 for the fitted k and any γḡ', () => {
    for (const gEff of [-0.99, -0.5, 0, 0.5, 0.99].map((g) => g * SKY_LIGHT_FIT.anisotropy)) for (const tau of ENERGY_GRID.tau) {
      expect(skyFluxRatio({ tau, gEff, diffusion: SKY_LIGHT_FIT.diffusion })).toBeLessThanOrEqual(1);
    }
  });
});

describe('the shipped constants are the fit', () => {
  const fit = JSON.parse(readFileSync(new URL('../validation/evidence/ms-fit.json', import.meta.url), 'utf8'));
  it('MULTIPLE_SCATTERING_FIT = validation/evidence/ms-fit.json octaves', () => {
    const o = fit.octaves;
    expect({ octaves: MULTIPLE_SCATTERING_FIT.octaves, a: MULTIPLE_SCATTERING_FIT.a, b: MULTIPLE_SCATTERING_FIT.b, c: MULTIPLE_SCATTERING_FIT.c, kappa: KAPPA })
      .toEqual({ octaves: o.octaves, a: o.a, b: o.b, c: o.c, kappa: Number(o.kappa) });
    expect(o.energy).toBeLessThanOrEqual(1);
  });
  it('SKY_LIGHT_FIT = the fitted sky term (diffusion form)', () => {
    expect(fit.sky.form).toBe('diffusion');
    expect({ diffusion: SKY_LIGHT_FIT.diffusion, anisotropy: SKY_LIGHT_FIT.anisotropy }).toEqual({ diffusion: fit.sky.diffusion, anisotropy: fit.sky.anisotropy });
  });
});
