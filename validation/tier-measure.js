// The tiers' error and cost at their shipped settings (issue 11 §2): each real-time tier exactly as a
// clouds() node at that quality runs it (its QUALITY_PRESETS march and lighting, its TIER_TEMPORAL route,
// the temporal defaults), on the bench scene, an optically thick view from above and a horizon view,
// against one converged reference per frame read: the same lighting model (the fitted octaves and sky
// light: declared approximations with their own error against Mitsuba, lesson 07, which fits them with
// converged columns), marched finely — 256 fixed-length steps (no stretching, split at step optical
// depth 0.1; rays end once the remaining contribution is below 1e-5), the sun marched in 64 steps, 16 column samples per band, 4×4 stratified
// sub-pixel positions and blue-noise offsets averaged over `offsets` frames.
// So a tier's error here is what its steps, sun steps, early exit, one ray per pixel and temporal
// reconstruction cost; not what its lighting approximations cost.
import { benchConfig, pathFrames, temporalError, rms, DT } from './gates/temporal-common.js';
import { TIER_TEMPORAL, TIER_SHADOW } from '../examples/webgpu-weather-volume-clouds/config/index.js';
import { percentile } from './metrics.js';

export const TIERS = ['ultra', 'high', 'default', 'reduced'];
/** Declared budgets: relative RMSE of L after convergence, still camera; the motion path may take 2×. */
export const TIER_BUDGETS = { ultra: 0.01, high: 0.02, default: 0.04, reduced: 0.08 };
export const MOTION_FACTOR = 2;

const deg = Math.PI / 180;
const look = (position, yawDeg, pitchDeg) => position.map((v, i) => v + [Math.cos(pitchDeg * deg) * Math.cos(yawDeg * deg), Math.sin(pitchDeg * deg), Math.cos(pitchDeg * deg) * Math.sin(yawDeg * deg)][i] * 1000);

/** The fixtures: patches of the bench scene (validation/fixtures/frame-bench.json). */
export const TIER_FIXTURES = {
  'bench': { what: 'the frame bench scene: from the ground 500 m up, pitched 32° up, sun 25° up', patch: () => ({}) },
  'thick-above': { what: 'optically thick (βs 0.1 m⁻¹) cumulus seen from 2300 m, pitched 35° down', patch: (raw) => ({
    camera: { position: [0, 2300, 0], target: look([0, 2300, 0], 0, -35) },
    medium: { ...raw.medium, betaS: 0.1, density: { ...raw.medium.density, layers: [raw.medium.density.layers[0]] } } }) },
  'horizon': { what: 'the horizon from 500 m up, pitched 4° up: distant clouds a few pixels high', patch: () => ({ camera: { position: [0, 500, 0], target: look([0, 500, 0], 0, 4) } }) },
};

/** The shipped settings of `tier` on a fixture at width×height. */
export function tierConfig(tier, fixture, W, H) {
  return benchConfig(W, H, (raw) => {
    const p = TIER_FIXTURES[fixture].patch(raw);
    return { ...p, quality: tier, temporal: { ...TIER_TEMPORAL[tier] }, shadow: { ...TIER_SHADOW[tier] } };
  });
}

/** The converged reference's march (per frame: `offsets` frames averaged). */
// #region lesson-10-reference
export function referenceConfig(fixture, W, H) {
  return benchConfig(W, H, (raw) => ({ ...TIER_FIXTURES[fixture].patch(raw), quality: 'ultra', temporal: { route: 'full', pixelJitter: 'stratified' },
    // Early exit at a remaining contribution of 1e-5 (ten times tighter than the tiers'): it only ends rays already opaque, and makes thick views affordable.
    march: { primarySteps: 256, lightSteps: 64, adaptive: false, earlyExit: true, radianceBudget: 1e-5, maxStepOpticalDepth: 0.1, maxSubsteps: 32, offset: 'blueNoise', subpixel: 1 },
    shadow: { mode: 'march' }, lighting: { columnSteps: 16 } }));
}
// #endregion

/** Frames the fetch counts average over (at 20 m/s and 60 fps the ±3 km cascade goes out of date about every 18 frames). */
export const COUNTED_FRAMES = 96;

/**
 * Measure every tier on every fixture: `still` still frames (read at the last), then the motion path of
 * the frame bench (after 32 still frames: yaw 0.25°/frame, dolly 1 m/frame, the clock running) read at
 * `motionReads`; cost from paired frames (tiers interleaved frame by frame): fetches with the counters
 * on over COUNTED_FRAMES of the motion path, timestamps with them off on still frames.
 */
export async function measureTiers(lab, { width: W, height: H, fixtures = Object.keys(TIER_FIXTURES), tiers = TIERS, variants = [], still = 256, motion = 120, motionReads = [59, 119], offsets = 32, log = () => {} }) {
  if (!Number.isInteger(offsets) || offsets % 32) throw new Error(`measureTiers: offsets must be a multiple of 32 (the reference's noise is half the difference of its two halves, and each half must hold whole 4×4 sub-pixel cycles), got ${offsets}`);
  const out = [];
  // Rows: each tier at its shipped settings, then `variants` ({ name, tier, patch(config) }: the wrong variants a gate shows failing).
  const runs = [...tiers.map((t) => ({ name: t, tier: t, patch: null })), ...variants];
  for (const fx of fixtures) {
    const cfg = runs.map((r) => { const c = tierConfig(r.tier, fx, W, H); if (r.patch) r.patch(c); return c; }), reference = { config: referenceConfig(fx, W, H), offsets };
    const seq = (variants, frames, ref, extra = {}) => lab.scenario('temporalSequence', { variants, data: null, frames, reference: ref, dt: DT, ...extra });
    log(`  ${fx}: cost`);
    // Fetches over the motion path with the clock running (the shadow product refreshes only what the
    // wind and the camera put out of date), after the first frame's one-off full refresh.
    const counted = await seq(cfg, pathFrames(cfg[0], { frames: COUNTED_FRAMES + 1, yawDeg: 0.25, dolly: 1 }).map((f, k) => ({ ...f, count: k > 0 })), null, { counters: true });
    const timed = await seq(cfg.map((c) => ({ ...c, debug: { counters: false } })), pathFrames(cfg[0], { settle: 18, clock: false }), null);
    log(`  ${fx}: still (${still} frames) and motion (${motion} frames) against the ${offsets}-frame reference`);
    const sR = await seq(cfg, pathFrames(cfg[0], { settle: still, clock: false, reads: [still - 1] }), reference);
    const MOTION = { settle: 32, frames: motion, yawDeg: 0.25, dolly: 1 };
    const mR = motionReads.length ? await seq(cfg, pathFrames(cfg[0], { ...MOTION, reads: motionReads.map((k) => MOTION.settle + k) }), reference) : null;
    runs.forEach(({ name, tier }, v) => {
      const err = (r) => temporalError(r.out, r.ref, r.refNoise);
      const s = err(sR.runs[v].reads[0]), m = mR ? mR.runs[v].reads.map(err) : null;
      const ms = timed.runs[v].ms.slice(2), f = counted.runs[v].fetches, sf = counted.runs[v].shadowFetches ?? [0];
      const mean = (a) => a.reduce((x, y) => x + y, 0) / a.length;
      out.push({ name, tier, fixture: fx, static: { relRmse: +s.Lcorrected.toFixed(4), relRmseRaw: +s.L.toFixed(4), referenceNoise: +s.refNoiseL.toFixed(4) },
        motion: m ? { relRmse: +rms(m.map((e) => e.Lcorrected)).toFixed(4), relRmseRaw: +rms(m.map((e) => e.L)).toFixed(4) } : null,
        // Fetches summed over the kernels that read density: the march and the shadow product's refresh
        // (whose cost per output pixel falls with the image size: the product is the same at any size).
        fetchesPerOutputPixel: +(mean(f) + mean(sf)).toFixed(2), marchFetchesPerOutputPixel: +mean(f).toFixed(2), shadowFetchesPerFrame: Math.round(mean(sf) * W * H),
        frameMs: { p50: +percentile(ms, 50).toFixed(2), p95: +percentile(ms, 95).toFixed(2) } });
    });
  }
  return out;
}
