// Lesson 09 gates: the clouds under a host TAA. three's TRAANode jitters the camera by a whole-frame
// view offset (camera.setViewOffset with Halton (2, 3) offsets in [−½, ½) px) before the render
// pipeline, so the clouds node sees a jittered projection every frame. The node takes it out
// (temporal.hostJitter "remove", state/hostJitter.js); the wrong variant ("follow") reprojects its
// history by the jitter's change every frame, as if the camera moved. The pipeline runs the real
// TRAANode (CloudFrame hostTAA); the wrong variant's error is measured with the same offsets applied
// as view offsets, so that its reference can be jittered as its read frame is.
import { gate, sig } from './common.js';
import { benchConfig, pathFrames, temporalError, DT } from './temporal-common.js';

export const SIZE = [96, 56];
const STILL = 256, OFFSETS = 32;
/** The radical inverse in base b of i (Halton): TRAANode's jitter sequence, here regenerated. */
const halton = (i, b) => { let f = 1, r = 0; while (i > 0) { f /= b; r += f * (i % b); i = Math.floor(i / b); } return r; };
/** TRAANode's jitter offsets in pixels (Halton (2, 3) of 1…32, less ½); it cycles through the first 31. */
export const JITTER = Array.from({ length: 32 }, (_, k) => [halton(k + 1, 2) - 0.5, halton(k + 1, 3) - 0.5]);

export async function hostJitterGates({ lab, log }) {
  const [W, H] = SIZE, gates = [], rows = [];
  const cfg = (hostJitter, route = { route: 'sparse', scale: 4 }) => benchConfig(W, H, () => ({ temporal: { ...route, hostJitter } }));
  const still = pathFrames(cfg('remove'), { settle: STILL, clock: false, reads: [STILL - 1] });
  const reference = (hostJitter) => ({ config: cfg(hostJitter, { route: 'full', pixelJitter: 'stratified' }), offsets: OFFSETS });
  const seq = (a) => lab.scenario('temporalSequence', { data: null, dt: DT, ...a });
  log(`  host TAA: three's TRAANode after the clouds (${W}×${H}, ${STILL} still frames)`);
  // three's TRAANode in the pipeline (CloudFrame hostTAA): the shipped node and the wrong variant; and the node with no TAA.
  const taa = await seq({ variants: [cfg('remove'), cfg('follow')], hostTAA: [true, true], frames: still, reference: reference('remove') });
  // three r185's TRAANode leaves camera.aspect NaN on its first frame, which the node skips (lastSkip): the
  // run with no TAA then starts a frame later to match.
  const skips = taa.runs[0].info.skippedFrames, skippedFirst = skips === 1 && taa.runs[0].info.lastSkipDispatches === 0;
  const plain = await seq({ config: cfg('remove'), frames: skippedFirst ? still.slice(1) : still });
  // The wrong variant judged fairly: TRAANode's offsets as view offsets, against a reference jittered as its read frame is.
  const jittered = still.map((f, k) => ({ ...f, viewOffset: [W, H, ...JITTER[k % (JITTER.length - 1)]] }));
  const followed = await seq({ config: cfg('follow'), frames: jittered, reference: reference('follow') });
  const maxAbs = (a, b) => { let d = 0; for (let i = 0; i < a.length; i++) d = Math.max(d, Math.abs(a[i] - b[i])); return d; };
  const [removedRun, followedRun] = taa.runs.map((r) => r.reads[0]), P = plain.reads[0].out;
  // TRAANode's first frame as view offsets (no frame size: camera.aspect NaN), read as the app shows it, after the
  // composite and the output transform: the skipped frame must show the scene, not the zeroed target (T = 0: black).
  const firstFrames = jittered.slice(0, 2).map((f, k) => ({ ...f, read: k === 0, readFinal: k === 0, ...(k === 0 ? { viewOffset: [null, null, 0, JITTER[0][1]] } : {}) }));
  // The wrong variant beside it: the zeroed target shown instead of no cloud (zeroedFirst, a harness fault).
  const firstRun = await seq({ variants: [cfg('remove'), cfg('remove')], zeroedFirst: [false, true], frames: firstFrames });
  const darkestOf = (fin) => { let d = Infinity; for (let i = 0; i < fin.length; i += 4) d = Math.min(d, 0.2126 * fin[i] + 0.7152 * fin[i + 1] + 0.0722 * fin[i + 2]); return d; };
  const [darkest, darkestZeroed] = firstRun.runs.map((r) => darkestOf(r.reads[0].final));
  const dRemoved = maxAbs(removedRun.out, P), dFollowed = maxAbs(followedRun.out, P);
  const eRemoved = temporalError(removedRun.out, removedRun.ref, removedRun.refNoise), eFollowed = temporalError(followed.reads[0].out, followed.reads[0].ref, followed.reads[0].refNoise);
  const CASE = `still camera, TRAANode after the clouds, frame ${STILL}`;
  rows.push({ case: CASE, variant: 'hostJitter "remove" (shipped)', skippedFrames: taa.runs[0].info.skippedFrames, lastSkip: taa.runs[0].info.lastSkip, maxAbsVsNoTAA: dRemoved, relRmseL: sig(eRemoved.L), relRmseLWithoutReferenceNoise: sig(eRemoved.Lcorrected) });
  rows.push({ case: CASE, variant: 'hostJitter "follow" (wrong)', maxAbsVsNoTAA: sig(dFollowed) });
  rows.push({ case: `still camera, TRAANode's offsets as view offsets, frame ${STILL}`, variant: 'hostJitter "follow" (wrong), against a reference jittered as its read frame', relRmseL: sig(eFollowed.L), relRmseLWithoutReferenceNoise: sig(eFollowed.Lcorrected) });
  gates.push(gate('traa-clouds-equal-no-taa', `max |Δ| of the clouds' output (sky.outputTarget) with three's TRAANode after them and with no TAA, ${W}×${H} after ${STILL} still frames`, dRemoved, 0, dRemoved === 0));
  gates.push(gate('traa-skips-at-most-the-first-frame', `frames the node skipped under TRAANode: at most one, before its first march (r185's first frame has camera.aspect NaN; lastSkip "${taa.runs[0].info.lastSkip}")`, skips, 1, skips === 0 || skippedFirst));
  gates.push(gate('traa-first-frame-not-black', `TRAANode's first frame (camera.aspect NaN) as shown after the composite and output transform: its darkest pixel's luminance (skipped frames ${firstRun.runs[0].info.skippedFrames}; the zeroed target would show black)`, darkest, 0.01, darkest > 0.01));
  gates.push(gate('traa-first-frame-zeroed-is-black', `wrong variant: the same frame showing the zeroed target instead of no cloud (skipped frames ${firstRun.runs[1].info.skippedFrames}; must be ≤ 0.01: the gate above can fail)`, darkestZeroed, 0.01, darkestZeroed <= 0.01 && firstRun.runs[1].info.skippedFrames === 1));
  gates.push(gate('traa-jitter-reaches-the-camera', 'wrong variant ("follow"): the same difference (must exceed 0.05: TRAANode does jitter the camera the node reads)', dFollowed, 0.05, dFollowed > 0.05));
  gates.push(gate('traa-clouds-within-budget', 'relative RMSE of L of the clouds under TRAANode vs the converged reference (the default route\'s 4 % static budget)', eRemoved.Lcorrected, 0.04, eRemoved.Lcorrected <= 0.04));
  gates.push(gate('host-jitter-followed-misses-budget', 'wrong variant ("follow") under TRAANode\'s offsets, against a reference jittered as its read frame (must exceed 4 %)', eFollowed.Lcorrected, 0.04, eFollowed.Lcorrected > 0.04));
  return { gates, tables: [{ title: `The clouds under a host TAA (bench scene, sparse ¼, ${W}×${H}, still camera; three's TRAANode after sky.over, and its Halton offsets as camera view offsets)`, rows }] };
}
