// One step of the primary march (lesson 01): energy-conserving Beer–Lambert integration of single
// scattering, exact when σt and the source are constant over the step:
//   L += T · (j/σt) · (1 − e^{−σt h})     (→ j h as σt → 0),      T *= e^{−σt h}
// with σs = ρβs, σt = ρβt (m⁻¹), j = σs · E · Σ_i b^i p_i(cosθ) e^{−a^i τ☉} P^i (one octave: single
// scattering, collimated sun of irradiance E; P the escape weight, 1 for classic octaves), times the powder factor when enabled, plus σs times
// the sky and ground light (march/skyLight.js). The octaves, powder and sky light are declared
// approximations (medium/shell.js, medium/skyLight.js); reference quality refuses them.
import { float, exp, select, If, length } from 'three/tsl';
import { sunExitNode } from './segments.js';
import { sunOpticalDepth } from './sunTransmittance.js';
import { phaseDualLobeNode, phaseCornetteShanksNode } from '../medium/phaseNode.js';
import { skyInScatter } from './skyLight.js';
import { columnDepths } from './column.js';

/** (1 − e^{−x})/x, by series below 1e-3 where float32 1 − e^{−x} loses its digits. */
export const oneMinusExpOverX = (x) =>
  select(x.lessThan(1e-3), float(1).sub(x.mul(0.5)).add(x.mul(x).div(6)), float(1).sub(exp(x.negate())).div(x));

/** Per-octave phase values p_i(cosθ) with asymmetry scaled by c^i (one octave: the declared phase). */
export function octavePhases(ctx, cosTheta) {
  const u = ctx.state.uniforms;
  return ctx.octaves.map(([, , c]) => (ctx.cornette
    ? phaseCornetteShanksNode(cosTheta, u.g1.mul(c))
    : phaseDualLobeNode(cosTheta, u.g1.mul(c), u.g2.mul(c), u.w1, u.w2)).toVar());
}

/**
 * @param {object} ctx march context
 * @param {{ L: Node, T: Node, phases: Node[], dir: Node }} ray accumulators of this ray, its phase values and direction
 * @returns {(x: Node, h: Node) => Node} take a step of length h at camera-relative x; returns ρ(x)
 */
export function scatteringStep(ctx, ray) {
  const { state, field, sun, count, octaves, powder } = ctx, u = state.uniforms;
  const opticalDepthToSun = sunOpticalDepth(ctx), sky = skyInScatter(ctx);   // sky: null unless lighting.skyLight is compiled
  const column = columnDepths(ctx), kappa = ctx.escapeKappa;                   // column: null unless sky light or escape weighting is
  // #region lesson-01-step
  return (x, h) => {
    const rho = float(field.sample(x)).toVar();
    count('fetches', 1);
    If(rho.greaterThan(0), () => {
      const exitSun = sunExitNode(ctx.density, state, x, sun, ctx.lightCap).toVar();
      const tauSun = opticalDepthToSun(x, exitSun);
      const col = column ? column(x) : null;
      // Escape weighting (medium/shell.js escapeProbability): octave i ×P^i, P = (1 − e^{−κτ↑})(1 − e^{−κτ↓}).
      const P = kappa === Infinity ? null : float(1).sub(exp(col.tauUp.mul(-kappa))).mul(float(1).sub(exp(col.tauDown.mul(-kappa)))).toVar();
      let source = float(0), Pi = null;
      octaves.forEach(([a, b], i) => {
        const term = ray.phases[i].mul(b).mul(exp(tauSun.mul(-a)));
        source = source.add(Pi ? term.mul(Pi) : term);
        if (P) Pi = Pi ? Pi.mul(P) : P;
      });
      if (powder) source = source.mul(float(1).sub(exp(tauSun.mul(-2))).mul(powder).add(1 - powder));
      source = select(exitSun.lessThan(0), float(0), source);          // the planet blocks the sun
      const sigmaT = rho.mul(u.betaT);
      const weight = ray.T.mul(h).mul(oneMinusExpOverX(sigmaT.mul(h)));   // T (1 − e^{−σt h})/σt
      const lit = sky ? u.irradiance.mul(source).add(sky(col, ray.dir)) : u.irradiance.mul(source);   // sun (per unit σs) + sky and ground
      ray.L.addAssign(u.betaS.mul(lit).mul(rho.mul(weight)));
      if (ray.depth) {
        // Representative depth (lesson 08): moments of distance weighted by this step's opacity T(1 − e^{−σt h}).
        const w = ray.T.mul(float(1).sub(exp(sigmaT.mul(h).negate()))), t = length(x);
        ray.depth.w.addAssign(w); ray.depth.wt.addAssign(w.mul(t)); ray.depth.wt2.addAssign(w.mul(t).mul(t));
      }
      ray.T.mulAssign(exp(sigmaT.mul(h).negate()));
    });
    return rho;
  };
  // #endregion
}
