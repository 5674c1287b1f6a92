// The cloud march as one TSL compute kernel, wired from the physics modules:
//   camera rays (cameraRays.js) → segments: shell bands ∩ [near, opaque depth, maxDistance]
//   (segments.js) → a step walker per segment (walkers.js) → the scattering step (scatteringStep.js)
//   with sun optical depth marched, macrocell-skipped or from the shadow product (sunTransmittance.js)
//   → early exit on a bounded remaining contribution → linear HDR radiance + transmittance.
// The pixel grid, camera, sun, clock and coefficients are uniforms (state/CloudState.js); only the
// structure (density kind, layers, bands, walker, lighting terms, debug counters) is compiled in.
import { Fn, instanceIndex, textureStore, textureLoad, vec3, vec4, float, int, uint, uvec2, ivec2, Loop, If, Return, exp, max, min, ceil, dot, fract, log, sqrt, select } from 'three/tsl';
import { marchedBands, scatteringOctaves, powderWeight, escapeKappa } from '../medium/shell.js';
import { primarySegments } from './segments.js';
import { pixelRay, opaqueViewDepth } from './cameraRays.js';
import { scatteringStep, octavePhases } from './scatteringStep.js';
import { fixedWalker, macrocellWalker, adaptiveWalker } from './walkers.js';

/**
 * @param {object} o
 * @param {object} o.params normalized cloud params
 * @param {import('../state/CloudState.js').CloudState} o.state
 * @param {{ sample, majorant, ceiling }} o.field density field (medium/densityField.js)
 * @param {{ blueNoise? }} o.textures
 * @param {import('three/webgpu').Texture | null} o.depthTexture the app's opaque depth
 * @param {{ radiance, counters?, depth? }} o.targets storage textures written by the kernel (depth: the lattice's representative depth)
 * @param {{ size: Node, jitter: Node, scale: number } | null} [o.lattice] march one pixel of each scale×scale block (lesson 08), or every pixel
 * @param {{ origin: Node, size: Node, marched: Node } | null} [o.scissor] route "full" (lesson 10): dispatch only the rectangle
 *   origin + [0, size) of the image, march the pixels inside `marched` (x0, y0, x1, y1) and clear the rest to T = 1, L = 0
 * @param {import('../majorant/MacrocellGrid.js').MacrocellGrid | null} o.macro
 * @param {import('../shadow/CloudShadowMap.js').CloudShadowMap | null} o.shadow
 * @returns {import('three/webgpu').ComputeNode} dispatch count = pixels (set by the owner on resize; with a scissor, its rectangle each frame)
 */
export function buildMarchKernel({ params, state, field, textures, depthTexture, targets, macro, shadow, lattice = null, scissor = null }) {
  const march = params.march, u = state.uniforms, d = params.medium.density;
  // The kernel marches the bands the skipping policy allows (all merged bands, or one spanning band).
  const density = d.kind === 'weather' ? { ...d, bands: marchedBands(d, march) } : d;
  const counting = !!params.debug.counters, octaves = scatteringOctaves(params.lighting);
  const ctx = {
    state, field, density, sun: u.directionToSun, macro, shadow,
    octaves, powder: powderWeight(params.lighting),
    cornette: params.medium.phase.kind === 'cornetteShanks', lightCap: march.maxLightDistance,
    splitThickSteps: ['split', 'splitAtSample', 'splitEnds'].includes(march.thickSteps), sunAtStepEnds: march.thickSteps === 'splitEnds',
    // With a fixed offset every sample is its step's centre, so the decision needs no sample of its own.
    splitAtCentre: march.thickSteps === 'split' && march.offset !== 'fixed',
    occupiedSkipCheck: counting && !!params.debug.occupiedSkipCheck,
    sky: params.lighting.skyLight.enabled ? {} : null,
    escapeKappa: octaves.length > 1 ? escapeKappa(params.lighting) : Infinity,
    column: params.lighting.skyLight.enabled || (octaves.length > 1 && escapeKappa(params.lighting) !== Infinity)
      ? { steps: params.lighting.columnSteps, always: octaves.length > 1 && escapeKappa(params.lighting) !== Infinity } : null,
    // Adaptive steps never grow past one weather texel or one grid voxel, so the majorant at a sample bounds the whole step.
    maxGrownStep: float(d.kind === 'weather' ? Math.min(d.weatherMap.extent[0] / d.weatherMap.size[0], d.weatherMap.extent[1] / d.weatherMap.size[1])
      : d.kind === 'grid' ? Math.min(...d.dims.map((n, k) => (d.boundsMax[k] - d.boundsMin[k]) / n)) : 1e30),
    count: () => {},
  };
  const walker = march.emptySpaceSkipping === 'macrocells' ? macrocellWalker : march.adaptive ? adaptiveWalker : fixedWalker;
  const blueNoise = march.offset === 'blueNoise' ? textures.blueNoise : null, lightNoise = march.lightOffset === 'blueNoise' ? textures.blueNoise : null;

  return Fn(() => {
    // The dispatch is rounded up to whole workgroups; surplus invocations must not store.
    // Lattice (lesson 08): invocation (i, k) marches pixel (i·s + jx, k·s + jy) of the full image.
    // Scissor (lesson 10): invocation i of a w×h rectangle at (x0, y0) is pixel (x0 + i mod w, y0 + ⌊i/w⌋).
    const grid = lattice ? lattice.size : scissor ? scissor.size : u.size, GW = uint(grid.x), GH = uint(grid.y);
    If(instanceIndex.greaterThanEqual(GW.mul(GH)), () => { Return(); });
    const gx = scissor ? instanceIndex.mod(GW).add(uint(scissor.origin.x)) : instanceIndex.mod(GW), gy = scissor ? instanceIndex.div(GW).add(uint(scissor.origin.y)) : instanceIndex.div(GW);
    const x = lattice ? min(gx.mul(lattice.scale).add(uint(lattice.jitter.x)), uint(u.size.x).sub(1)) : gx;
    const y = lattice ? min(gy.mul(lattice.scale).add(uint(lattice.jitter.y)), uint(u.size.y).sub(1)) : gy;
    if (scissor) {
      // Outside the bound's rectangle no ray meets the medium: what a missed ray would write, without the ray.
      const m = scissor.marched;
      If(x.lessThan(uint(m.x)).or(y.lessThan(uint(m.y))).or(x.greaterThanEqual(uint(m.z))).or(y.greaterThanEqual(uint(m.w))), () => {
        textureStore(targets.radiance, uvec2(x, y), vec4(0, 0, 0, 1)).toWriteOnly();
        if (counting) textureStore(targets.counters, uvec2(x, y), vec4(0)).toWriteOnly();
        Return();
      });
    }
    const depthMoments = targets.depth ? { w: float(0).toVar(), wt: float(0).toVar(), wt2: float(0).toVar(), tMid: float(0).toVar() } : null;
    const counters = { fetches: float(0).toVar(), probes: float(0).toVar(), occupiedSkipped: float(0).toVar(), skipped: float(0).toVar() };
    if (counting) ctx.count = (name, n) => counters[name].addAssign(n);
    const viewDepth = opaqueViewDepth(state, depthTexture, x, y).toVar();
    // #region lesson-04-offset
    // First-sample offset ξ: ½ (midpoints), or per-pixel blue noise advanced by the golden ratio per frame.
    const xi = blueNoise
      ? fract(textureLoad(blueNoise, ivec2(int(x.mod(blueNoise.image.width)), int(y.mod(blueNoise.image.height)))).r.add(u.frameOffset)).toVar()
      : float(0.5);
    // #endregion
    // #region lesson-10-light-offset
    // Offset ξ☉ of the sun and column samples (march.lightOffset; lesson 10, "Jittered light samples"): midpoints, or the
    // same tile read half a tile away (blue noise is uncorrelated at that distance) advanced by an
    // independent sequence, so their fixed-midpoint bias averages out in history instead of staying.
    const xiLight = lightNoise
      ? fract(textureLoad(lightNoise, ivec2(int(x.add(uint(lightNoise.image.width >> 1)).mod(lightNoise.image.width)), int(y.add(uint(lightNoise.image.height >> 1)).mod(lightNoise.image.height)))).r.add(u.lightOffset)).toVar()
      : float(0.5);
    // #endregion
    const Lsum = vec3(0).toVar(), Tsum = float(0).toVar();
    const n = u.subpixel, nf = float(n);
    Loop({ start: int(0), end: n.mul(n), type: 'int' }, ({ i: k }) => {
      // n×n stratified rays, or one ray through this frame's sub-pixel position (the centre unless temporal.pixelJitter).
      const sx = select(n.equal(1), u.pixelOffset.x, float(k.mod(n)).add(0.5).div(nf)), sy = select(n.equal(1), u.pixelOffset.y, float(k.div(n)).add(0.5).div(nf));
      const { dir, cosF } = pixelRay(state, float(x).add(sx), float(y).add(sy));
      const segments = primarySegments(density, state, dir, u.near.div(cosF), viewDepth.div(cosF)).map((s) => ({ t0: s.t0.toVar(), t1: s.t1.toVar() }));
      const lens = segments.map((s) => max(s.t1.sub(s.t0), 0).toVar());
      const total = lens.reduce((a, b) => a.add(b), float(0)).toVar();
      const ray = { L: vec3(0).toVar(), T: float(1).toVar(), phases: null, dir, xi, xiLight, depth: depthMoments };
      if (depthMoments) depthMoments.tMid.addAssign(select(total.greaterThan(0), segments[0].t0.add(segments[segments.length - 1].t1).mul(0.5), viewDepth.div(cosF).mul(0.5)).div(nf.mul(nf)));
      If(total.greaterThan(0), () => {
        const delta = total.div(float(u.primarySteps));
        ray.phases = octavePhases(ctx, dot(dir, u.directionToSun));
        const step = scatteringStep(ctx, ray);
        // #region lesson-04-early-exit
        // Early exit: the rest of the ray can add at most T·(1 − e^{−βt ρmax ℓrest})·sourceBound radiance
        // and remove at most T·(1 − e^{−βt ρmax ℓrest}) transmittance; stop when both are within budget.
        // (sourceBound: the largest radiance per unit optical depth a sample can add — sun octaves, plus the sky when compiled.)
        const sunBound = ray.phases.reduce((acc, ph, i) => acc.add(ph.mul(ctx.octaves[i][1])), float(0)).mul(max(u.irradiance.x, max(u.irradiance.y, u.irradiance.z)));
        const sourceBound = (ctx.sky ? sunBound.add(u.skyMax) : sunBound).mul(u.betaSMax).div(u.betaT);
        const done = float(0).toVar(), remaining = float(0).toVar();
        const exitCheck = (lRest) => {
          if (!march.earlyExit) return;
          const bT = ray.T.mul(float(1).sub(exp(u.betaT.mul(field.globalMajorant).mul(lRest).negate())));
          const lum = ray.L.x.add(ray.L.y).add(ray.L.z).div(3);
          If(bT.lessThanEqual(u.radianceBudget).and(bT.mul(sourceBound).lessThanEqual(u.radianceBudget.mul(lum))), () => { done.assign(1); });
        };
        // #endregion
        segments.forEach((s, idx) => {
          remaining.assign(lens.slice(idx + 1).reduce((a, b) => a.add(b), float(0)));
          If(lens[idx].greaterThan(0).and(done.equal(0)), () => {
            const count = max(ceil(lens[idx].div(delta).sub(1e-6)), 1);
            walker({ t0: s.t0, t1: s.t1, count, h0: lens[idx].div(count).toVar(), xi, dir, step, exitCheck, done, remaining }, ctx);
          });
        });
      });
      Lsum.addAssign(ray.L); Tsum.addAssign(ray.T);
    });
    const inv = float(1).div(float(n.mul(n))), coord = uvec2(gx, gy);
    textureStore(targets.radiance, coord, vec4(Lsum.mul(inv), Tsum.mul(inv))).toWriteOnly();
    if (counting) textureStore(targets.counters, coord, vec4(counters.fetches, counters.probes, counters.occupiedSkipped, counters.skipped)).toWriteOnly();
    if (depthMoments) {
      // #region lesson-08-depth
      // Stored as logarithms (never metres in a half float): ln t̄, relative spread σ/t̄, ln of the ray's
      // end (the scene or maxDistance), opacity. Without cloud, t̄ is the middle of the marched interval.
      const { w, wt, wt2, tMid } = depthMoments;
      const { cosF } = pixelRay(state, float(x).add(0.5), float(y).add(0.5));
      const tEnd = viewDepth.div(cosF);
      const mean = select(w.greaterThan(1e-4), wt.div(max(w, 1e-30)), max(tMid, u.near)).toVar();
      const spread = sqrt(max(wt2.div(max(w, 1e-30)).sub(mean.mul(mean)), 0)).div(mean);
      textureStore(targets.depth, coord, vec4(log(min(mean, tEnd)), select(w.greaterThan(1e-4), spread, float(0)), log(tEnd), float(1).sub(Tsum.mul(inv)))).toWriteOnly();
      // #endregion
    }
  })().compute(1, [64]);
}
