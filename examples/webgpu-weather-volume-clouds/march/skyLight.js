// The sky-light term in TSL (a declared approximation; medium/skyLight.js states the model and the
// CPU reference mirrors it): at camera-relative x on a ray along d, per unit σs,
//   L_sky · H(μ) · 1/(1 + k τ↑) + L_gnd · (1 − H(μ)) · 1/(1 + k τ↓),   μ = −d·up,  H = clamp(½ − ¾ γḡ μ, 0, 1)
// τ↑ / τ↓: `steps` midpoint samples straight up / down to the medium's bounds (the weather bands, or
// the box for grids). Compiled only with lighting.skyLight.enabled; a black sky skips it at run time.
import { float, vec3, int, Loop, If, clamp, max, dot, normalize } from 'three/tsl';
import { altitudeNode } from '../medium/shellNode.js';
import { axisNames } from '../majorant/axes.js';

/** Up vector and distances to the top and bottom of the medium through camera-relative x. */
function column(density, state) {
  const g = state.geometry;
  if (density.kind !== 'weather') {
    return (x) => ({ up: vec3(0, 0, 1), lUp: max(g.boxMax.z.sub(x.z), 0), lDown: max(x.z.sub(g.boxMin.z), 0) });
  }
  const top = density.bands[density.bands.length - 1][1], bottom = density.bands[0][0], alt = altitudeNode(density.shell, g);
  const upOf = density.shell.kind === 'sphere' ? (x) => normalize(g.centreToCamera.add(x))
    : (() => { const a = axisNames(density.shell).up, v = vec3(a === 'x' ? 1 : 0, a === 'y' ? 1 : 0, a === 'z' ? 1 : 0); return () => v; })();
  return (x) => { const h = alt(x).toVar(); return { up: upOf(x), lUp: max(float(top).sub(h), 0), lDown: max(h.sub(bottom), 0) }; };
}

/**
 * @param {object} ctx march context: state, field, density, count, sky ({ steps })
 * @returns {((x: Node, d: Node) => Node) | null} the sky in-scatter (vec3, W m⁻² sr⁻¹ per unit σs), or null when not compiled
 */
export function skyInScatter(ctx) {
  if (!ctx.sky) return null;
  const { state, field, count } = ctx, u = state.uniforms, steps = ctx.sky.steps, col = column(ctx.density, state);
  const opticalDepth = (x, up, len, sign) => {
    const dl = len.div(steps), s = float(0).toVar();
    Loop({ start: int(0), end: int(steps), type: 'int', name: `sky${sign > 0 ? 'Up' : 'Down'}` }, ({ [`sky${sign > 0 ? 'Up' : 'Down'}`]: j }) => {
      s.addAssign(field.sample(x.add(up.mul(float(j).add(0.5).mul(dl).mul(sign)))));
    });
    count('fetches', steps);
    return s.mul(dl).mul(u.betaT);
  };
  return (x, d) => {
    const out = vec3(0).toVar();
    If(u.skyOn.greaterThan(0), () => {
      const c = col(x), up = c.up.toVar();
      const H = clamp(float(0.5).sub(u.skyG.mul(0.75).mul(dot(d, up).negate())), 0, 1).toVar();
      const tUp = float(1).div(float(1).add(u.skyDiffusion.mul(opticalDepth(x, up, c.lUp, 1))));
      const tDown = float(1).div(float(1).add(u.skyDiffusion.mul(opticalDepth(x, up, c.lDown, -1))));
      out.assign(u.skyRadiance.mul(H.mul(tUp)).add(u.groundRadiance.mul(float(1).sub(H).mul(tDown))));
    });
    return out;
  };
}
