#!/usr/bin/env node
// npm run bench:marginal — what the clouds add to an app's frame (issue 11 §3): a host scene (lit
// ground and 64 boxes, its own pass and output transform) on the frame bench's view, rendered with
// the clouds and without them, alternated frame by frame (ABBA) in one run. Whole-frame GPU
// timestamps of every pass; the marginal cost is each pair's difference (with − without), so the
// machine's drift over the run cancels. Cases: every real-time tier at its shipped settings
// (tier-measure.js `tierConfig`) at 320×180; then the default tier against resolution, camera far,
// coverage and the cumulus layer's thickness, one at a time from the bench scene. Writes
// validation/evidence/marginal-cost.json and marginal-cost.png (the four sweeps).
// SwiftShader timings are relative work on a CPU rasteriser, not GPU times.
import { writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { openLab, REPO_ROOT } from './harness.js';
import { tierConfig, TIERS } from './tier-measure.js';
import { benchConfig, DT } from './gates/temporal-common.js';
import { TIER_TEMPORAL, TIER_SHADOW } from '../examples/webgpu-weather-volume-clouds/config/index.js';
import { percentile } from './metrics.js';
import { scatterPlot } from './plot.js';
import { writePng } from './png.js';

const SMALL = process.argv.includes('--small');
const EVIDENCE = join(REPO_ROOT, 'validation', 'evidence');

/** The default tier's shipped settings on the bench scene with one thing changed. */
const defaultWith = (W, H, patch) => benchConfig(W, H, (raw) => ({ quality: 'default', temporal: { ...TIER_TEMPORAL.default }, shadow: { ...TIER_SHADOW.default }, ...patch(raw) }));
const withCoverage = (c) => (raw) => ({ medium: { ...raw.medium, density: { ...raw.medium.density,
  weatherMap: { ...raw.medium.density.weatherMap, procedural: { ...raw.medium.density.weatherMap.procedural, coverage: [c, 0.3, 0, 0] } } } } });
const withThickness = (t) => (raw) => ({ medium: { ...raw.medium, density: { ...raw.medium.density,
  layers: [{ ...raw.medium.density.layers[0], top: raw.medium.density.layers[0].base + t }, raw.medium.density.layers[1]] } } });

// [sweep, x, config, Δt per frame (default 1/60 s: the clock runs, 20 m/s of wind)]: the bench scene is resolution 320×180, far 100 km, coverage 0.4, thickness 900 m.
const CASES = SMALL ? [['tier', 'default', tierConfig('default', 'bench', 160, 90)]] : [
  ...TIERS.map((t) => ['tier', t, tierConfig(t, 'bench', 320, 180)]),
  // The default tier with the clock stopped (the shadow product is never out of date: no refresh), and
  // with its sun marched in its own 4 steps instead of the product (the frame bench's "default route").
  ['clock stopped', 'default', tierConfig('default', 'bench', 320, 180), 0],
  ['sun marched', 'default', defaultWith(320, 180, () => ({ shadow: { mode: 'march' } }))],
  ...[[160, 90], [640, 360], [1280, 720]].map(([w, h]) => ['resolution', w * h, defaultWith(w, h, () => ({}))]),
  ...[5000, 20000, 50000].map((f) => ['far', f, defaultWith(320, 180, (raw) => ({ camera: { ...raw.camera, far: f } }))]),
  ...[0.1, 0.25, 0.6, 0.8].map((c) => ['coverage', c, defaultWith(320, 180, withCoverage(c))]),
  ...[300, 600, 1500].map((t) => ['thickness', t, defaultWith(320, 180, withThickness(t))]),
];
/** Frames whose density fetches are counted (after the first, which builds every shadow cascade). */
const COUNTED_FRAMES = SMALL ? 4 : 16;
const pairsFor = (cfg) => (SMALL ? 8 : cfg.camera.width * cfg.camera.height > 400000 ? 12 : 24);
const stats = (ms) => ({ p50: +percentile(ms, 50).toFixed(2), p95: +percentile(ms, 95).toFixed(2) });

/** Four panels (resolution, far, coverage, thickness): the default tier's density fetches per output pixel. */
function sweepPlot(rows) {
  const sweeps = [['resolution', true], ['far', true], ['coverage', false], ['thickness', false]], PW = 240, PH = 160;
  const base = rows.find((r) => r.sweep === 'tier' && r.x === 'default');
  const panels = sweeps.map(([s, xLog]) => {
    const pts = rows.filter((r) => r.sweep === s).concat(base ? [{ ...base, x: { resolution: 320 * 180, far: 100000, coverage: 0.4, thickness: 900 }[s] }] : []);
    const xs = pts.map((p) => p.x), ys = pts.map((p) => p.fetchesPerOutputPixel);
    const xr = xLog ? [Math.min(...xs) / 1.5, Math.max(...xs) * 1.5] : [0, Math.max(...xs) * 1.1];
    return scatterPlot({ points: pts.map((p) => ({ x: p.x, y: p.fetchesPerOutputPixel, colour: p === pts.at(-1) && base ? [0.85, 0.2, 0.1] : [0.1, 0.3, 0.8] })),
      xLog, xRange: xr, yRange: [0, Math.max(...ys) * 1.15], width: PW, height: PH });
  });
  const width = 2 * PW, height = 2 * PH, rgba = new Float32Array(width * height * 4);
  panels.forEach((p, k) => { const ox = (k % 2) * PW, oy = Math.floor(k / 2) * PH;
    for (let y = 0; y < PH; y++) rgba.set(p.rgba.subarray(4 * y * PW, 4 * (y + 1) * PW), 4 * ((oy + y) * width + ox)); });
  return { rgba, width, height };
}

async function main() {
  const t0 = Date.now(), lab = await openLab(), rows = [];
  try {
    for (const [sweep, x, config, dt = DT] of CASES) {
      const t = Date.now(), W = config.camera.width, H = config.camera.height, pairs = pairsFor(config);
      const r = await lab.scenario('marginalCost', { config, pairs, dt, countFrames: COUNTED_FRAMES });
      if (r.errors.length) throw new Error(`${sweep} ${x}: ${r.errors.join(' | ')}`);
      const marginal = r.onMs.map((v, i) => v - r.offMs[i]);
      const row = { sweep, x, tier: sweep === 'tier' ? x : 'default', width: W, height: H, far: config.camera.far, shadow: config.shadow.mode, dtS: +dt.toFixed(4), pairs,
        withCloudsMs: stats(r.onMs), withoutCloudsMs: stats(r.offMs), marginalMs: stats(marginal),
        marginalNsPerPixel: +((percentile(marginal, 50) * 1e6) / (W * H)).toFixed(1), fetchesPerOutputPixel: +r.fetchesPerOutputPixel.toFixed(2),
        // The wall clock of the same frames (render to the GPU queue's completion): a check on the timestamps.
        wallMs: { withClouds: stats(r.onWall).p50, withoutClouds: stats(r.offWall).p50 } };
      rows.push(row);
      console.log(`${sweep} ${x} (${W}×${H}): with ${row.withCloudsMs.p50} ms, without ${row.withoutCloudsMs.p50} ms, marginal p50 ${row.marginalMs.p50} p95 ${row.marginalMs.p95} ms, ${row.marginalNsPerPixel} ns/px, ${row.fetchesPerOutputPixel} fetches/px (${((Date.now() - t) / 1000).toFixed(0)} s)`);
    }
  } finally { await lab.close(); }
  const caption = 'The default tier\'s density fetches per output pixel (march + shadow refresh, 16 frames with the clock running; the y axis starts at 0), from the bench scene (red) one thing changed at a time: top left resolution (pixels, log), top right camera far (m, log: 5, 20, 50, 100 km), bottom left the cumulus coverage (0.1–0.8), bottom right the cumulus layer\'s thickness (300–1500 m). npm run bench:marginal.';
  const out = { generatedAt: new Date().toISOString(), command: 'npm run bench:marginal', adapter: lab.adapter,
    note: 'Host scene: a lit 20 km ground and 64 boxes on the frame bench view (validation/gpu/marginal.js). Clouds on/off alternated ABBA in one run after 4 unmeasured pairs, whole-frame GPU timestamps of every pass; marginal = with − without per pair. fetchesPerOutputPixel: density fetches of the march and the shadow refresh over 16 frames after the first, the clock running (counters compiled into a second node; the timed node has none). SwiftShader: relative work, not GPU times.',
    plotCaption: caption, durationS: +((Date.now() - t0) / 1000).toFixed(0), rows };
  if (SMALL) { console.log(JSON.stringify(rows, null, 1)); return; }
  writeFileSync(join(EVIDENCE, 'marginal-cost.json'), JSON.stringify(out, null, 1) + '\n');
  const plot = sweepPlot(rows);
  writePng(join(EVIDENCE, 'marginal-cost.png'), plot.rgba, plot.width, plot.height, 1);
  console.log(`wrote validation/evidence/marginal-cost.json and marginal-cost.png (${out.durationS} s)`);
}

main().catch((e) => { console.error(e && e.stack || e); process.exit(1); });
