// The temporal resolve (lesson 08): one full-resolution compute pass that turns this frame's marched
// samples (one pixel per scale×scale block) and last frame's history into this frame's clouds.
//   H_t = α C_t + (1 − α) clip(H_{t−1}(p − Δp))       (the specification's reprojection form)
// Δp comes from the cloud's own point — the pixel ray at its representative depth, moved back by the
// cloud's advection over the clock step and projected with last frame's camera — never from host
// velocity (three r185 has none for sky pixels). History is rejected off screen, where the ray end
// changed (a disocclusion against the full-resolution scene depth), beyond a velocity limit and on an
// explicit reset; it is clipped to the current samples' neighbourhood (μ ± γσ, widened to min/max);
// anything non-finite is replaced before it is written. A pixel marched this frame blends with
// α = max(1/n, 1 − e^{−s²Δt/τ}) (n its fresh samples since a reset, s²Δt the time since its last one);
// the other pixels keep the reprojected history, or the depth-aware upsample where there is none.
import { Fn, instanceIndex, textureStore, textureLoad, uint, int, ivec2, uvec2, vec2, vec3, vec4, float, If, Return, log, exp, min, max, abs, floor, mix, clamp, select, sqrt, length } from 'three/tsl';
import { pixelRay, opaqueViewDepth } from '../march/cameraRays.js';
import { altitudeNode } from '../medium/shellNode.js';
import { depthAwareUpsample, finite4 } from '../upsample/depthAwareUpsample.js';
import { cardinalPolynomials } from './cardinalSpline.js';

/** Reprojection distance (pixels) below which history counts as still and is not clipped. */
const STILL_PIXELS = 0.1;

/** Filter weight sum (ray-end matched) below which no history texel ends where this ray does: disoccluded. */
export const MIN_HISTORY_WEIGHT = 0.05;

/** Reason codes written to aux.b (temporal/resetCauses.js HISTORY_REASONS). */
const R = { accepted: 0, offScreen: 1, disoccluded: 2, tooFast: 3, reset: 4, nonFinite: 5, clipped: 6, noHistory: 7 };

/** Catmull–Rom weights of taps −1…2 at fraction t. */
const catmullRom = (t) => {
  const t2 = t.mul(t), t3 = t2.mul(t);
  return [t3.mul(-0.5).add(t2).sub(t.mul(0.5)), t3.mul(1.5).sub(t2.mul(2.5)).add(1), t3.mul(-1.5).add(t2.mul(2)).add(t.mul(0.5)), t3.mul(0.5).sub(t2.mul(0.5))];
};
/**
 * sin πx for x ∈ [−1, 1] to float32 precision: folded to [−½, ½] (sin π(1 − x) = sin πx), then Taylor to
 * degree 11 (remainder < 6e-8). WGSL bounds the built-in sin to 2⁻¹¹ absolute on [−π, π] and not at all beyond, and SwiftShader's put up to
 * 5.5e-4 into the Lanczos-3 weight sum (validation/gates/history-resample.js found it; a development run).
 */
const sinPi = (x) => {
  const a = select(x.greaterThan(0.5), float(1).sub(x), select(x.lessThan(-0.5), float(-1).sub(x), x)).mul(Math.PI), a2 = a.mul(a);
  const c = [1, -1 / 6, 1 / 120, -1 / 5040, 1 / 362880, -1 / 39916800];
  return a.mul(c.slice(0, -1).reduceRight((acc, k) => acc.mul(a2).add(k), float(c.at(-1))));
};
/**
 * Lanczos-3 weights of taps −2…3 at fraction t: sinc(x)·sinc(x/3), x = k − t (Duchon 1979).
 * sin πx = −(−1)^k sin πt, so one sine serves all six taps' first factor.
 */
const lanczos3 = (t) => {
  const s = sinPi(t);
  return [-2, -1, 0, 1, 2, 3].map((k) => {
    const x = float(k).sub(t), px = x.mul(Math.PI);
    return select(abs(x).lessThan(1e-4), float(1), s.mul(k % 2 === 0 ? -1 : 1).mul(sinPi(x.div(3))).mul(3).div(px.mul(px)));
  });
};
/**
 * Keys' six-point cubic convolution (Keys 1981, §IV: the third-order kernel) at fraction t, taps −2…3:
 * it reproduces cubics (so a uniform motion is carried at exactly its speed, which the normalized
 * Lanczos-3 is not: 0.83 of it at small shifts), never gains at any frequency (a resample cannot grow
 * ringing the way Lanczos-3's 1.027 can), and carries detail of a 4-px period at 0.85 of its speed
 * under small shifts, against Catmull–Rom's 0.64 (validation/resample-response.js).
 */
const keys6 = (t) => {
  const inner = (a) => a.mul(a).mul(a.mul(4 / 3).sub(7 / 3)).add(1);
  const mid = (a) => a.mul(a.mul(a.mul(-7 / 12).add(3)).sub(59 / 12)).add(5 / 2);
  const outer = (a) => a.mul(a.mul(a.mul(1 / 12).sub(2 / 3)).add(7 / 4)).sub(3 / 2);
  return [outer(t.add(2)), mid(t.add(1)), inner(t), inner(float(1).sub(t)), mid(float(2).sub(t)), outer(float(3).sub(t))];
};
/**
 * The cardinal cubic spline truncated to `taps` taps and corrected to reproduce polynomials below
 * degree `moments` (temporal/cardinalSpline.js): each weight is a cubic in t, fitted once in float64.
 * 6 taps, linear exact: detail of a 4-px period moves at 0.99 of its speed under small shifts (Keys'
 * cubic 0.85), at the price of a gain up to 1.0013 per resample; 8 taps, cubic exact: 0.96, gain ≤ 1.00014.
 */
const cardinal = (first, taps, moments) => {
  const P = cardinalPolynomials(first, taps, moments, 3);
  return (t) => P.map((c) => c.slice(0, -1).reduceRight((acc, k) => acc.mul(t).add(k), float(c.at(-1))));
};
/** Taps of each history filter: the first tap's offset from ⌊p − ½⌋ and the weight function. */
const HISTORY_FILTERS = { catmullRom: { first: -1, weights: catmullRom }, lanczos3: { first: -2, weights: lanczos3 }, keys6: { first: -2, weights: keys6 },
  cardinal6: { first: -2, weights: cardinal(-2, 6, 2) }, cardinal8: { first: -3, weights: cardinal(-3, 8, 4) } };

/**
 * History fetch at image position p (pixels, top-left origin) with a separable interpolating filter,
 * so that resampling a moving history every frame does not blur it the way bilinear does (a bilinear
 * fetch at fraction f adds f(1 − f) px² of blur per frame). Any of them still attenuates detail near
 * the pixel scale a little at every resample, and a pixel's own samples are 16 frames apart at ¼, so it
 * compounds: Keys' six-point cubic (6×6 taps, the default "keys6") carries a 4-px period at 0.85 of its
 * speed, Catmull–Rom (4×4) at 0.64 (lesson 10). Lanczos-3 (6×6) gains and is measured better only at
 * 64×36 (`npm run bench:tier-motion`) and worse at 192×112 (lesson 08's table), so it is not shipped. Each texel is also weighted by how well its ray end (aux.x) matches this
 * pixel's, so history never bleeds across a silhouette (a box's clear air into the sky beside it).
 * The overshoot is bounded by the caller's clip. Exported for lesson 08's gate (validation/gates/
 * history-resample.js), which runs it on the GPU against the float64 resample of the same image.
 * @returns {{ value, weight, count }} the normalized resample, its weight sum, the bilinear sample count
 */
export function historyLoad(tex, aux, p, size, lnEnd, tolerance, filter) {
  const { first, weights } = HISTORY_FILTERS[filter];
  const q = p.sub(0.5), q0 = floor(q), f = q.sub(q0);
  const wx = weights(f.x), wy = weights(f.y), taps = wx.length;
  const sum = vec4(0).toVar(), wSum = float(0).toVar(), count = float(0).toVar();
  for (let j = 0; j < taps; j++) for (let i = 0; i < taps; i++) {
    const at = ivec2(int(clamp(q0.x.add(i + first), 0, size.x.sub(1))), int(clamp(q0.y.add(j + first), 0, size.y.sub(1))));
    const a = textureLoad(aux, at);
    // |Δ ln end|: WGSL leaves pow undefined for a negative base (a texel ending nearer than this ray);
    // SwiftShader squares it anyway, bit for bit as pow(|x|, 2) (1024 values in [−5, 5], a development run).
    const match = exp(abs(a.x.sub(lnEnd)).div(tolerance).pow(2).negate());
    const w = wx[i].mul(wy[j]).mul(match);
    sum.addAssign(textureLoad(tex, at).mul(w)); wSum.addAssign(w);
    // The sample count travels with the value: bilinear over the 2×2 texels around p. A nearest-texel
    // count aliases with the jitter under steady motion (the count map moves in whole pixels while the
    // image moves by a fraction), leaving columns that never see their fresh sample counted.
    const ii = i + first, jj = j + first;
    if (ii === 0 || ii === 1) if (jj === 0 || jj === 1) count.addAssign(a.y.mul(ii === 0 ? float(1).sub(f.x) : f.x).mul(jj === 0 ? float(1).sub(f.y) : f.y));
  }
  return { value: sum.div(select(abs(wSum).greaterThan(1e-3), wSum, float(1))), weight: wSum, count };
}

/**
 * @param {object} o
 * @param {import('../state/CloudState.js').CloudState} o.state
 * @param {object} o.temporal normalized temporal params (route, scale, reprojection, upsample, historyFilter, clipPixels compiled in)
 * @param {object} o.u the history's uniforms (CloudHistory)
 * @param {{ sample, sampleDepth, historyIn?, auxIn?, historyOut, auxOut }} o.textures
 * @param {import('three/webgpu').Texture | null} o.depthTexture the app's opaque depth (full resolution)
 * @returns {import('three/webgpu').ComputeNode} dispatch count = W·H (set by the owner)
 */
export function buildResolveKernel({ state, temporal: t, u, textures, depthTexture }) {
  const s = t.scale, withHistory = t.route === 'sparse', su = state.uniforms;
  // Compiled-in choices must come normalized (config/schema.js): never a silent fallback here.
  for (const [k, ok] of [['historyFilter', HISTORY_FILTERS], ['clipPixels', { all: 1, fresh: 1 }]]) if (!(t[k] in ok)) throw new TypeError(`temporal.${k}: ${JSON.stringify(t[k])} is not one of ${Object.keys(ok).join(', ')}`);
  const density = state.params.medium.density, layers = density.kind === 'weather' ? density.layers.length : 0;
  const up = { sample: textures.sample, sampleDepth: textures.sampleDepth, u, scale: s, mode: t.upsample };
  return Fn(() => {
    const W = uint(su.size.x), H = uint(su.size.y);
    If(instanceIndex.greaterThanEqual(W.mul(H)), () => { Return(); });
    const x = int(instanceIndex.mod(W)), y = int(instanceIndex.div(W)), coord = uvec2(x, y);
    const { dir, cosF } = pixelRay(state, float(x).add(0.5), float(y).add(0.5));
    const tEnd = opaqueViewDepth(state, depthTexture, x, y).div(cosF).toVar(), lnEnd = log(tEnd).toVar();
    // #region lesson-09-upsample
    const spatial = depthAwareUpsample(up, x, y, lnEnd);
    // #endregion
    // Is this pixel the one its block marched this frame?
    const jx = int(u.jitter.x), jy = int(u.jitter.y);
    const fresh = x.sub(jx).mod(s).equal(0).and(y.sub(jy).mod(s).equal(0)).and(x.greaterThanEqual(jx)).and(y.greaterThanEqual(jy));
    const own = spatial.corners[0];
    const freshOk = fresh.and(own.ok);
    const current = select(freshOk, own.S, spatial.value).toVar();
    if (!withHistory) {
      textureStore(textures.historyOut, coord, current).toWriteOnly();
      textureStore(textures.auxOut, coord, vec4(lnEnd, 0, R.noHistory, 0)).toWriteOnly();
      return;
    }
    // #region lesson-08-reproject
    // The cloud's own point: this ray at its representative depth (never beyond the scene), moved back
    // along the wind over the clock step, relative to last frame's eye, in last frame's projection.
    const lnDepth = select(freshOk, own.D.x, spatial.lnDepth), spread = select(freshOk, own.D.y, float(0));
    const depth = min(exp(lnDepth), tEnd);
    // A layer drifting relative to the air (motion.weather) moves its clouds on top of the wind: the
    // layer whose altitude band holds the cloud point (the nearest band between layers) adds its shift.
    const shift = u.cloudShift.toVar(), drift = vec3(0).toVar(), slide = vec3(0).toVar();
    if (layers > 0) {
      const h = altitudeNode(density.shell, state.geometry)(dir.mul(depth)), best = float(1e30).toVar();
      for (let k = 0; k < layers; k++) {
        const band = u.layerBand[k], gap = max(band.x.sub(h), h.sub(band.y)).max(0);
        If(gap.lessThan(best), () => { best.assign(gap); drift.assign(u.layerShift[k]); slide.assign(u.layerSlide[k]); });
      }
      shift.addAssign(drift);
    }
    const project = (distance, by = shift) => {
      const c = u.previousViewProjection.mul(vec4(dir.mul(distance).add(u.eyeDelta).add(by), 1));
      return { clip: c, p: vec2(c.x.div(c.w).add(1).mul(0.5).mul(su.size.x), float(1).sub(c.y.div(c.w)).mul(0.5).mul(su.size.y)) };
    };
    const { clip, p: reprojected } = project(depth);
    const here = vec2(float(x).add(0.5), float(y).add(0.5));
    const p = t.reprojection ? reprojected : here;
    // One depth stands for a spread of depths: where the spread moves the reprojection (parallax of a
    // broad or two-layer contribution), that distance counts as motion (the history is trusted less).
    const parallax = t.reprojection ? length(project(min(depth.mul(float(1).add(spread)), tEnd)).p.sub(reprojected)) : float(0);
    // The drifting weather map carries the layer's outline, the air (and the noise's own drift) the noise
    // inside it: the history follows the outline, so the detail it holds slid against it, in pixels.
    const slid = t.reprojection && layers > 0, evolved = slid ? length(project(depth, shift.add(slide)).p.sub(reprojected)) : null;
    // #endregion
    const fetched = historyLoad(textures.historyIn, textures.auxIn, p, su.size, lnEnd, u.depthTolerance, t.historyFilter);
    const previous = fetched.value.toVar();
    const prevAux = textureLoad(textures.auxIn, ivec2(int(clamp(floor(p.x), 0, su.size.x.sub(1))), int(clamp(floor(p.y), 0, su.size.y.sub(1))))).toVar();
    const reason = float(R.accepted).toVar();
    // #region lesson-08-reject
    const prevCount = fetched.count;
    If(prevCount.lessThanEqual(0), () => { reason.assign(R.noHistory); });
    // The ray's end moved (geometry came or went), or no history texel around p ends where this ray does.
    If(abs(prevAux.x.sub(lnEnd)).greaterThan(u.depthTolerance).or(fetched.weight.lessThan(MIN_HISTORY_WEIGHT)), () => { reason.assign(R.disoccluded); });
    If(length(p.sub(here)).greaterThan(u.maxVelocity), () => { reason.assign(R.tooFast); });
    if (t.reprojection) If(clip.w.lessThanEqual(0).or(p.x.lessThan(0)).or(p.y.lessThan(0)).or(p.x.greaterThan(su.size.x)).or(p.y.greaterThan(su.size.y)), () => { reason.assign(R.offScreen); });
    If(finite4(previous).not().or(finite4(prevAux).not()), () => { reason.assign(R.nonFinite); });
    If(u.reset.greaterThan(0), () => { reason.assign(R.reset); });
    // Variance clip against the current samples of the 3×3 blocks around this pixel: four samples alone
    // give a box too noisy to trust (one sample of the default march is ~12 % noisy, far more at the horizon),
    // so the clip would cut the history's well-averaged value towards a single noisy sample.
    const m1 = vec4(0).toVar(), m2 = vec4(0).toVar(), lo = vec4(1e30).toVar(), hi = vec4(-1e30).toVar(), nOk = float(0).toVar();
    const ic = int(floor(float(x).sub(u.jitter.x).div(s).add(0.5))), kc = int(floor(float(y).sub(u.jitter.y).div(s).add(0.5)));
    for (let dk = -1; dk <= 1; dk++) for (let di = -1; di <= 1; di++) {
      const at = ivec2(clamp(ic.add(di), 0, int(u.lattice.x).sub(1)), clamp(kc.add(dk), 0, int(u.lattice.y).sub(1)));
      const S = textureLoad(textures.sample, at), D = textureLoad(textures.sampleDepth, at);
      // Only samples that end where this ray does describe its neighbourhood (not the object beside it).
      If(finite4(S).and(finite4(D)).and(abs(D.z.sub(lnEnd)).lessThan(u.depthTolerance)), () => { m1.addAssign(S); m2.addAssign(S.mul(S)); lo.assign(min(lo, S)); hi.assign(max(hi, S)); nOk.addAssign(1); });
    }
    const mean = m1.div(max(nOk, 1)), sigma = sqrt(max(m2.div(max(nOk, 1)).sub(mean.mul(mean)), vec4(0)));
    const boxLo = min(mean.sub(sigma.mul(u.clipGamma)), lo), boxHi = max(mean.add(sigma.mul(u.clipGamma)), hi);
    // The clip follows the motion: history that did not move (a still camera, slow clouds) is the pixel's
    // own past samples and is kept; a thin feature between the block samples would otherwise be eroded.
    const moved = length(p.sub(here)).add(parallax), stillness = exp(moved.mul(moved).div(STILL_PIXELS * STILL_PIXELS).negate());
    // clipPixels "fresh": only a pixel marched this frame is clipped. Its own sample is evidence about
    // it; a pixel between the samples has none, and clipping it every frame to samples 1–6 px away
    // erodes the detail its history holds (tier-motion.json: clipping every pixel takes the yaw's error from 14.7 to 19.1 %).
    const clipHere = t.clipPixels === 'fresh' ? nOk.greaterThan(0).and(freshOk) : nOk.greaterThan(0);
    const clipped = select(clipHere, mix(clamp(previous, boxLo, boxHi), previous, stillness), previous).toVar();
    If(reason.equal(R.accepted).and(abs(clipped.sub(previous)).dot(vec4(1)).greaterThan(1e-4)), () => { reason.assign(R.clipped); });
    // #endregion
    // #region lesson-08-blend
    const accepted = reason.equal(R.accepted).or(reason.equal(R.clipped));
    // Fresh samples behind the history (0: an upsample only). Resampling a moved history blurs it, so its
    // count decays with the distance it moved: n·e^{−|Δp|/λ} (λ in pixels: CloudHistory.js countDecayPixels), and a moving
    // pixel's next fresh sample weighs more.
    const decay = slid ? moved.div(u.motionPixels).add(evolved.div(u.driftPixels)) : moved.div(u.motionPixels);
    const n = select(accepted, prevCount.mul(exp(decay.negate())), float(0)).toVar();
    const out = vec4(0).toVar();
    If(freshOk, () => {
      n.assign(min(n.add(1), 1024));
      const alpha = max(float(1).div(n), u.alphaFresh);
      out.assign(select(accepted.and(n.greaterThan(1)), mix(clipped, current, alpha), current));
    }).ElseIf(accepted.and(prevCount.greaterThan(0)), () => { out.assign(clipped); n.assign(max(n, 1e-3)); })
      .Else(() => { out.assign(spatial.value); n.assign(0); });
    out.assign(vec4(max(out.xyz, vec3(0)), clamp(out.w, 0, 1)));   // L ≥ 0, T ∈ [0, 1] (the resampling may overshoot)
    // Nothing non-finite is ever written to history: an unusable pixel restarts from clear sky.
    If(finite4(out).not(), () => { out.assign(vec4(0, 0, 0, 1)); n.assign(0); reason.assign(R.nonFinite); });
    // #endregion
    textureStore(textures.historyOut, coord, out).toWriteOnly();
    textureStore(textures.auxOut, coord, vec4(lnEnd, n, reason, 0)).toWriteOnly();
  })().compute(1, [64]);
}
