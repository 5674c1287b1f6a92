// Lesson 09 gates: the depth-aware upsample at geometry silhouettes. The "reduced" route marches one
// pixel per 4×4 block (no history) and upsamples with the scene depth as guide; blind bilinear is the
// wrong variant. Both against the full-resolution march of the same frame (fixed offset: no noise),
// over the pixels near a depth edge (a box in front of the clouds) and over the rest. And the clouds
// under a host TAA's jitter (host-jitter.js).
import { gate, sig } from './common.js';
import { benchConfig, pathFrames, DT } from './temporal-common.js';
import { relativeRmse, splitRadianceT } from '../metrics.js';
import { readFileSync, existsSync } from 'node:fs';
import { join } from 'node:path';
import { REPO_ROOT } from '../harness.js';
import { scatterPlot } from '../plot.js';
import { silhouetteBleed } from '../temporal-metrics.js';
import { hostJitterGates } from './host-jitter.js';

/** Route colours of the frame-bench plot (the caption names them). */
const COLOURS = { naive: [0.85, 0.1, 0.1], 'default/full': [0.45, 0.45, 0.45], 'default/reduced-1/4': [1, 0.55, 0], 'default/sparse-1/2': [0.1, 0.35, 0.95], 'default/sparse-1/4 (default route)': [0.05, 0.65, 0.2] };

export const LESSON = '09-depth-aware-upsample';
const W = 192, H = 112;

export async function runGates({ lab, log }) {
  const gates = [], rows = [];
  const cfg = (temporal) => benchConfig(W, H, () => ({ temporal, march: { offset: 'fixed' } }));
  const variants = [['depthAware', 'depth-aware (joint bilateral)'], ['bilinear', 'blind bilinear (wrong)']];
  const frames = pathFrames(cfg({ route: 'full' }), { settle: 1, clock: false, reads: [0] });
  frames[0].box = [frames[0].position[0] + 150, frames[0].position[1] + 60, 0];
  const r = await lab.scenario('temporalSequence', { variants: variants.map(([u]) => cfg({ route: 'reduced', scale: 4, upsample: u })), data: null, frames, box: [10, 60, 30],
    reference: { config: cfg({ route: 'full' }), offsets: 1 }, dt: DT });
  const lnEnd = r.runs[0].reads[0].lnEnd, onBox = (i) => lnEnd[i] < Math.log(1000);
  const errs = r.runs.map((run, v) => {
    const { out, ref } = run.reads[0];
    // Bleed: cloud light the upsample puts on the box's edge pixels (the reference has none there: no
    // cloud within 150 m), as a fraction of the light on the sky side of the same edge.
    const b = silhouetteBleed(out, ref, lnEnd, W, H);
    const skyEdge = [...b.mask.keys()].filter((i) => b.mask[i] && !onBox(i));
    const skyCover = relativeRmse(skyEdge.map((i) => 1 - out[4 * i + 3]), skyEdge.map((i) => 1 - ref[4 * i + 3]));
    const e = { ...b, skyCover, allL: relativeRmse(splitRadianceT(out).L, splitRadianceT(ref).L) };
    rows.push({ variant: variants[v][1], boxEdgePixels: b.objectEdge, skyEdgePixels: b.skyEdge, lightOnBoxEdge: sig(e.bleed), skyEdgeRelRmseCover: sig(e.skyCover), wholeImageRelRmseL: sig(e.allL) });
    return e;
  });
  const [da, bl] = errs;
  gates.push(gate('silhouette-pixels-found', 'pixels within 2 px of a depth edge, on the box and on the sky side (each must be > 20)', Math.min(da.objectEdge, da.skyEdge), 20, da.objectEdge > 20 && da.skyEdge > 20));
  gates.push(gate('silhouette-no-bleed', 'depth-aware: cloud light on the box edge ÷ light on the sky edge (must be ≤ 0.02)', da.bleed, 0.02, da.bleed <= 0.02));
  gates.push(gate('silhouette-bilinear-bleeds', 'blind bilinear: the same ratio (must exceed 0.02)', bl.bleed, 0.02, bl.bleed > 0.02));
  // The sky side of the edge keeps the ¼ grid's own resolution error (a cloud rim behind the box): reported, not gated.
  rows.push({ variant: 'sky side: depth-aware ÷ bilinear', skyEdgeRelRmseCover: sig(da.skyCover / bl.skyCover) });
  const tables = [{ title: `Depth-aware upsample at silhouettes (reduced route ¼, ${W}×${H}, vs the full-resolution march)`, rows }], images = [];
  // A host TAA after the clouds (three's TRAANode): its jitter taken out of the camera the clouds follow (host-jitter.js).
  const jitter = await hostJitterGates({ lab, log });
  gates.push(...jitter.gates); tables.push(...jitter.tables);
  // The frame bench (npm run bench:frame, not rerun here: it takes 1–2 h on SwiftShader): its table and plot.
  const benchFile = join(REPO_ROOT, 'validation', 'evidence', 'frame-bench.json');
  if (existsSync(benchFile)) {
    const bench = JSON.parse(readFileSync(benchFile, 'utf8'));
    // A size may come from another run (bench:frame --size=…): the title names each size's run.
    const runs = (bench.runs ?? [{ width: null, generatedAt: bench.generatedAt, commit: null }]).map((r) => `${r.width ? `${r.width}×${r.height}: ` : ''}${r.generatedAt.slice(0, 10)}${r.commit ? ` at ${r.commit}` : ''}`).join(', ');
    tables.push({ title: `Frame bench (${bench.command}; ${runs}; ${bench.adapter})`, rows: bench.rows.map((r) => ({ route: r.route, size: `${r.width}×${r.height}`,
      frameMsP50: r.frameMs.p50, frameMsP95: r.frameMs.p95, fetchesPerOutputPixel: r.fetchesPerOutputPixel, relRmseStatic: r.relRmseStatic, relRmseMotion: r.relRmseMotion,
      relRmseStaticRaw: r.relRmseStaticRaw ?? null, relRmseMotionRaw: r.relRmseMotionRaw ?? null, referenceNoise: r.referenceNoise ?? null })) });
    tables.push({ title: 'The default route against naive (issue 10\'s requirements)', rows: bench.checks.map((c) => ({ size: `${c.width}×${c.height}`,
      fetchRatio: `${c.fetchRatio} (≥ 20: ${c.met.fetchRatio ? 'met' : 'not met'})`, frameP50Ratio: `${c.frameP50Ratio} (≥ 8: ${c.met.frameP50Ratio ? 'met' : 'not met'})`,
      relRmseStatic: `${c.relRmseStatic} (≤ 0.04: ${c.met.relRmseStatic ? 'met' : 'not met'})`, relRmseMotion: `${c.relRmseMotion} (≤ 0.08: ${c.met.relRmseMotion ? 'met' : 'not met'})` })) });
    const pts = bench.rows.filter((r) => r.relRmseMotion !== null).flatMap((r) => [{ x: r.fetchesPerOutputPixel, y: r.relRmseMotion, colour: COLOURS[r.route] ?? [0, 0, 0], size: r.width > 400 ? 5 : 3 }]);
    const xs = bench.rows.map((r) => r.fetchesPerOutputPixel);
    const plot = scatterPlot({ points: pts, xLog: true, xRange: [Math.min(...xs) / 2, Math.max(...xs) * 2], yRange: [0, 0.4], guides: [0.04, 0.08] });
    images.push({ name: 'frame-bench.png', ...plot, scale: 1, caption: `Frame bench: motion-path relative RMSE of L against the converged reference (y, 0–0.4; dashed: 0.04 and 0.08) against density fetches per output pixel (x, log; naive, at ${bench.rows.find((r) => r.route === 'naive')?.fetchesPerOutputPixel} fetches, has no error row). Grey full, orange reduced ¼, blue sparse ½, green sparse ¼ (the default route); small squares 320×180, large 640×360.` });
  }
  return { gates, tables, images };
}
