#!/usr/bin/env node
// npm run bench:transport — what the history loses by being carried (lesson 10, "What is left").
// The ultra tier on the bench scene at 64×36, camera still, read after 32 still frames + 120 frames of
// the clock alone (20 m/s of wind) and of nothing moving, against the
// tier's own converged image of that frame (the full route, 4×4 stratified sub-pixel positions × blue-noise
// offsets, 32 frames averaged): so a row's error is the temporal route's alone, not its march's.
// Variants run interleaved in the same frames: shipped (Keys' six-point cubic resampling), Catmull–Rom
// (the earlier default), no reprojection (same-UV blend), Lanczos-3 resampling, count decay over ¼ px (motionPixels 0.25; shipped 2 px when it ran, now 3.7° of view, 2.01 px here), response
// times 1 s and ¼ s (shipped 2 s), the cardinal cubic spline over 6 taps (linear exact) and over 8 (cubic exact). `lag`: the output of the last frame against the converged images
// 0, 8, 15, 30 and 60 frames earlier — an output that matches an earlier image better lags the clouds.
// `dispersion`: the closed-form frequency response of one resample at fraction f of each filter — how fast
// it carries a sinusoid of ω rad/px (1 is exact) and its gain — from the filters' textbook weights
// (validation/resample-response.js).
// Then each filter over whole motion paths: ultra on the bench path at 64×36 against the tiers' converged
// reference, and lesson 08's 192×112 fixture (the ¼ sparse route) as its motion gate reads it.
// Writes validation/evidence/history-transport.json. SwiftShader: ≈ 17 min.
import { writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { openLab, REPO_ROOT } from './harness.js';
import { benchConfig, pathFrames, temporalError, rms, DT, LANCZOS_HISTORY, patchTemporal } from './gates/temporal-common.js';
import { tierConfig, referenceConfig, TIER_FIXTURES } from './tier-measure.js';
import { dispersionTable } from './resample-response.js';
import { TIER_SHADOW } from '../examples/webgpu-weather-volume-clouds/config/index.js';

const TIER = 'ultra', FIXTURE = 'bench', W = 64, H = 36, OFFSETS = 32, SETTLE = 32, FRAMES = 120;
const LAGS = [60, 30, 15, 8, 0];
const PATHS = { none: { clock: false }, clock: {} };
const VARIANTS = { shipped: {}, catmullRom: { historyFilter: 'catmullRom' }, sameUV: { reprojection: false }, lanczos3: LANCZOS_HISTORY, countDecayQuarterPx: { motionPixels: 0.25 }, responseTime1s: { responseTime: 1 }, responseTimeQuarterS: { responseTime: 0.25 },
  cardinal6: { historyFilter: 'cardinal6' }, cardinal8: { historyFilter: 'cardinal8' } };

const dispersion = dispersionTable();

const lab = await openLab();
const t0 = Date.now(), rows = [];
try {
  const base = tierConfig(TIER, FIXTURE, W, H);
  // The tier's own march, converged: every pixel every frame, 4×4 stratified sub-pixel positions.
  const own = benchConfig(W, H, (raw) => ({ ...TIER_FIXTURES[FIXTURE].patch(raw), quality: TIER, temporal: { route: 'full', pixelJitter: 'stratified' }, shadow: { ...TIER_SHADOW[TIER] } }));
  const configs = Object.values(VARIANTS).map((v) => ({ ...structuredClone(base), temporal: patchTemporal(base.temporal, v) }));
  for (const [path, p] of Object.entries(PATHS)) {
    const last = SETTLE + FRAMES - 1, reads = path === 'clock' ? LAGS.map((k) => last - k) : [last];
    console.log(`[transport] ${TIER} ${W}×${H} ${path}: ${Object.keys(VARIANTS).join(', ')}`);
    const r = await lab.scenario('temporalSequence', { variants: configs, data: null, frames: pathFrames(base, { settle: SETTLE, frames: FRAMES, ...p, reads }), reference: { config: own, offsets: OFFSETS }, dt: DT });
    r.runs.forEach((run, i) => {
      const rd = run.reads.at(-1), e = temporalError(rd.out, rd.ref, rd.refNoise);
      const row = { tier: TIER, width: W, height: H, path, variant: Object.keys(VARIANTS)[i], relRmse: +e.Lcorrected.toFixed(4), referenceNoise: +e.refNoiseL.toFixed(4) };
      if (path === 'clock') row.lag = Object.fromEntries(run.reads.map((a, j) => [LAGS[j], +temporalError(rd.out, a.ref, a.refNoise).Lcorrected.toFixed(4)]));
      rows.push(row);
      console.log(JSON.stringify(row));
    });
  }
  // The filters over whole motion paths (the camera turning and moving, the clock running), each against its
  // scene's converged reference: ultra on the bench path at 64×36 (tier-motion.js' read), and lesson 08's
  // 192×112 fixture (the ¼ sparse route of the bench scene, its motion gate's path and reads).
  const FILTER_ROWS = { catmullRom: { historyFilter: 'catmullRom' }, keys6: { historyFilter: 'keys6' }, lanczos3: LANCZOS_HISTORY, cardinal6: { historyFilter: 'cardinal6' }, cardinal8: { historyFilter: 'cardinal8' } };
  const ultra = Object.values(FILTER_ROWS).map((v) => ({ ...structuredClone(base), temporal: patchTemporal(base.temporal, v) }));
  console.log(`[transport] ${TIER} ${W}×${H} whole path: ${Object.keys(FILTER_ROWS).join(', ')}`);
  const u = await lab.scenario('temporalSequence', { variants: ultra, data: null, dt: DT, reference: { config: referenceConfig(FIXTURE, W, H), offsets: OFFSETS },
    frames: pathFrames(base, { settle: SETTLE, frames: FRAMES, yawDeg: 0.25, dolly: 1, reads: [SETTLE + FRAMES - 1] }) });
  u.runs.forEach((run, i) => { const rd = run.reads[0]; rows.push({ tier: TIER, width: W, height: H, path: 'all', variant: Object.keys(FILTER_ROWS)[i], relRmse: +temporalError(rd.out, rd.ref, rd.refNoise).Lcorrected.toFixed(4), reference: 'converged (tier-measure.js)' }); console.log(JSON.stringify(rows.at(-1))); });
  const [LW, LH] = [192, 112], l08 = (t) => benchConfig(LW, LH, () => ({ temporal: { route: 'sparse', scale: 4, ...t } }));
  console.log(`[transport] lesson 08 fixture ${LW}×${LH}: ${Object.keys(FILTER_ROWS).join(', ')}`);
  const l = await lab.scenario('temporalSequence', { variants: Object.values(FILTER_ROWS).map(l08), data: null, dt: DT, reference: { config: benchConfig(LW, LH, () => ({ temporal: { route: 'full', pixelJitter: 'stratified' } })), offsets: OFFSETS },
    frames: pathFrames(l08({}), { settle: 64, frames: 120, yawDeg: 0.25, dolly: 1, reads: [64 + 39, 64 + 79, 64 + 119] }) });
  l.runs.forEach((run, i) => { rows.push({ tier: 'lesson 08 (sparse ¼, config march)', width: LW, height: LH, path: 'all (RMS of 3 reads, as lesson 08)', variant: Object.keys(FILTER_ROWS)[i], relRmse: +rms(run.reads.map((x) => temporalError(x.out, x.ref).L)).toFixed(4) }); console.log(JSON.stringify(rows.at(-1))); });
} finally { await lab.close(); }
const out = { command: 'npm run bench:transport', generatedAt: new Date().toISOString(), tier: TIER, fixture: FIXTURE,
  method: `validation/history-transport.js: the ${TIER} tier (shipped settings, tier-measure.js) on the ${FIXTURE} scene at ${W}×${H}, camera still, read after ${SETTLE} still frames + ${FRAMES} frames of the clock alone (20 m/s wind) or of nothing moving, against the tier's own converged image of that frame (route full, stratified sub-pixel positions, ${OFFSETS} offsets; its noise taken out); variants interleaved in the same frames. lag[k]: the last frame's output against the converged image k frames earlier. dispersion: closed-form response of one resample at fraction f (speed: carried ÷ true shift of a sinusoid of ω rad/px; gain: its amplitude factor; maxGain over ω ∈ (0, π]).`,
  paths: PATHS, variants: VARIANTS, rows, dispersion, durationS: Math.round((Date.now() - t0) / 1000) };
writeFileSync(join(REPO_ROOT, 'validation', 'evidence', 'history-transport.json'), JSON.stringify(out, null, 1) + '\n');
console.log(`[transport] wrote validation/evidence/history-transport.json (${out.durationS} s)`);
