// One step of the primary march (lesson 01): energy-conserving Beer–Lambert integration of single
// scattering, exact when σt and the source are constant over the step:
//   L += T · (j/σt) · (1 − e^{−σt h})     (→ j h as σt → 0),      T *= e^{−σt h}
// with σs = ρβs, σt = ρβt (m⁻¹), j = σs · E · Σ_i b^i p_i(cosθ) e^{−a^i τ☉} P^i (one octave: single
// scattering, collimated sun of irradiance E; P the escape weight, 1 for classic octaves), times the powder factor when enabled, plus σs times
// the sky and ground light (march/skyLight.js). The octaves, powder and sky light are declared
// approximations (medium/shell.js, medium/skyLight.js); reference quality refuses them.
//
// Optically thick steps (lesson 01, "Thick steps"): across a step of optical depth σt h the sun's
// transmittance changes by e^{−Δτ☉}, so a source taken at one point is wrong by a factor that grows
// with σt h (cloud tops seen from above went dark). A step with σt h > maxStepOpticalDepth at its centre (while
// T > THICK_MIN_T) is split into m = min(⌈σt h/maxStepOpticalDepth⌉, maxSubsteps) substeps, each with
// its own density sample and its own sun march at that sample, and τ☉ is taken linear across each
// substep through its sample with the slope of its neighbours' difference (one-sided at the step's
// ends), so a substep from τA to τB integrates as
//   ∫₀^h T e^{−σt s} σs E p e^{−a(τA + k s)} ds = T σs E p h · e^{−aτA − min(X,0)} (1 − e^{−|X|})/|X|,
//   X = σt h + a(τB − τA),
// which is exact wherever τ☉ is linear along the ray (a homogeneous plane-parallel medium) and second
// order otherwise. With τ☉ known at m points of the step instead of its two ends, each line spans one
// substep, so where τ☉ curves its departure from the line is about m² smaller; it has one sign there, so
// an average of jittered frames keeps what is left (lesson 04, "The split step under jitter").
// Wrong variants: "splitAtSample" decides the split at the jittered sample; "splitEnds" also marches the sun
// at the step's two fixed ends and takes τ☉ linear between them.
import { float, int, exp, select, If, length, abs, min, max, ceil, Loop } from 'three/tsl';
import { sunExitNode } from './segments.js';
import { sunOpticalDepth } from './sunTransmittance.js';
import { phaseDualLobeNode, phaseCornetteShanksNode } from '../medium/phaseNode.js';
import { skyInScatter } from './skyLight.js';
import { columnDepths } from './column.js';

/** Below this transmittance a thick step is not split: what is left of the ray adds < 1e-6 of its bound. */
export const THICK_MIN_T = 1e-6;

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
 * @param {{ L: Node, T: Node, phases: Node[], dir: Node, xi: Node, xiLight: Node }} ray accumulators of this ray, its phase values, direction, sample offset and sun/column sample offset
 * @returns {(x: Node, h: Node) => Node} take a step of length h whose sample is at camera-relative x; returns ρ(x)
 */
export function scatteringStep(ctx, ray) {
  const { state, field, sun, count, octaves, powder } = ctx, u = state.uniforms;
  const opticalDepthToSun = sunOpticalDepth(ctx), sky = skyInScatter(ctx);   // sky: null unless lighting.skyLight is compiled
  const column = columnDepths(ctx), kappa = ctx.escapeKappa;                   // column: null unless sky light or escape weighting is
  const escape = (col) => (kappa === Infinity ? null
    : float(1).sub(exp(col.tauUp.mul(-kappa))).mul(float(1).sub(exp(col.tauDown.mul(-kappa)))).toVar());
  // Σ_i b^i p_i P^i · f_i(a^i): the octave sum with each octave's sun factor f.
  const octaveSum = (P, f) => {
    let s = float(0), Pi = null;
    octaves.forEach(([a, b], i) => {
      const term = ray.phases[i].mul(b).mul(f(a));
      s = s.add(Pi ? term.mul(Pi) : term);
      if (P) Pi = Pi ? Pi.mul(P) : P;
    });
    return s;
  };
  const powderFactor = (tauSun) => float(1).sub(exp(tauSun.mul(-2))).mul(powder).add(1 - powder);
  const depthMoments = (x, sigmaT, h) => {
    if (!ray.depth) return;
    // Representative depth (lesson 08): moments of distance weighted by this step's opacity T(1 − e^{−σt h}).
    const w = ray.T.mul(float(1).sub(exp(sigmaT.mul(h).negate()))), t = length(x);
    ray.depth.w.addAssign(w); ray.depth.wt.addAssign(w.mul(t)); ray.depth.wt2.addAssign(w.mul(t).mul(t));
  };
  // #region lesson-01-step
  // One substep of length hs at xs with τ☉ from τA to τB: the closed form above, the sky term, T.
  // exitSun: where the sun ray from xs leaves the medium (< 0: the planet blocks it), from that sample's sun march.
  const integrateSubstep = (xs, rho, hs, tauA, tauB, exitSun) => If(rho.greaterThan(0), () => {
    const col = column ? column(xs, ray.xiLight) : null, sigmaT = rho.mul(u.betaT).toVar();
    // Octave a: h·e^{−aτA − min(X,0)}·(1 − e^{−|X|})/|X|, X = σt h + a(τB − τA) (stable for either sign of X).
    let source = octaveSum(col ? escape(col) : null, (a) => {
      const X = sigmaT.mul(hs).add(tauB.sub(tauA).mul(a)).toVar();
      return exp(tauA.mul(-a).sub(min(X, 0))).mul(oneMinusExpOverX(abs(X)));
    });
    if (powder) source = source.mul(powderFactor(tauA.add(tauB).mul(0.5)));
    source = select(exitSun.lessThan(0), float(0), source).mul(hs).mul(ray.T);        // the planet blocks the sun
    const skyPart = sky ? sky(col, ray.dir).mul(ray.T.mul(hs).mul(oneMinusExpOverX(sigmaT.mul(hs)))) : null;
    const lit = skyPart ? u.irradiance.mul(source).add(skyPart) : u.irradiance.mul(source);   // sun (per unit σs) + sky and ground
    ray.L.addAssign(u.betaS.mul(lit).mul(rho));
    depthMoments(xs, sigmaT, hs);
    ray.T.mulAssign(exp(sigmaT.mul(hs).negate()));
  });
  const exitAt = (q) => sunExitNode(ctx.density, state, q, sun, ctx.lightCap);
  const tauSunAt = (q, exitSun) => float(opticalDepthToSun(q, exitSun, ray.xiLight));
  // One code path for thin and thick steps (one inlined sun march, one column): a thin step is one
  // substep at the sample with τA = τB = τ☉(x), where the update is exactly T·σs·E·p·e^{−aτ☉}(1 − e^{−σt h})/σt;
  // a thick step has m substeps, τ☉ marched at each one's sample. Iteration k marches the sun at sample k
  // and integrates substep k − 1, whose neighbours' τ☉ are then known (tPrev, tCur, tNext).
  // Which steps split is decided from the density at the step's centre, not at its jittered sample: a
  // decision that moves with ξ sends the dense offsets to the split (which integrates the whole step) and
  // leaves the thin estimate only the sparse ones, so the average over offsets runs low where a step
  // straddles a cloud's edge (lesson 04, "Which steps split"). "splitAtSample" is that wrong variant.
  return (x, h) => {
    const rho0 = float(field.sample(x)).toVar();
    count('fetches', 1);
    const start = ctx.splitThickSteps ? x.sub(ray.dir.mul(ray.xi.mul(h))).toVar() : null;
    let rhoSplit = rho0;
    if (ctx.splitThickSteps && ctx.splitAtCentre) {
      // The centre's density, fetched only where its majorant (weather map and height terms, no noise) could make the step
      // thick, and only while T > THICK_MIN_T (below it no step splits, so the centre would decide nothing).
      const centre = start.add(ray.dir.mul(h.mul(0.5))).toVar();
      rhoSplit = float(0).toVar();
      If(ray.T.greaterThan(THICK_MIN_T), () => {
        if (field.majorant === field.sample) {   // a grid without a majorant volume: the bound would be the fetch
          rhoSplit.assign(field.sample(centre)); count('fetches', 1);
        } else {
          count('probes', 1);
          If(float(field.majorant(centre)).mul(u.betaT).mul(h).greaterThan(u.maxStepOpticalDepth), () => {
            rhoSplit.assign(field.sample(centre)); count('fetches', 1);
          });
        }
      });
    }
    const sigmaTSplit = rhoSplit.mul(u.betaT);
    const thick = ctx.splitThickSteps
      ? sigmaTSplit.mul(h).greaterThan(u.maxStepOpticalDepth).and(ray.T.greaterThan(THICK_MIN_T)).toVar() : null;
    If(thick ? rho0.greaterThan(0).or(thick) : rho0.greaterThan(0), () => {
      const m = thick ? int(select(thick, min(ceil(sigmaTSplit.mul(h).div(u.maxStepOpticalDepth)), float(u.maxSubsteps)), float(1))).toVar() : int(1);
      const hs = h.div(float(m)).toVar();
      const sampleAt = (j) => (thick ? select(thick, start.add(ray.dir.mul(float(j).add(ray.xi).mul(hs))), x) : x);
      if (ctx.sunAtStepEnds && thick) {
        // The wrong variant ("splitEnds"): τ☉ at the step's fixed ends, linear between them.
        const q0 = select(thick, start, x).toVar(), tau0 = tauSunAt(q0, exitAt(q0)).toVar(), tau1 = tau0.toVar();
        If(thick, () => { const q1 = start.add(ray.dir.mul(h)).toVar(); tau1.assign(tauSunAt(q1, exitAt(q1))); });
        const dTau = tau1.sub(tau0).div(float(m)).toVar();
        Loop({ start: int(0), end: m, type: 'int', name: 'sub' }, ({ sub }) => {
          const xs = sampleAt(sub).toVar(), rho = rho0.toVar();
          If(thick, () => { rho.assign(field.sample(xs)); count('fetches', 1); });
          const tauA = tau0.add(dTau.mul(float(sub))).toVar();
          integrateSubstep(xs, rho, hs, tauA, tauA.add(dTau), exitAt(xs));
        });
        return;
      }
      // τ☉ and the sun's exit at samples k − 2, k − 1, k (a blocked sample, exit < 0, is no neighbour: its τ☉ = 0
      // is the planet's shadow, not the medium's, so the slope is taken from the other side).
      const tPrev = float(0).toVar(), tCur = float(0).toVar(), tNext = float(0).toVar();
      const ePrev = float(0).toVar(), eCur = float(0).toVar(), eNext = float(0).toVar();
      Loop({ start: int(0), end: m.add(1), type: 'int', name: 'k' }, ({ k }) => {
        const tau = float(0).toVar(), exitK = float(0).toVar();
        If(k.lessThan(m), () => { const q = sampleAt(k).toVar(); exitK.assign(exitAt(q)); tau.assign(tauSunAt(q, exitK)); });
        If(k.equal(0), () => { tPrev.assign(tau); tCur.assign(tau); tNext.assign(tau); ePrev.assign(exitK); eCur.assign(exitK); eNext.assign(exitK); })
          .Else(() => {
            tPrev.assign(tCur); tCur.assign(tNext); tNext.assign(select(k.lessThan(m), tau, tNext));
            ePrev.assign(eCur); eCur.assign(eNext); eNext.assign(select(k.lessThan(m), exitK, eNext));
          });
        If(k.greaterThan(0), () => {
          const sub = k.sub(1), xs = sampleAt(sub).toVar(), rho = rho0.toVar();
          if (thick) If(thick, () => { rho.assign(field.sample(xs)); count('fetches', 1); });   // a thin step reuses its sample
          // τ☉ per substep: the lit neighbours' difference over the substeps between them (0 for a thin step);
          // the line through this sample's τ☉ at the substep's ends, ≥ 0 as τ☉ is.
          const hasPrev = sub.greaterThan(0).and(ePrev.greaterThanEqual(0)), hasNext = k.lessThan(m).and(eNext.greaterThanEqual(0));
          const span = select(hasPrev, float(1), float(0)).add(select(hasNext, float(1), float(0)));
          const slope = select(hasNext, tNext, tCur).sub(select(hasPrev, tPrev, tCur)).div(max(span, 1)).toVar();
          const tauA = max(tCur.sub(slope.mul(ray.xi)), 0).toVar(), tauB = max(tCur.add(slope.mul(float(1).sub(ray.xi))), 0).toVar();
          integrateSubstep(xs, rho, hs, tauA, tauB, eCur);
        });
      });
    });
    return rho0;
  };
  // #endregion
}
