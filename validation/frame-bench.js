#!/usr/bin/env node
// npm run bench:frame — the whole-frame cost of every route on the issue-10 scene (validation/fixtures/
// frame-bench.json) at 320×180 and 640×360, written to validation/evidence/frame-bench.json.
// Rows: `naive` (full resolution, 128 fixed steps, no skipping, one ray per pixel, marched sun, no
// history) and the default tier's routes. frameMs: whole-frame GPU timestamps (every compute and render
// pass), routes interleaved frame by frame in one run; fetchesPerOutputPixel: the march's density
// fetches (the only kernel that reads density on these routes) ÷ output pixels, averaged over 16
// frames; relRmseStatic / relRmseMotion: relative RMSE of L against the converged reference of the
// default march — the "full" route with the sparse route's 4×4 stratified sub-pixel positions
// (pixelJitter "stratified") averaged over 32 frames (two sub-pixel cycles), whose own noise (estimated from
// its two half means) is taken out; *Raw keep it in — after 256 still frames, and RMS over frames
// 30/60/90/120 of the motion path. naive is another estimator (fixed offset, 128 fixed steps): no error
// row. SwiftShader timings are relative work, not GPU times.
// --size=320x180 (or 640x360) runs one size and merges its rows into the committed file, keeping the
// other size's rows; `runs` records the commit, date and duration of each size, so a table that mixes
// runs says so. A full run takes ≈ 1–2 h here, hence the split.
import { writeFileSync, readFileSync, existsSync } from 'node:fs';
import { execFileSync } from 'node:child_process';
import { join } from 'node:path';
import { openLab, REPO_ROOT } from './harness.js';
import { benchConfig, pathFrames, temporalError, rms, DT } from './gates/temporal-common.js';
import { percentile } from './metrics.js';

const ALL_SIZES = [[320, 180], [640, 360]];
const sizeArg = process.argv.find((a) => a.startsWith('--size='))?.slice(7);
const SIZES = process.argv.includes('--small') ? [[160, 90]]
  : sizeArg ? sizeArg.split(',').map((s) => {
    const wh = s.split('x').map(Number), hit = ALL_SIZES.find(([w, h]) => w === wh[0] && h === wh[1]);
    if (!hit) throw new TypeError(`bench:frame --size: "${s}" is not one of ${ALL_SIZES.map((x) => x.join('x')).join(', ')}`);
    return hit;
  }) : ALL_SIZES;
const OFFSETS = 32, STILL = 256, MOTION = { settle: 32, frames: 120, yawDeg: 0.25, dolly: 1 };
const ROUTES = [
  { route: 'naive', patch: () => ({ temporal: { route: 'full' }, march: { primarySteps: 128, adaptive: false, earlyExit: false, emptySpaceSkipping: 'none', offset: 'fixed', subpixel: 1 }, shadow: { mode: 'march' } }), history: false },
  { route: 'default/full', patch: () => ({ temporal: { route: 'full' } }), history: false },
  { route: 'default/reduced-1/4', patch: () => ({ temporal: { route: 'reduced', scale: 4 } }), history: false },
  { route: 'default/sparse-1/2', patch: () => ({ temporal: { route: 'sparse', scale: 2 } }), history: true },
  { route: 'default/sparse-1/4 (default route)', patch: () => ({ temporal: { route: 'sparse', scale: 4 } }), history: true },
];

async function bench(lab, W, H, log) {
  const cfg = ROUTES.map((r) => benchConfig(W, H, r.patch));
  const seq = (variants, frames, reference, extra = {}) => lab.scenario('temporalSequence', { variants, data: null, frames, reference, dt: DT, ...extra });
  const rows = ROUTES.map((r) => ({ route: r.route, width: W, height: H }));
  log(`  ${W}×${H}: paired frames (${stamp()})`);
  const still = pathFrames(cfg[0], { settle: 16, clock: false }).map((f) => ({ ...f, count: true }));
  const timed = await seq(cfg, still, null, { counters: true });
  timed.runs.forEach((r, i) => { rows[i].fetchesPerOutputPixel = +(r.fetches.reduce((a, b) => a + b, 0) / r.fetches.length).toFixed(2); });
  const timing = await seq(cfg.map((c) => ({ ...c, debug: { counters: false } })), pathFrames(cfg[0], { settle: 14, clock: false }), null);
  timing.runs.forEach((r, i) => { const ms = r.ms.slice(2); rows[i].frameMs = { p50: +percentile(ms, 50).toFixed(2), p95: +percentile(ms, 95).toFixed(2) }; });
  log(`  ${W}×${H}: static and motion errors (${stamp()})`);
  const hist = ROUTES.map((r, i) => (r.history ? i : -1)).filter((i) => i >= 0);
  const once = ROUTES.map((r, i) => (!r.history && r.route !== 'naive' ? i : -1)).filter((i) => i >= 0);
  const stillFrames = pathFrames(cfg[0], { settle: STILL, clock: false, reads: [STILL - 1] });
  const motionReads = [29, 59, 89, 119].map((k) => MOTION.settle + k), motionFrames = pathFrames(cfg[0], { ...MOTION, reads: motionReads });
  const reference = { config: benchConfig(W, H, () => ({ temporal: { route: 'full', pixelJitter: 'stratified' } })), offsets: OFFSETS };
  const sH = await seq(hist.map((i) => cfg[i]), stillFrames, reference);
  log(`  ${W}×${H}: still path done, motion path (${stamp()})`);
  const mH = await seq(hist.map((i) => cfg[i]), motionFrames, reference);
  log(`  ${W}×${H}: motion path done, routes without history (${stamp()})`);
  const staticRef = sH.runs[0].reads[0], motionRefs = mH.runs[0].reads;
  // relRmse*: against the converged reference, the 16-offset reference's own noise taken out (its two
  // half means give it; temporal-common.js); *Raw: against the 16-offset mean as it is.
  const put = (row, st, mo) => {
    const s = temporalError(st.out, staticRef.ref, staticRef.refNoise), m = mo.map((x, k) => temporalError(x.out, motionRefs[k].ref, motionRefs[k].refNoise));
    Object.assign(row, { relRmseStatic: +s.Lcorrected.toFixed(4), relRmseMotion: +rms(m.map((e) => e.Lcorrected)).toFixed(4),
      relRmseStaticRaw: +s.L.toFixed(4), relRmseMotionRaw: +rms(m.map((e) => e.L)).toFixed(4), referenceNoise: +s.refNoiseL.toFixed(4) });
  };
  hist.forEach((i, v) => put(rows[i], sH.runs[v].reads[0], mH.runs[v].reads));
  // Routes without history: only the frames read matter (each frame stands alone); same references.
  const alone = await seq(once.map((i) => cfg[i]), [stillFrames[STILL - 1], ...motionFrames.filter((f) => f.read)], null);
  once.forEach((i, v) => { const [st, ...mo] = alone.runs[v].reads; put(rows[i], st, mo); });
  // naive marches a different estimator (fixed offset, 128 fixed steps): its own converged reference is itself.
  Object.assign(rows[0], { relRmseStatic: null, relRmseMotion: null, relRmseStaticRaw: null, relRmseMotionRaw: null, referenceNoise: null });
  return rows;
}

const t0 = Date.now(), stamp = () => `${Math.round((Date.now() - t0) / 1000)} s`;
const git = (...a) => execFileSync('git', a, { cwd: REPO_ROOT, encoding: 'utf8' }).trim();
// Dirty: tracked files changed outside the evidence (a first --size run rewrites this bench's own file).
const commit = git('rev-parse', '--short', 'HEAD') + (git('status', '--porcelain', '--untracked-files=no', '--', '.', ':(exclude)validation/evidence') ? '+dirty' : '');
const evidence = join(REPO_ROOT, 'validation', 'evidence', 'frame-bench.json');
const lab = await openLab();
const fresh = [], runs = [];
for (const [W, H] of SIZES) {
  const t = Date.now();
  fresh.push(...await bench(lab, W, H, console.log));
  runs.push({ width: W, height: H, commit, generatedAt: new Date().toISOString(), durationS: Math.round((Date.now() - t) / 1000) });
}
await lab.close();
// Merge: the committed file's rows and runs of the sizes not run now are kept as they are.
const ran = (r) => SIZES.some(([w, h]) => r.width === w && r.height === h);
const prior = sizeArg && existsSync(evidence) ? JSON.parse(readFileSync(evidence, 'utf8')) : null;
const priorRuns = prior ? (prior.runs ?? [...new Set(prior.rows.map((r) => `${r.width}x${r.height}`))].map((k) => {
  const [width, height] = k.split('x').map(Number);
  return { width, height, commit: null, generatedAt: prior.generatedAt, durationS: null };
})) : [];
const rows = [...(prior ? prior.rows.filter((r) => !ran(r)) : []), ...fresh].sort((a, b) => a.width - b.width);
runs.push(...priorRuns.filter((r) => !ran(r)));
runs.sort((a, b) => a.width - b.width);
const naive = (w) => rows.find((r) => r.route === 'naive' && r.width === w);
const checks = rows.filter((r) => r.route.includes('default route')).map((r) => {
  const n = naive(r.width), fetchRatio = n.fetchesPerOutputPixel / r.fetchesPerOutputPixel, timeRatio = n.frameMs.p50 / r.frameMs.p50;
  return { width: r.width, height: r.height, fetchRatio: +fetchRatio.toFixed(2), frameP50Ratio: +timeRatio.toFixed(2), relRmseStatic: r.relRmseStatic, relRmseMotion: r.relRmseMotion,
    required: { fetchRatio: 20, frameP50Ratio: 8, relRmseStatic: 0.04, relRmseMotion: 0.08 },
    met: { fetchRatio: fetchRatio >= 20, frameP50Ratio: timeRatio >= 8, relRmseStatic: r.relRmseStatic <= 0.04, relRmseMotion: r.relRmseMotion <= 0.08 } };
});
const out = { command: 'npm run bench:frame', generatedAt: new Date().toISOString(), adapter: `${lab.adapter.vendor} ${lab.adapter.architecture} (SwiftShader: relative work, not GPU times)`,
  durationS: runs.every((r) => r.durationS !== null) ? runs.reduce((a, r) => a + r.durationS, 0) : null, runs, rows, checks };
if (!process.argv.includes('--small')) writeFileSync(evidence, JSON.stringify(out, null, 1) + '\n');
console.log(JSON.stringify(checks, null, 1));
for (const r of rows) console.log(r.route.padEnd(36), `${r.width}×${r.height}`, 'p50', r.frameMs.p50, 'p95', r.frameMs.p95, 'fetches', r.fetchesPerOutputPixel, 'static', r.relRmseStatic, 'motion', r.relRmseMotion);
process.exit(0);
