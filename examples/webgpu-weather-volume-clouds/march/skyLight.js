// The sky-light term in TSL (a declared approximation; medium/skyLight.js states the model and the
// CPU reference mirrors it): at camera-relative x on a ray along d, per unit σs,
//   L_sky · H(μ) · 1/(1 + k τ↑) + L_gnd · (1 − H(μ)) · 1/(1 + k τ↓),   μ = −d·up,  H = clamp(½ − ¾ γḡ μ, 0, 1)
// with τ↑ / τ↓ from the shared column (march/column.js). Compiled only with lighting.skyLight.enabled;
// a black sky skips it at run time.
import { float, vec3, If, clamp, dot } from 'three/tsl';

/**
 * @param {object} ctx march context: state, sky (non-null when compiled)
 * @returns {((col: { up, tauUp, tauDown }, d: Node) => Node) | null} the sky in-scatter (vec3, W m⁻² sr⁻¹ per unit σs), or null when not compiled
 */
// #region lesson-07-sky
export function skyInScatter(ctx) {
  if (!ctx.sky) return null;
  const u = ctx.state.uniforms;
  return (col, d) => {
    const out = vec3(0).toVar();
    If(u.skyOn.greaterThan(0), () => {
      const H = clamp(float(0.5).sub(u.skyG.mul(0.75).mul(dot(d, col.up).negate())), 0, 1).toVar();
      const tUp = float(1).div(float(1).add(u.skyDiffusion.mul(col.tauUp)));
      const tDown = float(1).div(float(1).add(u.skyDiffusion.mul(col.tauDown)));
      out.assign(u.skyRadiance.mul(H.mul(tUp)).add(u.groundRadiance.mul(float(1).sub(H).mul(tDown))));
    });
    return out;
  };
}
// #endregion
