#!/usr/bin/env node
// npm run bench:tier-motion — where the tiers' motion error comes from (lesson 10, "What is left").
// The default tier on the bench scene (tier-measure.js: shipped settings, the converged reference),
// read after 32 still frames + 120 frames of one part of lesson 08's motion path at a time: nothing,
// the clock only (20 m/s of wind), the yaw only (0.25°/frame), the dolly only (1 m/frame), all three;
// each with the shipped temporal settings and variants run interleaved in the same frames: no count
// decay with reprojection distance (motionPixels 1e6), no variance clip (clipGamma 1e6), the earlier
// default's clip on every pixel (clipPixels "all"; shipped: only the pixels marched this frame),
// Lanczos-3 resampling (historyFilter), Lanczos-3 with the clip on every pixel, and Catmull–Rom
// (the filter every tier shipped before Keys' six-point cubic; the committed file predates the switch, so its
// "shipped" default rows are Catmull–Rom and its keys6 rows what ships now). Then the whole path at twice the size:
// shipped, the earlier clip, Lanczos-3 and Catmull–Rom; and the ultra and high tiers over the whole path at both sizes,
// shipped (Keys' cubic) and with Catmull–Rom history (their earlier filter). Every row also gives the error's scale: the relative RMSE with both
// images 3×3-box filtered (what is left coarser than a pixel's neighbourhood) and against the reference
// blurred by a Gaussian of ½ px (lower than the plain error where the image is a blurred copy of it).
// Writes validation/evidence/tier-motion.json. SwiftShader: ≈ 34 min.
import { writeFileSync, readFileSync, existsSync } from 'node:fs';
import { join } from 'node:path';
import { openLab, REPO_ROOT } from './harness.js';
import { tierConfig, referenceConfig } from './tier-measure.js';
import { pathFrames, temporalError, DT, CLIP_ALL, LANCZOS_HISTORY, patchTemporal } from './gates/temporal-common.js';
import { relativeRmse, splitRadianceT, filteredRgb } from './metrics.js';

const TIER = 'default', FIXTURE = 'bench', OFFSETS = 32, SETTLE = 32, FRAMES = 120;
const PATHS = { none: { clock: false }, clock: {}, yaw: { yawDeg: 0.25, clock: false }, dolly: { dolly: 1, clock: false }, all: { yawDeg: 0.25, dolly: 1 } };
const VARIANTS = { shipped: {}, noCountDecay: { motionPixels: 1e6 }, noClip: { clipGamma: 1e6 }, clipAll: CLIP_ALL, lanczos3: LANCZOS_HISTORY, lanczos3ClipAll: { ...LANCZOS_HISTORY, ...CLIP_ALL },
  keys6: { historyFilter: 'keys6' }, catmullRom: { historyFilter: 'catmullRom' } };
const RUNS = [{ tier: TIER, size: [64, 36], paths: Object.keys(PATHS), variants: ['shipped', 'noCountDecay', 'noClip', 'clipAll', 'lanczos3', 'lanczos3ClipAll', 'catmullRom'] }, { tier: TIER, size: [128, 72], paths: ['none', 'all'], variants: ['shipped', 'clipAll', 'lanczos3', 'catmullRom'] },
  ...[[64, 36], [128, 72]].flatMap((size) => ['ultra', 'high'].map((tier) => ({ tier, size, paths: ['all'], variants: ['shipped', 'catmullRom'] })))];
/** The error's scale at one read (the table's last two columns). */
function errorScale(out, ref, W, H) {
  const A = splitRadianceT(out).L, B = splitRadianceT(ref).L;
  return { relRmseBox3: +relativeRmse(filteredRgb(A, W, H, { box: 1 }), filteredRgb(B, W, H, { box: 1 })).toFixed(4),
    relRmseVsBlurredReference: +relativeRmse(A, filteredRgb(B, W, H, { sigma: 0.5 })).toFixed(4) };
}

// --scaling: the motion error's dependence on the image size. The ultra, high and default tiers at
// 256×144 (4× the tiers bench's 64×36 in each axis) on the bench scene, still and over the whole path,
// shipped settings, run as variants of one sequence (one converged reference for all three). Writes
// validation/evidence/tier-motion-scaling.json and leaves tier-motion.json as it is.
const SCALING = process.argv.includes('--scaling'), SCALING_SIZE = [256, 144], SCALING_TIERS = ['ultra', 'high', 'default'];
if (SCALING) {
  const [W, H] = SCALING_SIZE, lab = await openLab(), t0 = Date.now(), rows = [];
  try {
    const configs = SCALING_TIERS.map((t) => tierConfig(t, FIXTURE, W, H)), reference = { config: referenceConfig(FIXTURE, W, H), offsets: OFFSETS };
    for (const path of ['none', 'all']) {
      console.log(`[tier-motion --scaling] ${SCALING_TIERS.join(', ')} ${W}×${H} ${path}`);
      const frames = pathFrames(configs[0], { settle: SETTLE, frames: FRAMES, ...PATHS[path], reads: [SETTLE + FRAMES - 1] });
      const r = await lab.scenario('temporalSequence', { variants: configs, data: null, frames, reference, dt: DT });
      r.runs.forEach((run, i) => {
        const rd = run.reads[0], e = temporalError(rd.out, rd.ref, rd.refNoise);
        rows.push({ tier: SCALING_TIERS[i], width: W, height: H, path, variant: 'shipped', relRmse: +e.Lcorrected.toFixed(4), relRmseRaw: +e.L.toFixed(4), referenceNoise: +e.refNoiseL.toFixed(4), ...errorScale(rd.out, rd.ref, W, H) });
        console.log(JSON.stringify(rows.at(-1)));
      });
    }
  } finally { await lab.close(); }
  const out = { command: 'npm run bench:tier-motion -- --scaling', generatedAt: new Date().toISOString(), fixture: FIXTURE,
    method: `validation/tier-motion.js --scaling: the ${SCALING_TIERS.join(', ')} tiers at their shipped settings on the ${FIXTURE} scene at ${W}×${H}, read after ${SETTLE} still frames + ${FRAMES} frames of nothing (still) or of the whole motion path (clock 20 m/s wind, yaw 0.25°/frame, dolly 1 m/frame), run as variants of one sequence, against the converged reference of that frame (${OFFSETS} offsets, its own noise taken out). The 64×36 and 128×72 rows of the same path: tier-motion.json.`,
    paths: { none: PATHS.none, all: PATHS.all }, rows, durationS: Math.round((Date.now() - t0) / 1000) };
  writeFileSync(join(REPO_ROOT, 'validation', 'evidence', 'tier-motion-scaling.json'), JSON.stringify(out, null, 1) + '\n');
  console.log(`[tier-motion --scaling] wrote validation/evidence/tier-motion-scaling.json (${out.durationS} s)`);
  process.exit(0);
}

// --floor: what set the ultra tier's motion floor (≈ 5 % at 128×72 and 256×144 with the count decay over 2 px,
// flat in the image size): the decay's length, whose best value in pixels grows with the image.
// Ultra at 128×72 on the bench scene over the whole path, variants run in the same frames: the count decay
// over 2 px (shipped until its length became an angle, motionDegrees 3.7); its sun and column samples at
// their midpoints (march.lightOffset "fixed"); the count decay over 1 px, over 4 px and none; and the full
// route (every pixel marched every frame, no history: the error of one frame's samples). Still: 2 px and
// the full route. Writes validation/evidence/tier-motion-floor.json.
// --size=W×H, --tier=… and --variants=a,b (the whole path only) run another part of the same table; rows already in the file
// for other sizes, tiers or variants are kept.
const arg = (k) => process.argv.find((a) => a.startsWith(`--${k}=`))?.slice(k.length + 3);
const FLOOR = process.argv.includes('--floor'), FLOOR_TIER = arg('tier') ?? 'ultra', FLOOR_SIZE = (arg('size') ?? '128x72').split(/[x×]/).map(Number);
const FLOOR_VARIANTS = { shipped: {}, countDecay2px: { temporal: { motionPixels: 2 } }, lightFixed: { march: { lightOffset: 'fixed' } }, countDecay1px: { temporal: { motionPixels: 1 } }, countDecay4px: { temporal: { motionPixels: 4 } },
  countDecay8px: { temporal: { motionPixels: 8 } }, countDecay4pxLightFixed: { march: { lightOffset: 'fixed' }, temporal: { motionPixels: 4 } },
  noCountDecay: { temporal: { motionPixels: 1e6 } }, fullRoute: { temporal: { route: 'full' } },
  catmullRom: { temporal: { historyFilter: 'catmullRom' } }, keys6: { temporal: { historyFilter: 'keys6' } },
  keys6Degrees: { temporal: { historyFilter: 'keys6', motionDegrees: 3.7 } } };
const FLOOR_RUNS = arg('variants') ? [{ path: 'all', variants: arg('variants').split(',') }]
  : [{ path: 'all', variants: ['countDecay2px', 'lightFixed', 'countDecay1px', 'countDecay4px', 'noCountDecay', 'fullRoute'] }, { path: 'none', variants: ['countDecay2px', 'fullRoute'] }];
for (const { variants } of FLOOR_RUNS) for (const v of variants) if (!(v in FLOOR_VARIANTS)) throw new Error(`--variants: "${v}" is not one of ${Object.keys(FLOOR_VARIANTS).join(', ')}`);
if (FLOOR) {
  const [W, H] = FLOOR_SIZE, lab = await openLab(), t0 = Date.now(), rows = [];
  try {
    const base = tierConfig(FLOOR_TIER, FIXTURE, W, H), reference = { config: referenceConfig(FIXTURE, W, H), offsets: OFFSETS };
    for (const { path, variants } of FLOOR_RUNS) {
      const configs = variants.map((v) => { const c = structuredClone(base), d = FLOOR_VARIANTS[v];
        return { ...c, march: { ...c.march, ...d.march }, temporal: patchTemporal(c.temporal, d.temporal) }; });
      console.log(`[tier-motion --floor] ${FLOOR_TIER} ${W}×${H} ${path}: ${variants.join(', ')}`);
      const frames = pathFrames(base, { settle: SETTLE, frames: FRAMES, ...PATHS[path], reads: [SETTLE + FRAMES - 1] });
      const r = await lab.scenario('temporalSequence', { variants: configs, data: null, frames, reference, dt: DT });
      r.runs.forEach((run, i) => {
        const rd = run.reads[0], e = temporalError(rd.out, rd.ref, rd.refNoise);
        rows.push({ tier: FLOOR_TIER, width: W, height: H, path, variant: variants[i], relRmse: +e.Lcorrected.toFixed(4), relRmseRaw: +e.L.toFixed(4), referenceNoise: +e.refNoiseL.toFixed(4), ...errorScale(rd.out, rd.ref, W, H) });
        console.log(JSON.stringify(rows.at(-1)));
      });
    }
  } finally { await lab.close(); }
  const file = join(REPO_ROOT, 'validation', 'evidence', 'tier-motion-floor.json'), key = (r) => [r.tier, r.width, r.height, r.path, r.variant].join();
  const earlier = existsSync(file) ? JSON.parse(readFileSync(file, 'utf8')) : { rows: [], runs: [] }, now = new Set(rows.map(key));
  const out = { command: 'npm run bench:tier-motion -- --floor [--tier=… --size=W×H --variants=…]', generatedAt: new Date().toISOString(), fixture: FIXTURE,
    method: `validation/tier-motion.js --floor: a tier on the ${FIXTURE} scene, read after ${SETTLE} still frames + ${FRAMES} frames of the whole motion path (or of nothing), variants of one size run in the same frames, against the converged reference of that frame (${OFFSETS} offsets, its own noise taken out).`,
    ...(earlier.note ? { note: earlier.note } : {}), variants: FLOOR_VARIANTS, rows: [...earlier.rows.filter((r) => !now.has(key(r))), ...rows],
    runs: [...(earlier.runs ?? []), { tier: FLOOR_TIER, width: W, height: H, variants: FLOOR_RUNS, at: new Date().toISOString(), durationS: Math.round((Date.now() - t0) / 1000) }] };
  writeFileSync(file, JSON.stringify(out, null, 1) + '\n');
  console.log(`[tier-motion --floor] wrote validation/evidence/tier-motion-floor.json (${out.runs.at(-1).durationS} s)`);
  process.exit(0);
}

const lab = await openLab();
const t0 = Date.now(), rows = [];
try {
  for (const { tier, size: [W, H], paths, variants } of RUNS) {
    const base = tierConfig(tier, FIXTURE, W, H), reference = { config: referenceConfig(FIXTURE, W, H), offsets: OFFSETS };
    const configs = variants.map((v) => ({ ...structuredClone(base), temporal: patchTemporal(base.temporal, VARIANTS[v]) }));
    for (const path of paths) {
      console.log(`[tier-motion] ${tier} ${W}×${H} ${path}: ${variants.join(', ')}`);
      const frames = pathFrames(base, { settle: SETTLE, frames: FRAMES, ...PATHS[path], reads: [SETTLE + FRAMES - 1] });
      const r = await lab.scenario('temporalSequence', { variants: configs, data: null, frames, reference, dt: DT });
      r.runs.forEach((run, i) => {
        const rd = run.reads[0], e = temporalError(rd.out, rd.ref, rd.refNoise);
        const reasons = {}; for (const x of rd.reasons ?? []) reasons[x] = (reasons[x] ?? 0) + 1;
        rows.push({ tier, width: W, height: H, path, variant: variants[i], relRmse: +e.Lcorrected.toFixed(4), relRmseRaw: +e.L.toFixed(4), referenceNoise: +e.refNoiseL.toFixed(4), ...errorScale(rd.out, rd.ref, W, H), reasons });
        console.log(JSON.stringify(rows.at(-1)));
      });
    }
  }
} finally { await lab.close(); }
const out = { command: 'npm run bench:tier-motion', generatedAt: new Date().toISOString(), tier: TIER, fixture: FIXTURE,
  method: `validation/tier-motion.js: the ${TIER} tier (and ultra and high over the whole path) on the ${FIXTURE} scene read after ${SETTLE} still frames + ${FRAMES} frames of one part of the motion path (none, clock 20 m/s wind, yaw 0.25°/frame, dolly 1 m/frame, all), against the converged reference of that frame (${OFFSETS} offsets, its own noise taken out); variants run interleaved in the same frames. relRmseBox3: both images 3×3-box filtered, relRmseVsBlurredReference: against the reference blurred by a Gaussian of 0.5 px (both raw, the reference noise kept in). reasons: history reason codes per pixel at the read (0 accepted, 6 clipped; temporal/resetCauses.js).`,
  paths: PATHS, variants: VARIANTS, rows, durationS: Math.round((Date.now() - t0) / 1000) };
writeFileSync(join(REPO_ROOT, 'validation', 'evidence', 'tier-motion.json'), JSON.stringify(out, null, 1) + '\n');
console.log(`[tier-motion] wrote validation/evidence/tier-motion.json (${out.durationS} s)`);
