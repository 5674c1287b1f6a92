// The vertical column through a sample, in TSL: optical depths τ↑ / τ↓ straight up / down to the
// medium's bounds (the weather bands, or the box for grids), `steps` midpoint samples each. Shared by
// the sky-light term (march/skyLight.js) and the escape-weighted octaves (march/scatteringStep.js);
// the CPU reference mirrors it (validation/reference/integrator.js columnDepths). Compiled only when
// one of them is.
import { float, vec3, int, Loop, If, max, normalize } from 'three/tsl';
import { altitudeNode } from '../medium/shellNode.js';
import { axisNames } from '../majorant/axes.js';

/** Up vector and distances to the top and bottom of the medium through camera-relative x. */
function columnGeometry(density, state) {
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
 * @param {object} ctx march context: state, field, density, count, column ({ steps, always })
 * @returns {((x: Node) => { up: Node, tauUp: Node, tauDown: Node }) | null} null when not compiled.
 *   With `always` false (sky light only) the column is marched only while the sky sends light.
 */
// #region lesson-07-column
export function columnDepths(ctx) {
  if (!ctx.column) return null;
  const { state, field, count, macro } = ctx, u = state.uniforms, { steps, always } = ctx.column, geometry = columnGeometry(ctx.density, state);
  // With macrocells, samples in cells whose majorant is zero are skipped (ρ = 0 there: exact), as the sun march does.
  const opticalDepth = (x, up, len, sign, out) => {
    const name = sign > 0 ? 'columnUp' : 'columnDown', dl = len.div(steps);
    Loop({ start: int(0), end: int(steps), type: 'int', name }, ({ [name]: j }) => {
      const q = x.add(up.mul(float(j).add(0.5).mul(dl).mul(sign))).toVar();
      if (macro) {
        count('probes', 1);
        If(macro.lookup(q, up.mul(sign)).majorant.greaterThan(0), () => { out.addAssign(field.sample(q)); count('fetches', 1); });
      } else out.addAssign(field.sample(q));
    });
    out.mulAssign(dl.mul(u.betaT));
  };
  return (x) => {
    const c = geometry(x), up = c.up.toVar(), tauUp = float(0).toVar(), tauDown = float(0).toVar();
    const march = () => { opticalDepth(x, up, c.lUp, 1, tauUp); opticalDepth(x, up, c.lDown, -1, tauDown); };
    if (always) march(); else If(u.skyOn.greaterThan(0), march);
    if (!macro) count('fetches', 2 * steps);
    return { up, tauUp, tauDown };
  };
}
// #endregion
