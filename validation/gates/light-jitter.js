// Lesson 10 gates: jittered light samples. The sun march, the product's short steps and the vertical
// columns take their samples at (j + ξ☉)Δ, ξ☉ a per-pixel blue-noise value advanced every frame by an
// independent sequence (march/marchKernel.js), instead of at fixed midpoints: a few fixed samples of a
// detailed field have a bias that stays in history however long it averages; jittered, it averages out.
//   1. One GPU frame equals the CPU float64 integrator given that frame's ξ and ξ☉ per pixel; the
//      same CPU with ξ☉ = ½ (midpoints, the code before) does not (the wrong variant).
//   2. Averaged over frames, the jittered light is nearer the converged light than the midpoint light
//      at the same sample counts (the primary samples held at their midpoints), on the CPU and the GPU.
import { loadConfigFile } from '../fixtures.js';
import { gate, compareImages, sig } from './common.js';
import { tierConfig } from './lesson-04.js';
import { renderReferenceParallel } from '../reference/parallel.js';
import { relativeRmse } from '../metrics.js';
import { blueNoiseTile } from '../../examples/webgpu-weather-volume-clouds/noise/blueNoise.js';
import { GOLDEN, PLASTIC2 } from '../../examples/webgpu-weather-volume-clouds/state/CloudState.js';

const f32 = Math.fround, fract = (v) => v - Math.floor(v);

/** The march kernel's ξ and ξ☉ of frame k at every pixel (float32, as the GPU computes them). */
export function frameOffsets(k, W, H) {
  const { values, size } = blueNoiseTile(), first = new Float64Array(W * H), light = new Float64Array(W * H);
  const a = f32(fract(k * GOLDEN)), b = f32(fract(k * PLASTIC2)), half = size >> 1;
  for (let y = 0; y < H; y++) for (let x = 0; x < W; x++) {
    first[y * W + x] = fract(f32(f32(values[(y % size) * size + (x % size)]) + a));
    light[y * W + x] = fract(f32(f32(values[((y + half) % size) * size + ((x + half) % size)]) + b));
  }
  return { first, light };
}

/** Sun and column sample counts of the fixture: few, so their bias is large enough to see. */
const LIGHT = { lightSteps: 3, columnSteps: 2 }, PRIMARY = 32, FRAMES = [3, 10], AVERAGED = 64;
/** The jittered average must beat the midpoints by this factor (deterministic: a fixed tile, fixed frames). */
const BIAS_RATIO = 0.8;
export const MIRROR_RMSE = 0.005;   // referenceGates' GPU-vs-CPU tolerance

function fixtureConfig(march) {
  const fx = loadConfigFile('validation/fixtures/weather-above.json'), raw = structuredClone(fx.config);
  // The escape-weighted octaves and the sky light read the columns; the sun's samples light the tops.
  raw.lighting = { columnSteps: LIGHT.columnSteps, multipleScattering: { enabled: true }, skyLight: { enabled: true } };
  return { fx, config: tierConfig(raw, { primarySteps: PRIMARY, lightSteps: LIGHT.lightSteps, ...march }) };
}

export async function lightJitterGates({ lab, log }) {
  const gates = [], tables = [];
  log('  jittered light samples: GPU frames vs the CPU integrator with the same offsets (weather-above, 40×24)');
  const { fx, config } = fixtureConfig({ offset: 'blueNoise', lightOffset: 'blueNoise' });
  const W = config.camera.width, H = config.camera.height;
  const g = await lab.render(config, fx.weatherMap, { frames: [0, ...FRAMES], readNoise: true });
  const data = { weatherMap: fx.weatherMap, shape: g.shape, detail: g.detail }, steps = { primarySteps: PRIMARY, lightSteps: LIGHT.lightSteps, subpixel: 1 };
  const rows = [];
  let worst = 0, worstMid = Infinity;
  for (const k of FRAMES) {
    const o = frameOffsets(k, W, H);
    const jit = await renderReferenceParallel(config, data, { ...steps, firstSampleOffsets: o.first, lightSampleOffsets: o.light });
    const mid = await renderReferenceParallel(config, data, { ...steps, firstSampleOffsets: o.first });
    const frame = g.frames[1 + FRAMES.indexOf(k)];
    const eJ = compareImages(frame, jit).rmse, eM = compareImages(frame, mid).rmse;
    worst = Math.max(worst, eJ); worstMid = Math.min(worstMid, eM);
    rows.push([`frame ${k}`, sig(eJ), sig(eM)]);
  }
  gates.push(gate('light-jitter-gpu-matches-cpu', `relative RMSE of L, GPU frame vs CPU float64 with that frame's ξ and ξ☉ per pixel (worst of frames ${FRAMES.join(', ')})`, worst, MIRROR_RMSE, worst <= MIRROR_RMSE));
  gates.push(gate('light-jitter-midpoint-variant-fails', `relative RMSE of L, GPU frame vs CPU with ξ☉ = ½ (midpoint light samples, the code before; must exceed ${MIRROR_RMSE}, best of frames)`, worstMid, MIRROR_RMSE, worstMid > MIRROR_RMSE));
  tables.push({ title: `Jittered light samples: one GPU frame against the CPU float64 integrator (weather-above 40×24, ${PRIMARY} primary steps, ${LIGHT.lightSteps} sun steps, ${LIGHT.columnSteps} column samples per band, octaves and sky light on)`,
    columns: ['frame', 'rel. RMSE vs CPU, same ξ and ξ☉', 'rel. RMSE vs CPU, same ξ, ξ☉ = ½'], rows });

  // 2. Bias: with the primary samples fixed (midpoints, so only the light samples vary), the frame
  // average against the same march with converged light (CPU: 64 sun steps, 16 column samples per band).
  log(`  jittered light samples: ${AVERAGED}-frame averages vs converged light (primary samples fixed)`);
  const still = fixtureConfig({ offset: 'fixed', lightOffset: 'blueNoise' }).config;
  const gs = await lab.render(still, fx.weatherMap, { frames: Array.from({ length: AVERAGED }, (_, k) => k) });
  const fine = structuredClone(still);
  fine.lighting.columnSteps = 16;
  const fineL = (await renderReferenceParallel(fine, data, { primarySteps: PRIMARY, lightSteps: 64, subpixel: 1 })).radiance;
  const midL = (await renderReferenceParallel(still, data, steps)).radiance;
  const jitL = new Float64Array(fineL.length), gpuL = new Float64Array(fineL.length);
  for (let k = 0; k < AVERAGED; k++) {
    const r = (await renderReferenceParallel(still, data, { ...steps, lightSampleOffsets: frameOffsets(k, W, H).light })).radiance;
    for (let i = 0; i < r.length; i++) jitL[i] += r[i] / AVERAGED;
    const f = gs.frames[k];
    for (let i = 0, j = 0; i < f.length; i += 4, j += 3) for (let c = 0; c < 3; c++) gpuL[j + c] += f[i + c] / AVERAGED;
  }
  const eMid = relativeRmse(midL, fineL), eJit = relativeRmse(jitL, fineL), eGpu = relativeRmse(gpuL, fineL);
  gates.push(gate('light-jitter-lowers-bias', `rel. RMSE vs converged light, ${AVERAGED}-frame average of jittered light samples ÷ midpoint light samples (CPU float64; the midpoint variant gives 1; must be < ${BIAS_RATIO})`, eJit / eMid, BIAS_RATIO, eJit / eMid < BIAS_RATIO));
  gates.push(gate('light-jitter-gpu-average', `rel. RMSE vs converged light, the GPU's ${AVERAGED}-frame average ÷ the midpoint light samples' (must be < ${BIAS_RATIO})`, eGpu / eMid, BIAS_RATIO, eGpu / eMid < BIAS_RATIO));
  tables.push({ title: `Light samples over ${AVERAGED} frames, primary samples fixed at the midpoints, against the same march with converged light (64 sun steps, 16 column samples per band; CPU float64)`,
    columns: ['light samples', 'rel. RMSE vs converged light'],
    rows: [['midpoints (ξ☉ = ½), CPU', sig(eMid)], [`jittered (ξ☉ per pixel and frame), CPU, ${AVERAGED}-frame average`, sig(eJit)], [`jittered, GPU, ${AVERAGED}-frame average`, sig(eGpu)]] });
  return { gates, tables };
}
