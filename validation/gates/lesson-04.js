// Lesson 04 gates: blue-noise first-sample offset, adaptive steps, bounded early exit.
import { existsSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { loadConfigFile } from '../fixtures.js';
import { gate, compareImages, meanCounter, sig } from './common.js';
import { renderReferenceParallel } from '../reference/parallel.js';
import { percentile } from '../metrics.js';
import { validateCloudConfig } from '../../examples/webgpu-weather-volume-clouds/config/index.js';
import { blueNoiseSpectrumReport, BLUE_NOISE_RECIPE } from '../../examples/webgpu-weather-volume-clouds/noise/blueNoise.js';
import { REPO_ROOT } from '../harness.js';
import { frameOffsets, MIRROR_RMSE } from './light-jitter.js';

export const LESSON = '04-blue-noise-adaptive';

export const tierConfig = (config, march) => {
  const c = structuredClone(config);
  c.quality = 'high';
  // The light samples stay at their midpoints (lesson 10 jitters them): this lesson measures the first-sample offset alone.
  c.march = { subpixel: 1, offset: 'fixed', lightOffset: 'fixed', adaptive: false, earlyExit: false, ...march };
  delete c.march.frameIndex;
  const r = validateCloudConfig(c);
  if (!r.ok) throw new Error(r.errors.map((e) => e.message).join('; '));
  return r.normalized;
};

/** Mean of several rgba readbacks (the N-frame average a temporal accumulator converges to). */
export function averageFrames(frames) {
  const out = new Float32Array(frames[0].length);
  for (const f of frames) for (let i = 0; i < f.length; i++) out[i] += f[i] / frames.length;
  return out;
}

/**
 * Structured (banding) error: energy of the radiance error after a 3×3 box blur, relative to the
 * reference energy. Blurring removes uncorrelated noise and keeps coherent bands and contours.
 */
export function bandingMetric(L, refL, width, height) {
  let num = 0, den = 0;
  for (let y = 1; y < height - 1; y++) for (let x = 1; x < width - 1; x++) for (let c = 0; c < 3; c++) {
    let e = 0;
    for (let dy = -1; dy <= 1; dy++) for (let dx = -1; dx <= 1; dx++) { const k = 3 * ((y + dy) * width + x + dx) + c; e += (L[k] - refL[k]) / 9; }
    num += e * e; const r = refL[3 * (y * width + x) + c]; den += r * r;
  }
  return Math.sqrt(num / den);
}

export async function runGates({ lab, log }) {
  const gates = [], tables = [], images = [];

  // 1. The blue-noise tile's spectrum.
  const spec = blueNoiseSpectrumReport(BLUE_NOISE_RECIPE.size);
  gates.push(gate('blue-noise-low-frequency-energy', 'low-frequency energy fraction, blue ÷ white noise (radius < 8 cycles per tile)', spec.ratio, 0.25, spec.ratio < 0.25));
  tables.push({ title: `Blue-noise tile (${BLUE_NOISE_RECIPE.algorithm}, ${BLUE_NOISE_RECIPE.size}², σ ${BLUE_NOISE_RECIPE.sigma}, seed ${BLUE_NOISE_RECIPE.seed}): share of spectral energy below ${spec.cutoff} cycles per tile`,
    columns: ['field', 'low-frequency energy fraction'], rows: [['void-and-cluster blue noise', sig(spec.blueLowFraction)], ['white noise (mean of 8 seeds)', sig(spec.whiteLowFraction)]] });

  // 2. Jittered vs fixed first-sample offset at equal steps, after an N-frame average.
  log('  jitter vs fixed offset (weather-below, 12 steps, 16 frames)');
  const fx = loadConfigFile('validation/fixtures/weather-below.json');
  const N = 16, STEPS = 12, LIGHT = 16;
  const fixed = tierConfig(fx.config, { primarySteps: STEPS, lightSteps: LIGHT });
  const jitter = tierConfig(fx.config, { primarySteps: STEPS, lightSteps: LIGHT, offset: 'blueNoise' });
  const gFixed = await lab.render(fixed, fx.weatherMap, { readNoise: true });
  const gJit = await lab.render(jitter, fx.weatherMap, { frames: Array.from({ length: N }, (_, k) => k) });
  const refCfg = tierConfig(fx.config, { primarySteps: 1024, lightSteps: LIGHT });
  const data = { weatherMap: fx.weatherMap, shape: gFixed.shape, detail: gFixed.detail };
  const ref = await renderReferenceParallel(refCfg, data, { primarySteps: 1024, lightSteps: LIGHT, subpixel: 1 });
  const W = fixed.camera.width, H = fixed.camera.height;
  const cF = compareImages(gFixed.radiance, ref), cJ = compareImages(averageFrames(gJit.frames), ref), cJ1 = compareImages(gJit.frames[0], ref);
  const bF = bandingMetric(cF.L, ref.radiance, W, H), bJ = bandingMetric(cJ.L, ref.radiance, W, H);
  gates.push(gate('jitter-lowers-error', `rel. RMSE vs converged, ${N}-frame blue-noise average ÷ fixed offset (${STEPS} steps; must be < 1)`, cJ.rmse / cF.rmse, 1, cJ.rmse < cF.rmse));
  gates.push(gate('jitter-lowers-banding', 'structured (3×3-blurred) error, jittered average ÷ fixed (must be < 0.5)', bJ / bF, 0.5, bJ / bF < 0.5));
  tables.push({ title: `First-sample offset at ${STEPS} primary steps (weather-below, 1 sub-pixel ray, ${LIGHT} light steps; reference: CPU 1024 steps)`,
    columns: ['offset', 'rel. RMSE', 'structured error (blurred)', 'density fetches / pixel'],
    rows: [['fixed (midpoint)', sig(cF.rmse), sig(bF), Math.round(meanCounter(gFixed.counters))], ['blue noise, 1 frame', sig(cJ1.rmse), sig(bandingMetric(cJ1.L, ref.radiance, W, H)), Math.round(meanCounter(gJit.counters))],
      [`blue noise, ${N}-frame average`, sig(cJ.rmse), sig(bJ), Math.round(meanCounter(gJit.counters))]] });

  // 3. Adaptive steps through empty space (sparse coverage leaves long empty stretches inside the band).
  log('  adaptive steps (weather-coverage-30)');
  const sp = loadConfigFile('validation/fixtures/weather-coverage-30.json');
  const base = tierConfig(sp.config, { primarySteps: 64, lightSteps: 8 });
  const adapt = tierConfig(sp.config, { primarySteps: 64, lightSteps: 8, adaptive: true, maxStepStretch: 8, emptyDensity: 1e-3 });
  const gB = await lab.render(base, sp.weatherMap, { readNoise: true });
  const gA = await lab.render(adapt, sp.weatherMap);
  const refSp = await renderReferenceParallel(tierConfig(sp.config, { primarySteps: 1024, lightSteps: 8 }),
    { weatherMap: sp.weatherMap, shape: gB.shape, detail: gB.detail }, { primarySteps: 1024, lightSteps: 8, subpixel: 1 });
  const eB = compareImages(gB.radiance, refSp).rmse, eA = compareImages(gA.radiance, refSp).rmse;
  const fB = meanCounter(gB.counters), fA = meanCounter(gA.counters);
  const [tB, tA] = await lab.timePaired([base, adapt], sp.weatherMap, 7);
  gates.push(gate('adaptive-fewer-fetches', 'density fetches / pixel, adaptive ÷ fixed (must be < 0.9)', fA / fB, 0.9, fA / fB < 0.9));
  gates.push(gate('adaptive-error-budget', 'rel. RMSE vs converged, adaptive − fixed (declared budget 0.01)', eA - eB, 0.01, eA - eB <= 0.01));
  tables.push({ title: 'Adaptive steps (weather-coverage-30, 64 base steps, stretch ≤ 8× while the occupancy bound ≤ 1e-3; timings paired in one run, 7 frames, SwiftShader relative work)',
    columns: ['march', 'rel. RMSE vs converged', 'density fetches / pixel', 'occupancy probes / pixel', 'march p50 ms', 'march p95 ms'],
    rows: [['fixed steps', sig(eB), Math.round(fB), Math.round(meanCounter(gB.probes)), sig(percentile(tB, 50)), sig(percentile(tB, 95))],
      ['adaptive', sig(eA), Math.round(fA), Math.round(meanCounter(gA.probes)), sig(percentile(tA, 50)), sig(percentile(tA, 95))]] });

  // 4. Early exit on a bounded remaining contribution.
  log('  early exit (weather-horizon)');
  const hz = loadConfigFile('validation/fixtures/weather-horizon.json');
  const budget = 0.01;
  const full = tierConfig(hz.config, { primarySteps: 64, lightSteps: 8 });
  const exit = tierConfig(hz.config, { primarySteps: 64, lightSteps: 8, earlyExit: true, radianceBudget: budget });
  const gFull = await lab.render(full, hz.weatherMap), gExit = await lab.render(exit, hz.weatherMap);
  let worstL = 0, worstT = 0;
  for (let i = 0; i < gFull.radiance.length; i += 4) {
    const lum = (gExit.radiance[i] + gExit.radiance[i + 1] + gExit.radiance[i + 2]) / 3;
    for (let c = 0; c < 3; c++) {
      const allowed = budget * lum + 2e-3 * Math.abs(gFull.radiance[i + c]) + 1e-6;   // + half-float quantization
      worstL = Math.max(worstL, Math.abs(gFull.radiance[i + c] - gExit.radiance[i + c]) / allowed);
    }
    worstT = Math.max(worstT, Math.abs(gFull.radiance[i + 3] - gExit.radiance[i + 3]) / (budget + 1e-3));
  }
  const fFull = meanCounter(gFull.counters), fExit = meanCounter(gExit.counters);
  gates.push(gate('early-exit-within-radiance-bound', 'max over pixels of |ΔL| ÷ (budget·L + half-float tolerance) (must be ≤ 1)', worstL, 1, worstL <= 1));
  gates.push(gate('early-exit-within-transmittance-bound', 'max over pixels of |ΔT| ÷ (budget + 1e-3) (must be ≤ 1)', worstT, 1, worstT <= 1));
  gates.push(gate('early-exit-fewer-fetches', 'density fetches / pixel, early exit ÷ full march (must be < 1)', fExit / fFull, 1, fExit < fFull));
  tables.push({ title: `Early exit (weather-horizon, 64 steps, budget ${budget})`, columns: ['march', 'density fetches / pixel'],
    rows: [['full', Math.round(fFull)], ['early exit', Math.round(fExit)]] });

  // 4b. The split step under jitter ("The split step under jitter", "Which steps split"): an 8-frame
  // blue-noise average at the horizon against the converged CPU march, with the split decided at the step's
  // centre and the sun marched at every substep's sample (shipped), and two wrong variants: the split decided
  // at the jittered sample ("splitAtSample": the dense offsets go to the split, so the average runs low at a
  // cloud's edges) and the sun marched only at the step's two fixed ends ("splitEnds": one line over the
  // whole step, whose one-signed departure from the curved sun optical depth the average keeps).
  log('  split step under jitter (weather-horizon, 128 steps, 8 frames)');
  const SPLIT_STEPS = 128, SPLIT_FRAMES = 8, SPLIT_BUDGET = 0.006;
  const splitOf = (thickSteps) => tierConfig(hz.config, { primarySteps: SPLIT_STEPS, lightSteps: 8, offset: 'blueNoise', thickSteps });
  const gSplit = await lab.render(splitOf('split'), hz.weatherMap, { readNoise: true, frames: Array.from({ length: SPLIT_FRAMES }, (_, k) => k) });
  const gEnds = await lab.render(splitOf('splitEnds'), hz.weatherMap, { frames: Array.from({ length: SPLIT_FRAMES }, (_, k) => k) });
  const gAtSample = await lab.render(splitOf('splitAtSample'), hz.weatherMap, { frames: Array.from({ length: SPLIT_FRAMES }, (_, k) => k) });
  const refHz = await renderReferenceParallel(tierConfig(hz.config, { primarySteps: 1024, lightSteps: 8 }),
    { weatherMap: hz.weatherMap, shape: gSplit.shape, detail: gSplit.detail }, { primarySteps: 1024, lightSteps: 8, subpixel: 1 });
  const eSplit = compareImages(averageFrames(gSplit.frames), refHz).rmse, eEnds = compareImages(averageFrames(gEnds.frames), refHz).rmse;
  const eAtSample = compareImages(averageFrames(gAtSample.frames), refHz).rmse;
  gates.push(gate('split-jittered-average-converges', `rel. RMSE vs converged CPU (1024 steps), ${SPLIT_FRAMES}-frame jittered average at ${SPLIT_STEPS} steps, split decided at the step's centre, sun marched per substep (budget ${SPLIT_BUDGET})`, eSplit, SPLIT_BUDGET, eSplit <= SPLIT_BUDGET));
  // One of those GPU frames against the CPU at the same 128 steps given that frame's ξ per pixel: the
  // kernel's centre decision is the CPU's; the CPU deciding at the sample must not match it.
  {
    const cfg = splitOf('split'), W = cfg.camera.width, H = cfg.camera.height, o = frameOffsets(3, W, H);
    const same = { primarySteps: SPLIT_STEPS, lightSteps: 8, subpixel: 1, firstSampleOffsets: o.first, ...(cfg.march.lightOffset === 'blueNoise' ? { lightSampleOffsets: o.light } : {}) };
    const data = { weatherMap: hz.weatherMap, shape: gSplit.shape, detail: gSplit.detail };
    const eSame = compareImages(gSplit.frames[3], await renderReferenceParallel(cfg, data, same)).rmse;
    const eWrong = compareImages(gSplit.frames[3], await renderReferenceParallel(splitOf('splitAtSample'), data, same)).rmse;
    gates.push(gate('split-frame-gpu-matches-cpu', `relative RMSE of L, GPU frame 3 vs CPU float64 at ${SPLIT_STEPS} steps with that frame's ξ per pixel (split decided at the step's centre)`, eSame, MIRROR_RMSE, eSame <= MIRROR_RMSE));
    gates.push(gate('split-frame-cpu-decided-at-sample-fails', `the same against the CPU deciding the split at the jittered sample (must exceed ${MIRROR_RMSE})`, eWrong, MIRROR_RMSE, eWrong > MIRROR_RMSE));
  }
  gates.push(gate('split-decided-at-sample-is-caught', `the same error with the split decided at the jittered sample ("splitAtSample", the split before; must exceed ${SPLIT_BUDGET})`, eAtSample, SPLIT_BUDGET, eAtSample > SPLIT_BUDGET));
  gates.push(gate('split-sun-at-ends-is-caught', `the same error with the sun marched only at a split step's ends ("splitEnds", decided at the sample; must exceed ${SPLIT_BUDGET})`, eEnds, SPLIT_BUDGET, eEnds > SPLIT_BUDGET));
  tables.push({ title: `The split step under jitter (weather-horizon, ${SPLIT_STEPS} steps, 8 light steps, ${SPLIT_FRAMES}-frame blue-noise average; reference: CPU 1024 steps)`,
    columns: ['split step', 'rel. RMSE vs converged', 'density fetches / pixel'],
    rows: [['decided at the step\'s centre, sun marched at every substep\'s sample (shipped)', sig(eSplit), Math.round(meanCounter(gSplit.counters))],
      ['decided at the jittered sample ("splitAtSample")', sig(eAtSample), Math.round(meanCounter(gAtSample.counters))],
      ['decided at the sample, sun marched at the step\'s two ends ("splitEnds")', sig(eEnds), Math.round(meanCounter(gEnds.counters))]] });

  // 5. The run-time-vs-error benchmark (npm run bench) is published with this lesson.
  const benchFile = join(REPO_ROOT, 'validation', 'evidence', 'bench.json');
  if (existsSync(benchFile)) {
    const bench = JSON.parse(readFileSync(benchFile, 'utf8'));
    tables.push(bench.table);
    images.push({ name: 'bench-pareto.svg', existing: true, caption: `Run time and cost against error (${bench.generatedAt}, \`npm run bench\`; SwiftShader ms measure relative work, not GPU time)` });
  }
  return { gates, tables, images, bundles: [] };
}
