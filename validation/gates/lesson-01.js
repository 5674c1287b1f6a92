// Lesson 01 gates: the Beer–Lambert march on the GPU against closed forms and the CPU reference.
import { layerClosedFormImage } from '../reference/closed-forms.js';
import { renderReferenceParallel } from '../reference/parallel.js';
import { relativeRmse, fluxBias, maxRelativeError, maxAbsError, splitRadianceT, stats, percentile } from '../metrics.js';
import { loadConfigFile } from '../fixtures.js';
import { makeBundle, validateBundle } from '../bundle.js';
import { validateCloudConfig } from '../../examples/webgpu-weather-volume-clouds/config/index.js';
import { thickSlabConfig, thickSlabClosedForm, fluxError, THICK_BETAS, REALTIME_BETAS } from '../thick-slab.js';

export const LESSON = '01-beer-lambert';

/** Reference steps for the CPU oracle: 2× the GPU's primary and light steps (its own convergence is unit-tested). */
const CPU_STEPS = { primarySteps: 256, lightSteps: 64, subpixel: 4 };

const gate = (id, metric, value, threshold, pass, note) => ({ id, metric, value, threshold, pass, ...(note ? { note } : {}) });

async function layerGates(lab, file, side) {
  const { id, config, raw } = loadConfigFile(file);
  const gpu = await lab.render(config, null);
  const { L, T } = splitRadianceT(gpu.radiance);
  const cf = layerClosedFormImage(config, side);
  const gates = [
    gate(`${id}-transmittance`, 'max |T_gpu − e^(−τ/μ)|', maxAbsError(T, cf.T), 1e-3, maxAbsError(T, cf.T) <= 1e-3),
    gate(`${id}-single-scattering`, 'max relative error of L vs closed form', maxRelativeError(L, cf.L), 0.005, maxRelativeError(L, cf.L) <= 0.005,
      side === 'below-mu-eq-mu0' ? `μ = μ0 limit; rays within ${cf.maxMuOffset.toExponential(1)} of μ0` : undefined),
    gate(`${id}-no-gpu-errors`, 'WebGPU validation errors', gpu.errors.length, 0, gpu.errors.length === 0, gpu.errors.join(' | ') || undefined),
  ];
  return { id, config, raw, gpu, gates };
}

/**
 * @param {{ lab: Awaited<ReturnType<import('../harness.js').openLab>>, log: (s: string) => void }} ctx
 */
export async function runGates({ lab, log }) {
  const adapter = lab.adapter;
  const gates = [], bundles = [], tables = [], images = [];

  for (const [file, side] of [['validation/fixtures/layer-below.json', 'below'], ['validation/fixtures/layer-below-mu-eq-mu0.json', 'below-mu-eq-mu0'],
    ['validation/fixtures/layer-above.json', 'above']]) {
    log(`  ${file}`);
    const r = await layerGates(lab, file, side);
    gates.push(...r.gates);
    bundles.push({ id: r.id, bundle: makeBundle({ fixtureId: r.id, config: r.config, raw: r.raw, adapter, render: r.gpu, gates: r.gates }) });
  }

  // Voxel blob vs the CPU float64 integrator.
  log('  validation/fixtures/blob.json (GPU, then CPU reference)');
  const blob = loadConfigFile('validation/fixtures/blob.json');
  const gpu = await lab.render(blob.config, blob.grid, { timingFrames: 5 });
  const ref = await renderReferenceParallel(blob.config, blob.grid, CPU_STEPS);
  const { L, T } = splitRadianceT(gpu.radiance);
  const cov = (t) => Float64Array.from(t, (v) => 1 - v);
  const rmse = relativeRmse(L, ref.radiance), bias = fluxBias(L, ref.radiance), covRmse = relativeRmse(cov(T), cov(ref.transmittance));
  const st = stats(gpu.radiance);
  const blobGates = [
    gate('blob-radiance-rmse', 'relative RMSE of L, GPU vs CPU reference', rmse, 0.005, rmse <= 0.005),
    gate('blob-coverage-rmse', 'relative RMSE of 1 − T, GPU vs CPU reference', covRmse, 0.005, covRmse <= 0.005),
    gate('blob-flux-bias', '|flux bias| of L, GPU vs CPU reference', Math.abs(bias), 0.002, Math.abs(bias) <= 0.002),
    gate('blob-nan-inf', 'NaN + Inf texels in cloudRadiance', st.nanCount + st.infCount, 0, st.nanCount + st.infCount === 0),
    gate('blob-no-gpu-errors', 'WebGPU validation errors', gpu.errors.length, 0, gpu.errors.length === 0, gpu.errors.join(' | ') || undefined),
  ];
  // The GPU counter counts what the CPU oracle counts at the same steps (1 per primary sample, the light
  // steps of every sample with ρ > 0; at this fixed offset the sample is the step's centre, so no decision fetch); the two may differ only where float32 and float64 disagree on ρ > 0.
  let cpuFetch = 0, gpuFetch = 0;
  for (let i = 0; i < ref.fetches.length; i++) { cpuFetch += ref.fetches[i]; gpuFetch += gpu.counters[i]; }
  const same = await renderReferenceParallel(blob.config, blob.grid, { primarySteps: blob.config.march.primarySteps, lightSteps: blob.config.march.lightSteps, subpixel: blob.config.march.subpixel });
  let cpuSame = 0; for (const v of same.fetches) cpuSame += v;
  const counterErr = Math.abs(gpuFetch - cpuSame) / cpuSame;
  blobGates.push(gate('blob-fetch-counter-matches-cpu', '|GPU densityFetchesPerPixel − CPU count at the same steps| / CPU', counterErr, 0.005, counterErr <= 0.005));
  gates.push(...blobGates);

  // Deliberately wrong variants: the same gate must fail for them.
  const flipped = structuredClone(blob.config);
  flipped.sun.directionToSun = flipped.sun.directionToSun.map((v) => -v);
  const gFlip = splitRadianceT((await lab.render(flipped, blob.grid)).radiance);
  const flipRmse = relativeRmse(gFlip.L, ref.radiance);
  gates.push(gate('blob-wrong-sun-is-caught', 'relative RMSE with the sun flipped (the blob gate must reject it: value > 0.005)', flipRmse, 0.005, flipRmse > 0.005));
  const noScatterScale = structuredClone(blob.config);
  noScatterScale.medium.betaS = noScatterScale.medium.betaS.map((v) => v * 1.02);   // a 2 % coefficient slip
  const gSlip = splitRadianceT((await lab.render(noScatterScale, blob.grid)).radiance);
  const slipBias = Math.abs(fluxBias(gSlip.L, ref.radiance));
  gates.push(gate('blob-2pct-betaS-slip-is-caught', '|flux bias| with βs off by 2 % (must exceed 0.002)', slipBias, 0.002, slipBias > 0.002));

  // Cost and error against primary step count (light steps at the tier's 32): what the march buys.
  log('  step sweep');
  const sweep = [];
  let coarse = null;
  for (const steps of [8, 16, 32, 64, 128]) {
    const c = structuredClone(blob.config); c.march.primarySteps = steps;
    const g = await lab.render(c, blob.grid, { timingFrames: 5 });
    if (steps === 8) coarse = { config: c, gpu: g };
    const s = splitRadianceT(g.radiance);
    let f = 0; for (const v of g.counters) f += v;
    const ms = g.timings.samplesMs;
    sweep.push([steps, +(f / g.counters.length).toFixed(0), +relativeRmse(s.L, ref.radiance).toExponential(2),
      +percentile(ms, 50).toFixed(1), +percentile(ms, 95).toFixed(1)]);
  }
  tables.push({ title: 'Primary steps vs error and cost on the voxel blob (light steps 32, 4×4 sub-pixel rays; ms are SwiftShader relative work, one run, 5 frames each)',
    columns: ['primary steps', 'density fetches / pixel', 'relative RMSE vs CPU', 'march p50 ms', 'march p95 ms'], rows: sweep });
  // At 8 steps most of the blob's steps are split and its sun optical depth curves along them: the GPU's
  // split (the sun marched at every substep) against the CPU's at the same steps, image and fetch count,
  // and against the CPU's "splitEnds" (the sun at the step's two ends), which the same gate must reject.
  const cpuAt = (config) => renderReferenceParallel(config, blob.grid, { primarySteps: 8, lightSteps: config.march.lightSteps, subpixel: config.march.subpixel });
  const refSplit = await cpuAt(coarse.config), refEnds = await cpuAt({ ...coarse.config, march: { ...coarse.config.march, thickSteps: 'splitEnds' } });
  const L8 = splitRadianceT(coarse.gpu.radiance).L, splitRmse = relativeRmse(L8, refSplit.radiance), endsRmse = relativeRmse(L8, refEnds.radiance);
  let gpu8 = 0, cpu8 = 0; for (let i = 0; i < refSplit.fetches.length; i++) { gpu8 += coarse.gpu.counters[i]; cpu8 += refSplit.fetches[i]; }
  const count8 = Math.abs(gpu8 - cpu8) / cpu8;
  gates.push(gate('blob-8-steps-split-matches-cpu', 'relative RMSE of L, GPU vs CPU at 8 primary steps (split steps, the sun marched per substep)', splitRmse, 0.005, splitRmse <= 0.005));
  gates.push(gate('blob-8-steps-fetch-counter-matches-cpu', '|GPU − CPU density fetches| / CPU at 8 primary steps', count8, 0.005, count8 <= 0.005));
  gates.push(gate('blob-8-steps-sun-at-ends-is-caught', 'the same RMSE against the CPU with the sun at each split step\'s two ends ("splitEnds"; must exceed 0.005)', endsRmse, 0.005, endsRmse > 0.005));

  gates.push(...await thickStepGates(lab, log, tables));
  gates.push(...await outputTransformGates(lab, log, blob));

  const ms = gpu.timings.samplesMs;
  const timings = { method: gpu.timings.method, samples: ms.length, p50: percentile(ms, 50), p95: percentile(ms, 95), unit: 'ms',
    note: 'SwiftShader (CPU) timings: relative work only, not GPU time' };
  const blobBundle = makeBundle({ fixtureId: blob.id, config: blob.config, raw: blob.raw, gridBytes: blob.gridBytes, adapter, render: gpu, gates: blobGates, timings });
  bundles.push({ id: blob.id, bundle: blobBundle });
  images.push({ name: `${LESSON}-blob.png`, rgba: gpu.preview, width: gpu.width, height: gpu.height, scale: 4,
    caption: `Voxel blob, reference quality, GPU readback (${gpu.width}×${gpu.height}, AgX, sRGB; shown 4× nearest)` });

  for (const { id, bundle } of bundles) {
    const v = validateBundle(bundle);
    gates.push(gate(`${id}-bundle-schema-v2`, 'evidence bundle schema errors', v.errors.length, 0, v.ok, v.errors.slice(0, 3).join(' | ') || undefined));
  }
  tables.unshift({ title: 'Blob fixture counters (GPU, counted in the kernel)', columns: ['counter', 'value'],
    rows: [['densityFetchesPerPixel', +blobBundle.counters.densityFetchesPerPixel.toFixed(1)],
      ['CPU reference fetches / pixel (256/64 steps)', +(cpuFetch / ref.fetches.length).toFixed(1)], ['GPU fetches / pixel (sum)', +(gpuFetch / ref.fetches.length).toFixed(1)]] });
  return { gates, bundles, tables, images };
}

/** Declared single-frame budgets of the thick-slab sweep (relative error of L vs the closed form). */
export const THICK_BUDGETS = Object.freeze({ reference: 0.01, ultra: 0.01, high: 0.02, default: 0.04, reduced: 0.08 });

/**
 * Issue 11 §1: the thick slab (validation/thick-slab.js) on the GPU against its closed form. The
 * reference tier over βt 0.01–10 m⁻¹ from above and below; the real-time tiers at their shipped march
 * (blue-noise offset, adaptive steps, early exit; only the lighting approximations off) over 0.01–0.3;
 * and the old midpoint source ("thickSteps": "midpoint"), which the same gate must reject.
 */
export async function thickStepGates(lab, log, tables) {
  log('  thick slab (βt 0.01–10 m⁻¹, closed form)');
  const gates = [], rows = [];
  const errorOf = async (betaS, side, quality, march = {}) => {
    const r = validateCloudConfig(thickSlabConfig(betaS, side, quality, march));
    if (!r.ok) throw new Error(`thick slab config: ${r.errors.map((e) => e.message).join('; ')}`);
    const g = await lab.render(r.normalized, null);
    const st = stats(g.radiance);
    return { err: fluxError(splitRadianceT(g.radiance).L, thickSlabClosedForm(r.normalized)), bad: st.nanCount + st.infCount + g.errors.length };
  };
  const pct = (v) => +(100 * v).toFixed(2);
  for (const quality of Object.keys(THICK_BUDGETS)) {
    const betas = quality === 'reference' ? THICK_BETAS : REALTIME_BETAS, budget = THICK_BUDGETS[quality];
    for (const side of ['above', 'below']) {
      const after = [], before = [];
      for (const b of betas) {
        const a = await errorOf(b, side, quality);
        after.push(a.err);
        gates.push(gate(`thick-slab-${quality}-${side}-${b}`, `|relative error of L| vs closed form, βt ${b} m⁻¹, camera ${side}`, Math.abs(a.err), budget,
          Math.abs(a.err) <= budget && a.bad === 0, a.bad ? `${a.bad} non-finite texels or GPU errors` : undefined));
        if (side === 'above') before.push((await errorOf(b, side, quality, { thickSteps: 'midpoint' })).err);
      }
      if (side === 'above') {
        rows.push([quality, 'midpoint source (before)', ...before.map(pct)], [quality, 'split thick steps (after)', ...after.map(pct)]);
        // The wrong variant must fail the same budget at βt = 0.3 m⁻¹, or the gate proves nothing.
        const wrong = before[betas.indexOf(0.3)];
        gates.push(gate(`thick-slab-${quality}-midpoint-is-caught`, `|relative error| of the midpoint source at βt 0.3 m⁻¹ (must exceed ${budget})`, Math.abs(wrong), budget, Math.abs(wrong) > budget));
      }
    }
  }
  tables.push({ title: 'Thick slab from above (1 km, μ0 = 0.5, g = 0.5, βa = 0): relative error of L (%) vs the closed form, GPU, one frame at the shipped march (real-time tiers: lighting approximations off)',
    columns: ['tier', 'scheme', ...THICK_BETAS.map((b) => `βt ${b}`)], rows: rows.map((r) => [...r, ...Array(2 + THICK_BETAS.length - r.length).fill('–')]) });
  return gates;
}

/** sRGB transfer (IEC 61966-2-1), as three's sRGBTransferOETF. */
const srgb = (c) => (c > 0.0031308 ? 1.055 * c ** (1 / 2.4) - 0.055 : 12.92 * c);
/** Khronos PBR Neutral tone mapping (the published reference formula; three's NeutralToneMapping). */
export function neutralToneMap([r, g, b]) {
  const start = 0.8 - 0.04, desat = 0.15, x = Math.min(r, g, b), offset = x < 0.08 ? x - 6.25 * x * x : 0.04;
  let c = [r - offset, g - offset, b - offset];
  const peak = Math.max(...c);
  if (peak < start) return c;
  const d = 1 - start, newPeak = 1 - (d * d) / (peak + d - start);
  c = c.map((v) => (v * newPeak) / peak);
  const k = 1 - 1 / (desat * (peak - newPeak) + 1);
  return c.map((v) => v * (1 - k) + newPeak * k);
}

/**
 * The app's single output transform, checked numerically: the composite read back after the CLI's
 * renderOutput() against exposure → tone map → sRGB applied on the CPU to the read-back cloud
 * radiance and transmittance over the known background. A missing sRGB step or a doubled exposure
 * must fail the same comparison.
 */
export async function outputTransformGates(lab, log, blob) {
  log('  output transform (tone map + sRGB, numeric)');
  const gates = [], background = [0.1, 0.2, 0.3], exposure = 1.7;
  for (const toneMapping of ['none', 'neutral']) {
    const c = structuredClone(blob.config);
    c.output = { toneMapping, exposure }; c.background = background;
    const g = await lab.render(c, blob.grid);
    const tm = toneMapping === 'none' ? (v) => v : neutralToneMap;
    const expect = (variant) => {
      let worst = 0;
      for (let i = 0; i < g.width * g.height; i++) {
        const T = g.radiance[4 * i + 3], e = variant === 'double-exposure' ? exposure * exposure : exposure;
        const mapped = tm([0, 1, 2].map((k) => e * (background[k] * T + g.radiance[4 * i + k])));
        for (let k = 0; k < 3; k++) {
          const want = variant === 'no-srgb' ? mapped[k] : srgb(mapped[k]);
          worst = Math.max(worst, Math.abs(g.preview[4 * i + k] - want));
        }
      }
      return worst;
    };
    const ok = expect('right'), noSrgb = expect('no-srgb'), twice = expect('double-exposure');
    gates.push(gate(`output-transform-${toneMapping}`, `max |composite − sRGB(${toneMapping}(exposure·(background·T + L)))| (CPU from the readbacks)`, ok, 2e-3, ok <= 2e-3));
    gates.push(gate(`output-transform-${toneMapping}-wrong-variants-caught`, 'smaller of the same error without the sRGB step and with the exposure applied twice (must exceed 2e-3)', Math.min(noSrgb, twice), 2e-3, Math.min(noSrgb, twice) > 2e-3));
  }
  return gates;
}
