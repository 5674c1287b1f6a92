// The vertical column through a sample, in TSL: optical depths τ↑ / τ↓ straight up / down to the
// medium's bounds, `steps` samples at (j + ξ☉)Δ (ξ☉ = ½: midpoints) in each stretch of the medium it crosses (each weather band,
// or the box for grids). Shared by
// the sky-light term (march/skyLight.js) and the escape-weighted octaves (march/scatteringStep.js);
// the CPU reference mirrors it (validation/reference/integrator.js columnDepths). Compiled only when
// one of them is.
import { float, vec3, int, Loop, If, max, normalize } from 'three/tsl';
import { altitudeNode } from '../medium/shellNode.js';
import { axisNames } from '../majorant/axes.js';

/**
 * Up vector and the stretches of the vertical through camera-relative x that lie in the medium: one
 * per merged altitude band for a weather density (the air between layers holds no cloud, so no column
 * sample is spent there), the box's extent for grids. Each stretch is { from, len } in metres along ±up.
 */
function columnGeometry(density, state) {
  const g = state.geometry;
  if (density.kind !== 'weather') {
    return (x) => ({ up: vec3(0, 0, 1), upward: [{ from: float(0), len: max(g.boxMax.z.sub(x.z), 0) }], downward: [{ from: float(0), len: max(x.z.sub(g.boxMin.z), 0) }] });
  }
  const alt = altitudeNode(density.shell, g);
  const upOf = density.shell.kind === 'sphere' ? (x) => normalize(g.centreToCamera.add(x))
    : (() => { const a = axisNames(density.shell).up, v = vec3(a === 'x' ? 1 : 0, a === 'y' ? 1 : 0, a === 'z' ? 1 : 0); return () => v; })();
  // Along the local vertical the altitude grows one metre per metre (radial for a sphere), so a band
  // [b0, b1] is the stretch [b0 − h, b1 − h] above x and [h − b1, h − b0] below it.
  return (x) => {
    const h = alt(x).toVar();
    const upward = density.bands.map(([b0, b1]) => { const from = max(float(b0).sub(h), 0).toVar(); return { from, len: max(float(b1).sub(h).sub(from), 0) }; });
    const downward = density.bands.map(([b0, b1]) => { const from = max(h.sub(b1), 0).toVar(); return { from, len: max(h.sub(b0).sub(from), 0) }; });
    return { up: upOf(x), upward, downward };
  };
}

/**
 * @param {object} ctx march context: state, field, density, count, column ({ steps, always })
 * @returns {((x: Node, xiLight?: Node) => { up: Node, tauUp: Node, tauDown: Node }) | null} null when not compiled;
 *   xiLight: the samples' offset ξ☉ in each interval (default ½).
 *   With `always` false (sky light only) the column is marched only while the sky sends light.
 */
// #region lesson-07-column
export function columnDepths(ctx) {
  if (!ctx.column) return null;
  const { state, field, count, macro } = ctx, u = state.uniforms, { steps, always } = ctx.column, geometry = columnGeometry(ctx.density, state);
  // With macrocells, samples in cells whose majorant is zero are skipped (ρ = 0 there: exact), as the sun march does.
  const opticalDepth = (x, up, stretch, sign, out, name, xiLight) => {
    const dl = stretch.len.div(steps), tau = float(0).toVar();
    If(stretch.len.greaterThan(0), () => {
      Loop({ start: int(0), end: int(steps), type: 'int', name }, ({ [name]: j }) => {
        const q = x.add(up.mul(stretch.from.add(float(j).add(xiLight).mul(dl)).mul(sign))).toVar();
        if (macro) {
          count('probes', 1);
          If(macro.lookup(q, up.mul(sign)).majorant.greaterThan(0), () => { tau.addAssign(field.sample(q)); count('fetches', 1); });
        } else tau.addAssign(field.sample(q));
      });
      if (!macro) count('fetches', steps);
    });
    out.addAssign(tau.mul(dl).mul(u.betaT));
  };
  return (x, xiLight = float(0.5)) => {
    const c = geometry(x), up = c.up.toVar(), tauUp = float(0).toVar(), tauDown = float(0).toVar();
    // `steps` midpoint samples in each stretch of the medium, up and down (a band the column does not cross costs nothing).
    const march = () => {
      c.upward.forEach((s, b) => opticalDepth(x, up, s, 1, tauUp, `columnUp${b}`, xiLight));
      c.downward.forEach((s, b) => opticalDepth(x, up, s, -1, tauDown, `columnDown${b}`, xiLight));
    };
    if (always) march(); else If(u.skyOn.greaterThan(0), march);
    return { up, tauUp, tauDown };
  };
}
// #endregion
