// TSL phase functions (sr⁻¹), mirroring medium/phase.js. See that file for conventions.
import { Fn, float } from 'three/tsl';

const INV_4PI = 1 / (4 * Math.PI);

/** Henyey–Greenstein phase p(cosθ; g) as a TSL node. */
// #region lesson-02-phase
export const phaseHGNode = /*@__PURE__*/ Fn(([cosTheta, g]) => {
  const g2 = g.mul(g);
  const denom = float(1).add(g2).sub(g.mul(cosTheta).mul(2));
  return float(INV_4PI).mul(float(1).sub(g2)).div(denom.mul(denom.sqrt()));
});

/** Two-lobe HG mix w1·HG(g1) + w2·HG(g2) (HG alone is w1 = 1, w2 = 0). */
export const phaseDualLobeNode = /*@__PURE__*/ Fn(([cosTheta, g1, g2, w1, w2]) =>
  w1.mul(phaseHGNode(cosTheta, g1)).add(w2.mul(phaseHGNode(cosTheta, g2))));
// #endregion

/** Cornette–Shanks (1992): HG with a Rayleigh-like (1 + μ²) factor, renormalized. */
export const phaseCornetteShanksNode = /*@__PURE__*/ Fn(([cosTheta, g]) => {
  const g2 = g.mul(g);
  const denom = float(1).add(g2).sub(g.mul(cosTheta).mul(2));
  return float(3 / (8 * Math.PI)).mul(float(1).sub(g2)).mul(float(1).add(cosTheta.mul(cosTheta)))
    .div(float(2).add(g2).mul(denom.mul(denom.sqrt())));
});
