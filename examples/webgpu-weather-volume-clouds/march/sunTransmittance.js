// Sun optical depth τ☉ from a sample toward the sun, one function for the three routes:
//   marched     — lightSteps samples, at (j + ξ☉)Δ, to where the light ray leaves the medium (ξ☉ = ½:
//                 midpoints; a per-pixel, per-frame offset makes the estimate unbiased over frames);
//   macrocells  — the same samples, but a sample in a cell whose majorant is 0 adds exactly nothing
//                 to τ☉, so its fetch is skipped (lesson 05);
//   shadow map  — short light steps near the sample (where the product is coarsest relative to the
//                 detail), then the shadow product's optical depth from there to maxLightDistance,
//                 marching the rest when the point lies outside every cascade (lesson 06).
// Sun transmittance is e^{−τ☉}; only attenuation by cloud is in it (no atmosphere).
import { float, int, Loop, If, min, max } from 'three/tsl';

/**
 * @param {object} ctx march context (march/marchKernel.js): state, field, sun, count, macro, shadow
 * @returns {(x: Node, exitSun: Node, xiLight?: Node) => Node} τ☉ (dimensionless) for a sample at camera-relative x,
 *   its samples at (j + ξ☉)·Δ (ξ☉ = xiLight, default ½)
 */
export function sunOpticalDepth(ctx) {
  const { state, field, sun, count, macro, shadow } = ctx, u = state.uniforms;
  const marchLight = (x, from, length, xiLight) => {
    const dl = length.div(float(u.lightSteps)), acc = float(0).toVar();
    Loop({ start: int(0), end: u.lightSteps, type: 'int', name: 'jl' }, ({ jl }) => {
      const q = x.add(sun.mul(from.add(float(jl).add(xiLight).mul(dl)))).toVar();
      if (macro) {
        count('probes', 1);
        If(macro.lookup(q, sun).majorant.greaterThan(0), () => { acc.addAssign(field.sample(q)); count('fetches', 1); });
      } else acc.addAssign(field.sample(q));
    });
    if (!macro) count('fetches', u.lightSteps);
    return acc.mul(dl).mul(u.betaT);
  };
  if (!shadow) {
    return (x, exitSun, xiLight = float(0.5)) => {
      const tau = float(0).toVar();
      If(exitSun.greaterThan(0), () => { tau.assign(marchLight(x, float(0), exitSun, xiLight)); });
      return tau;
    };
  }
  const { shortSteps, shortDistance } = shadow.settings;
  return (x, exitSun, xiLight = float(0.5)) => {
    const tau = float(0).toVar();
    const near = min(float(shortDistance), max(exitSun, 0)).toVar();
    if (shortSteps > 0) {
      const dl = near.div(shortSteps);
      Loop({ start: int(0), end: int(shortSteps), type: 'int', name: 'js' }, ({ js }) => {
        tau.addAssign(float(field.sample(x.add(sun.mul(float(js).add(xiLight).mul(dl))))).mul(dl).mul(u.betaT));
      });
      count('fetches', shortSteps);
    }
    const rest = exitSun.sub(near);
    If(exitSun.greaterThan(0).and(rest.greaterThan(0)), () => {
      // The product holds τ from the top of the medium down each sun column, so the capped path
      // [near, exitSun] (exitSun ≤ maxLightDistance) is the difference of two lookups on the same
      // column; uncapped, the second lies at the top, where τ = 0. Map-lit and marched sun integrate
      // the same path.
      const tauMap = shadow.opticalDepthNode(x.add(sun.mul(near))).toVar();
      const tauEnd = shadow.opticalDepthNode(x.add(sun.mul(exitSun)));
      count('probes', 2);
      If(tauMap.greaterThanEqual(0), () => { tau.addAssign(max(tauMap.sub(max(tauEnd, 0)), 0)); })
        .Else(() => { tau.addAssign(marchLight(x, near, rest, xiLight)); });   // outside every cascade: march the rest
    });
    return tau;
  };
}
