// Depth-aware upsample (lesson 09): the value at a full-resolution pixel from the four marched
// samples around it (one per scale×scale block, at its jittered pixel), each weighted bilinearly and
// by how well its ray end matches this pixel's, a joint-bilateral filter guided by the scene depth
// (Kopf et al. 2007, "Joint bilateral upsampling"). When no neighbour ends at a similar depth (a thin
// object between samples), the nearest-depth neighbour is taken. "bilinear" ignores depth: the blind
// variant that bleeds sky clouds over geometry silhouettes.
import { float, int, ivec2, vec4, floor, min, max, abs, exp, select, textureLoad } from 'three/tsl';

/** Every component finite and within half-float range (NaN fails every comparison). */
export const finite4 = (v) => abs(v.x).lessThan(65504).and(abs(v.y).lessThan(65504)).and(abs(v.z).lessThan(65504)).and(abs(v.w).lessThan(65504));

/**
 * @param {object} o
 * @param {import('three/webgpu').Texture} o.sample lattice radiance (L.rgb, T)
 * @param {import('three/webgpu').Texture} o.sampleDepth lattice depth (ln t̄, σ/t̄, ln t_end, opacity)
 * @param {{ lattice: Node, jitter: Node, depthTolerance: Node }} o.u uniforms (lattice size, this frame's offset)
 * @param {number} o.scale block size (pixels)
 * @param {'depthAware' | 'bilinear'} o.mode
 * @param {Node} x full-resolution pixel column (int) @param {Node} y row (int) @param {Node} lnEnd ln of this pixel's ray end (m)
 * @returns {{ value: Node, lnDepth: Node, corners: Array<{ S: Node, D: Node, ok: Node }> }}
 */
export function depthAwareUpsample({ sample, sampleDepth, u, scale, mode }, x, y, lnEnd) {
  const fx = float(x).sub(u.jitter.x).div(scale), fy = float(y).sub(u.jitter.y).div(scale);
  const i0 = floor(fx), k0 = floor(fy), ax = fx.sub(i0), ay = fy.sub(k0);
  const value = vec4(0).toVar(), wSum = float(0).toVar(), lnDepth = float(0).toVar();
  const best = vec4(0, 0, 0, 1).toVar(), bestGap = float(1e30).toVar(), bestLnDepth = float(0).toVar();
  const corners = [];
  // #region lesson-09-weights
  for (const [di, dk] of [[0, 0], [1, 0], [0, 1], [1, 1]]) {
    const ci = int(min(max(i0.add(di), 0), u.lattice.x.sub(1))), ck = int(min(max(k0.add(dk), 0), u.lattice.y.sub(1)));
    const S = textureLoad(sample, ivec2(ci, ck)).toVar(), D = textureLoad(sampleDepth, ivec2(ci, ck)).toVar();
    const ok = finite4(S).and(finite4(D));
    const wb = (di ? ax : float(1).sub(ax)).mul(dk ? ay : float(1).sub(ay));
    const gap = abs(D.z.sub(lnEnd));
    const wd = mode === 'depthAware' ? exp(gap.div(u.depthTolerance).pow(2).negate()) : float(1);
    const w = select(ok, wb.mul(wd), float(0));
    value.addAssign(select(ok, S, vec4(0)).mul(w)); lnDepth.addAssign(select(ok, D.x, float(0)).mul(w)); wSum.addAssign(w);
    const better = ok.and(gap.lessThan(bestGap));
    best.assign(select(better, S, best)); bestLnDepth.assign(select(better, D.x, bestLnDepth)); bestGap.assign(select(better, gap, bestGap));
    corners.push({ S, D, ok });
  }
  // #endregion
  // Too little weight: every neighbour ends at another depth (or is not finite) — take the nearest in depth.
  const weak = wSum.lessThan(1e-3);
  return {
    value: select(weak, best, value.div(max(wSum, 1e-30))),
    lnDepth: select(weak, bestLnDepth, lnDepth.div(max(wSum, 1e-30))),
    corners,
  };
}
