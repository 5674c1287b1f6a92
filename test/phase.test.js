// Phase functions are normalized: 2π ∫₋₁¹ p(μ) dμ = 1 (numerically, composite Simpson on a fine grid).
import { describe, it, expect } from 'vitest';
import { phaseHG, phaseDualLobe, phaseCornetteShanks, evaluatePhase } from '../examples/webgpu-weather-volume-clouds/medium/phase.js';

function integrateSphere(p, n = 400000) {
  // Simpson in μ, with nodes packed toward μ = ±1 (where strong lobes peak) by μ = sin(πs/2), s ∈ [−1, 1].
  const h = 2 / n; let sum = 0;
  for (let i = 0; i <= n; i++) {
    const s = -1 + i * h, mu = Math.sin((Math.PI * s) / 2), jac = (Math.PI / 2) * Math.cos((Math.PI * s) / 2);
    sum += (i === 0 || i === n ? 1 : i % 2 ? 4 : 2) * p(mu) * jac;
  }
  return 2 * Math.PI * (h / 3) * sum;
}

describe('phase normalization', () => {
  it.each([-0.99, -0.9, -0.5, 0, 0.3, 0.5, 0.8, 0.9, 0.95, 0.99])('HG g = %f integrates to 1', (g) => {
    expect(Math.abs(integrateSphere((mu) => phaseHG(mu, g)) - 1)).toBeLessThan(1e-6);
  });
  it('dual lobe with weights summing to one integrates to 1', () => {
    expect(Math.abs(integrateSphere((mu) => phaseDualLobe(mu, 0.85, -0.4, 0.7, 0.3)) - 1)).toBeLessThan(1e-6);
  });
  it.each([-0.9, -0.5, 0, 0.5, 0.8, 0.95, 0.99])('Cornette–Shanks g = %f integrates to 1 (as evaluatePhase gives it)', (g) => {
    expect(Math.abs(integrateSphere((mu) => evaluatePhase({ kind: 'cornetteShanks', g }, mu)) - 1)).toBeLessThan(1e-6);
  });
  it('the quadrature sees a missing normalization: Cornette–Shanks without its 3/(2(2 + g²)) factor is off by far more than 1e-6', () => {
    const g = 0.8, unnormalized = (mu) => phaseCornetteShanks(mu, g) * (2 * (2 + g * g)) / 3;
    expect(Math.abs(integrateSphere(unnormalized) - 1)).toBeGreaterThan(0.1);
  });
  it('isotropic is 1/(4π) and HG peaks forward for g > 0', () => {
    expect(evaluatePhase({ kind: 'hg', g: 0 }, 0.3)).toBeCloseTo(1 / (4 * Math.PI), 14);
    expect(phaseHG(1, 0.8)).toBeGreaterThan(phaseHG(-1, 0.8));
  });
});
