// Lesson 08 gates: temporal reprojection of the sparse route (one pixel of each 4×4 block per frame,
// full-resolution history) against the converged reference of each frame — the "full" route of the
// same march, averaged over blue-noise offsets. Static convergence, a scripted motion path, an
// occluder moving across the clouds, a camera cut, an injected NaN; same-UV blending (no
// reprojection) and no depth rejection are the wrong variants shown failing.
import { existsSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { REPO_ROOT } from '../harness.js';
import { gate, sig } from './common.js';
import { benchConfig, pathFrames, temporalError, rms, nonFinite, DT } from './temporal-common.js';
import { HISTORY_REASONS } from '../../examples/webgpu-weather-volume-clouds/temporal/resetCauses.js';
import { historyResampleGates } from './history-resample.js';

export const LESSON = '08-temporal-reprojection';
const W = 192, H = 112;
/** The default route's declared budgets (issue 10): static after convergence, and over the motion path (2×). */
export const STATIC_BUDGET = 0.04, MOTION_BUDGET = 0.08;
const OFFSETS = 32;                         // offsets averaged by the reference: two full 4×4 sub-pixel cycles (its own noise ≈ 0.1/√32 ≈ 0.02)

const route = (temporal) => benchConfig(W, H, () => ({ temporal }));
// The converged reference integrates each pixel's area as the sparse route's jittered rays do (pixelJitter stratified).
const reference = () => ({ config: benchConfig(W, H, () => ({ temporal: { route: 'full', pixelJitter: 'stratified' } })), offsets: OFFSETS });
const MOTION = { settle: 64, frames: 120, yawDeg: 0.25, dolly: 1 };
const motionReads = [64 + 39, 64 + 79, 64 + 119];
/** The shipped route of this lesson: one pixel of each 4×4 block per frame. */
export const SPARSE = Object.freeze({ route: 'sparse', scale: 4 });
export const MOTION_CASE = 'motion path (120 frames: yaw 0.25°/frame, dolly 1 m/frame, wind 20 m/s)';
export const DRIFT_CASE = 'layer drift (cumulus +40 m/s relative to a 20 m/s wind, still camera, 15 fps; frames 128 and 160)';
/** The same scene, clock and frames with the cumulus riding the wind alone (no relative drift): what the clock and the route leave. */
export const WIND_ONLY_CASE = 'wind alone (no layer drift; 20 m/s wind, still camera, 15 fps; frames 128 and 160)';

/**
 * The motion path with route variants (temporal sections over SPARSE) run in the same frames; per variant
 * the RMS over the three reads of the relative RMSE of L and of 1 − T against each frame's converged reference.
 */
export async function motionPath(lab, variants) {
  const mv = await lab.scenario('temporalSequence', { variants: variants.map((t) => route(t)), data: null, reference: reference(), dt: DT,
    frames: pathFrames(route(SPARSE), { ...MOTION, reads: motionReads }) });
  return mv.runs.map((r) => ({ r, e: rms(r.reads.map((x) => temporalError(x.out, x.ref).L)), cover: rms(r.reads.map((x) => temporalError(x.out, x.ref).cover)) }));
}

/**
 * The cumulus layer's weather map drifts at 40 m/s on top of the 20 m/s wind (the stratocumulus rides
 * the wind alone); camera still, a 15 fps clock, so the history must move each layer by its own speed.
 * Per variant: the RMS over frames 128 and 160 of the relative RMSE of L with the reference's own noise taken out.
 */
const DRIFT_DT = 1 / 15;
/** The bench scene with the cumulus's motion set (route `temporal`), and a still camera's frames on the 15 fps clock. */
const driftScene = (motion) => (temporal) => benchConfig(W, H, (raw) => { raw.medium.density.layers[0].motion = motion; return { temporal }; });
const driftClock = (config, frames, reads) => pathFrames(config, { frames, reads }).map((f) => ({ ...f, time: f.time * (DRIFT_DT / DT) }));

export async function layerDrift(lab, variants, weather = [40, 0]) {
  const drifting = driftScene({ weather }), driftFrames = driftClock(drifting(SPARSE), 160, [127, 159]);
  const dv = await lab.scenario('temporalSequence', { variants: variants.map((t) => drifting(t)), data: null, dt: DRIFT_DT, frames: driftFrames,
    reference: { config: drifting({ route: 'full', pixelJitter: 'stratified' }), offsets: OFFSETS } });
  return dv.runs.map((r) => rms(r.reads.map((x) => temporalError(x.out, x.ref, x.refNoise).Lcorrected)));
}

/**
 * The drift case's scene with the cumulus's noise riding its weather map (motion.shape = motion.detail = its
 * drift, world x on this Y-up slab): the cloud translates whole, nothing slides against the outline, so the
 * drift's count decay must change nothing. The shipped driftPixels and 1e6, 48 frames at 15 fps, read at the last.
 */
export async function riddenDrift(lab) {
  const ridden = driftScene({ weather: [40, 0], shape: [40, 0, 0], detail: [40, 0, 0] }), frames = driftClock(ridden(SPARSE), 48, [47]);
  const r = await lab.scenario('temporalSequence', { variants: [ridden(SPARSE), ridden({ ...SPARSE, driftPixels: 1e6 })], data: null, dt: DRIFT_DT, frames });
  const [a, b] = r.runs.map((x) => x.reads[0].out);
  let diff = 0; for (let i = 0; i < a.length; i++) diff = Math.max(diff, Math.abs(a[i] - b[i]));
  return diff;
}

/** The ablation table npm run bench:reprojection writes (validation/reprojection-ablations.js), when it has run. */
export const ABLATIONS_FILE = join(REPO_ROOT, 'validation', 'evidence', 'reprojection-ablations.json');

/**
 * The ablation table's shipped-route rows that disagree with this run's shipped route (sig() values:
 * the runs are deterministic, so any difference means the route changed and the bench is stale).
 * @param {{ rows: object[] }} bench reprojection-ablations.json @param {{ motion: number, drift: number }} now this run's sig() errors
 */
export function staleAblationRows(bench, now) {
  const shipped = (c) => bench.rows.find((r) => r.case === c && r.variant.endsWith('(shipped)'));
  return [[shipped(MOTION_CASE)?.relRmseL, now.motion], [shipped(DRIFT_CASE)?.relRmseLWithoutReferenceNoise, now.drift]].filter(([x, y]) => x !== y).length;
}

export async function runGates({ lab, log }) {
  const gates = [], rows = [], tables = [];
  const run = (temporal, frames, extra = {}) => lab.scenario('temporalSequence', { config: route(temporal), data: null, frames, reference: reference(), dt: DT, ...extra });
  const sparse = SPARSE;

  // The history fetch alone: the kernel's resample on the GPU against float64, every filter (history-resample.js).
  const resample = await historyResampleGates({ lab, log });
  gates.push(...resample.gates);

  log('  static convergence');
  // 256 frames: every pixel visited 16 times, one full cycle of its 4×4 sub-pixel positions.
  const stillReads = [15, 63, 255];
  const still = await run(sparse, pathFrames(route(sparse), { settle: 256, clock: false, reads: stillReads }));
  const stillErr = still.reads.map((r) => temporalError(r.out, r.ref, r.refNoise));
  stillErr.forEach((e, i) => rows.push({ case: `still, frame ${stillReads[i] + 1}`, variant: 'sparse ¼', relRmseL: sig(e.L), relRmseCover: sig(e.cover),
    referenceNoiseL: sig(e.refNoiseL), relRmseLWithoutReferenceNoise: sig(e.Lcorrected) }));
  const sErr = stillErr[stillErr.length - 1].L;
  gates.push(gate('static-converged', `relative RMSE of L after ${stillReads.at(-1) + 1} still frames vs the converged reference`, sErr, STATIC_BUDGET, sErr <= STATIC_BUDGET));
  const coverErr = stillErr[stillErr.length - 1].cover;
  gates.push(gate('static-converged-coverage', 'relative RMSE of 1 − T, same', coverErr, STATIC_BUDGET, coverErr <= STATIC_BUDGET));

  log('  motion path');
  // The ablations of lesson 08's choices (rays through pixel centres, the earlier clip width, the earlier
  // clip on every pixel, Lanczos-3) are reported, not gated: npm run bench:reprojection, its table below.
  const motionVariants = [[sparse, 'sparse ¼, reprojected'], [{ ...sparse, reprojection: false }, 'same-UV blend (wrong)']];
  const [m, sameUV] = (await motionPath(lab, motionVariants.map(([t]) => t))).map((x, i) => {
    rows.push({ case: MOTION_CASE, variant: motionVariants[i][1], relRmseL: sig(x.e), relRmseCover: sig(x.cover) });
    return x;
  });
  // Issue 10's motion gate: ≤ 2× the static budget over the path (the runs are deterministic, so the
  // value is the same every run; same-UV blending fails it below). And what reprojection must prove
  // whatever the budget: ≥ 3× below same-UV blending.
  rows.push({ case: 'motion path: budget ≤ ' + MOTION_BUDGET, variant: 'sparse ¼, reprojected', relRmseL: sig(m.e), met: m.e <= MOTION_BUDGET ? 'yes' : 'no' });
  gates.push(gate('motion-path-within-budget', `motion-path error: RMS over frames 40, 80 and 120 of the relative RMSE of L vs each frame's converged reference (budget ${MOTION_BUDGET}, 2× the static)`, m.e, MOTION_BUDGET, m.e <= MOTION_BUDGET));
  gates.push(gate('motion-path-beats-same-uv', 'motion-path error: same-UV ÷ reprojected (must be ≥ 3)', sameUV.e / m.e, 3, sameUV.e / m.e >= 3));
  gates.push(gate('motion-no-reset', 'history resets during ordinary motion (after the first frame)', m.r.info.resets - 1, 0, m.r.info.resets === 1));
  gates.push(gate('motion-same-uv-fails', 'same-UV blend: the motion-path error (must exceed the budget)', sameUV.e, MOTION_BUDGET, sameUV.e > MOTION_BUDGET));

  log('  occluder');
  // A dark box 150 m ahead crosses the view (≈ 3 px per frame) while the camera turns. Ghosts are the
  // pixels it uncovered this frame (box a frame ago, sky now) whose transmittance differs from the
  // converged reference by more than 0.2: stale history of the box's clear air left behind.
  const occFrames = () => {
    const f = pathFrames(route(sparse), { settle: 32, frames: 24, yawDeg: 0.25, dolly: 0, reads: [32 + 22, 32 + 23] });
    f.forEach((fr, k) => { const s = Math.max(0, k - 32); fr.box = [fr.position[0] + 150, fr.position[1] + 60, -40 + 4 * s]; });
    return f;
  };
  const occVariants = [[sparse, 'sparse ¼, reprojected + depth rejection'], [{ ...sparse, reprojection: false }, 'same-UV blend (wrong)'], [{ ...sparse, depthTolerance: 1e6 }, 'no depth rejection (wrong)']];
  const ov = await lab.scenario('temporalSequence', { variants: occVariants.map(([t]) => route(t)), data: null, reference: { ...reference(), offsets: 16 }, dt: DT, frames: occFrames(), box: [10, 60, 20] });
  const onBox = ov.runs[0].reads.map((r) => r.lnEnd.map((v) => v < Math.log(1000)));   // the box a frame ago, and now
  const uncovered = onBox[0].map((was, i) => was && !onBox[1][i]);
  const uncoveredCount = uncovered.filter(Boolean).length;
  const GHOST_LIMIT = Math.round(0.02 * uncoveredCount);    // 2 % of the uncovered pixels
  const [g, gs, gd] = ov.runs.map((r, v) => {
    const rd = r.reads[1];
    let ghost = 0, dis = 0;
    for (let i = 0; i < W * H; i++) if (uncovered[i]) {
      if (rd.reasons && HISTORY_REASONS[rd.reasons[i]] === 'disoccluded') dis++;
      if (Math.abs(rd.out[4 * i + 3] - rd.ref[4 * i + 3]) > 0.2) ghost++;
    }
    rows.push({ case: `occluder crossing: the ${uncoveredCount} pixels it uncovered this frame`, variant: occVariants[v][1], ghostPixels: ghost, rejectedAsDisoccluded: dis, relRmseL: sig(temporalError(rd.out, rd.ref).L) });
    return { ghost, dis };
  });
  gates.push(gate('occluder-uncovered-pixels', 'pixels the occluder uncovered this frame (must be > 20)', uncoveredCount, 20, uncoveredCount > 20));
  gates.push(gate('occluder-ghosts', `ghosts one frame after disocclusion: uncovered pixels with |T − T_ref| > 0.2 (limit 2 % of ${uncoveredCount})`, g.ghost, GHOST_LIMIT, g.ghost <= GHOST_LIMIT));
  gates.push(gate('occluder-no-depth-rejection-fails', 'no depth rejection: ghost pixels (must exceed the limit)', gd.ghost, GHOST_LIMIT, gd.ghost > GHOST_LIMIT));
  // Same-UV blending keeps the depth test, which alone catches a disocclusion: it fails the motion gate, not this one (reported).
  rows.push({ case: 'occluder: same-UV keeps the depth test', variant: 'same-UV blend', ghostPixels: gs.ghost, note: 'a disocclusion is caught by the ray-end test alone; same-UV fails the motion gate' });

  log('  a layer drifting relative to the air');
  // The wrong variant reprojects with the common advection only (temporal.layerMotion false).
  // The second wrong variant keeps the history's count when the drift slides the detail inside the layer's outline (driftPixels 1e6).
  const driftVariants = [[sparse, 'sparse ¼, each layer reprojected with its own drift'], [{ ...sparse, layerMotion: false }, 'common advection only (wrong)'],
    [{ ...sparse, driftPixels: 1e6 }, 'no count decay for the drift (wrong; the earlier default)']];
  const [dOwn, dCommon, dKept] = (await layerDrift(lab, driftVariants.map(([t]) => t))).map((e, i) => {
    rows.push({ case: DRIFT_CASE, variant: driftVariants[i][1], relRmseLWithoutReferenceNoise: sig(e) });
    return e;
  });
  // Gated: the direction (a wrong sign or a wrong layer would make it no better than the wind alone).
  // The budget is the aim, reported: the first run measured 0.149 (common advection only 0.204).
  rows.push({ case: 'layer drift: aim ≤ ' + MOTION_BUDGET, variant: driftVariants[0][1], relRmseLWithoutReferenceNoise: sig(dOwn), met: dOwn <= MOTION_BUDGET ? 'yes' : 'no' });
  gates.push(gate('layer-drift-beats-common-advection', 'layer drifting relative to the air: error with the common advection only ÷ with each layer\'s own drift (must be > 1)', dCommon / dOwn, 1, dCommon / dOwn > 1));
  // And where nothing slides it must do nothing: bit for bit (in the scene above the same two differ, by the ratio below).
  const ridden = await riddenDrift(lab);
  gates.push(gate('layer-drift-noise-riding-its-weather-unchanged', 'noise riding its layer\'s weather map (nothing slides): max |Δ| between driftPixels 0.25 and 1e6 after 48 frames', ridden, 0, ridden === 0));
  gates.push(gate('layer-drift-decay-beats-kept-count', 'layer drifting relative to the air: error with the count kept as the detail slides (driftPixels 1e6) ÷ shipped (must be > 1)', dKept / dOwn, 1, dKept / dOwn > 1));

  log('  camera cut, NaN');
  // A cut at frame 20: the frame after it equals a node that never had history, bit for bit.
  const cutFrames = pathFrames(route(sparse), { settle: 24, clock: false, reads: [20] });
  const far = { position: [4000, 500, 3000], target: [4848.05, 1029.92, 3000] };
  for (let k = 20; k < 24; k++) Object.assign(cutFrames[k], far);
  const cut = await lab.scenario('temporalSequence', { config: route(sparse), data: null, frames: cutFrames, dt: DT });
  const fresh = await lab.scenario('temporalSequence', { config: route(sparse), data: null, frames: [{ ...cutFrames[20] }], dt: DT });
  let cutDiff = 0; for (let i = 0; i < cut.reads[0].out.length; i++) cutDiff = Math.max(cutDiff, Math.abs(cut.reads[0].out[i] - fresh.reads[0].out[i]));
  gates.push(gate('camera-cut-resets', 'max |Δ| between the frame after a 5 km teleport and a no-history render of it', cutDiff, 0, cutDiff === 0, `reset cause: ${cut.reads[0].lastReset?.cause}`));
  const keep = await lab.scenario('temporalSequence', { config: route({ ...sparse, teleportDistance: 1e9 }), data: null, frames: cutFrames, dt: DT });
  let keepDiff = 0; for (let i = 0; i < keep.reads[0].out.length; i++) keepDiff = Math.max(keepDiff, Math.abs(keep.reads[0].out[i] - fresh.reads[0].out[i]));
  gates.push(gate('camera-cut-kept-history-differs', 'without the reset (teleport limit 1e9 m): max |Δ| (must exceed 0.05)', keepDiff, 0.05, keepDiff > 0.05));

  const nanFrames = pathFrames(route(sparse), { settle: 48, clock: false, reads: [20, 21, 47] });
  nanFrames[20].nan = true;
  const nan = await lab.scenario('temporalSequence', { config: route(sparse), data: null, frames: nanFrames, dt: DT });
  const clean = await lab.scenario('temporalSequence', { config: route(sparse), data: null, frames: pathFrames(route(sparse), { settle: 48, clock: false, reads: [20, 21, 47] }), dt: DT });
  const nanAfter = nan.reads.reduce((s, r) => s + nonFinite(r.out), 0);
  const drift = temporalError(nan.reads[2].out, clean.reads[2].out).L;   // one lost sample per pixel of the poisoned frame, nothing more
  gates.push(gate('nan-was-injected', 'non-finite texels in the marched samples of the poisoned frame (must be > 0)', nan.reads[0].latticeNonFinite, 1, nan.reads[0].latticeNonFinite >= 1));
  gates.push(gate('nan-never-in-history', 'non-finite texels in the output on the poisoned frame, the next and 27 later', nanAfter, 0, nanAfter === 0));
  gates.push(gate('nan-does-not-persist', 'relative RMSE of L at frame 48 vs a run without the NaN frame', drift, 0.05, drift <= 0.05));
  tables.push({ title: 'Temporal reprojection (sparse route at ¼, 192×112, errors vs each frame\'s converged reference)', rows }, ...resample.tables);
  // The ablations (npm run bench:reprojection, not rerun here: about 9 min on SwiftShader): its table, and
  // a check that it is current: its own run of the shipped route must give this run's numbers (the runs
  // are deterministic), or the route changed since and the bench must be rerun.
  const b = existsSync(ABLATIONS_FILE) ? JSON.parse(readFileSync(ABLATIONS_FILE, 'utf8')) : { rows: [] };
  const stale = staleAblationRows(b, { motion: sig(m.e), drift: sig(dOwn) });
  gates.push(gate('ablation-table-current', 'shipped-route rows of the ablation table (motion, layer drift) that differ from this run\'s', stale, 0, stale === 0, stale ? 'rerun npm run bench:reprojection' : undefined));
  if (b.command) tables.push({ title: `Ablations of lesson 08's choices (${b.command}, ${b.generatedAt.slice(0, 10)}; same fixture, path and reference as the first table's motion and drift rows)`, rows: b.rows });
  return { gates, tables };
}
