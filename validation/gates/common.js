// Shared pieces of the gate modules: gate records and GPU-vs-CPU comparisons.
import { relativeRmse, fluxBias, splitRadianceT, stats } from '../metrics.js';
import { renderReferenceParallel } from '../reference/parallel.js';

/** A gate record: value compared with a threshold that can fail. */
export const gate = (id, metric, value, threshold, pass, note) => ({ id, metric, value, threshold, pass, ...(note ? { note } : {}) });

const coverage = (t) => Float64Array.from(t, (v) => 1 - v);

/** Density data for the CPU reference: the grid, or the weather map plus the GPU-generated noise read back once. */
export const referenceData = (fixture, gpu) => (fixture.config.medium.density.kind === 'weather'
  ? { weatherMap: fixture.weatherMap, shape: gpu.shape, detail: gpu.detail } : fixture.grid);

/** Render on the GPU (reading noise back for weather) and on the CPU; return the comparison numbers. */
export async function compareWithReference(lab, fixture, config, cpuSteps, renderOpts = {}) {
  const gpu = await lab.render(config, fixture.grid ?? fixture.weatherMap, { readNoise: true, ...renderOpts });
  const ref = await renderReferenceParallel(config, referenceData(fixture, gpu), cpuSteps);
  return { gpu, ref, ...compareImages(gpu.radiance, ref) };
}

/** rmse of L and of 1 − T, flux bias, NaN/Inf count of a GPU rgba readback against a CPU reference. */
export function compareImages(radianceT, ref) {
  const { L, T } = splitRadianceT(radianceT);
  const st = stats(radianceT);
  return { rmse: relativeRmse(L, ref.radiance), covRmse: relativeRmse(coverage(T), coverage(ref.transmittance)),
    bias: fluxBias(L, ref.radiance), nonFinite: st.nanCount + st.infCount, L, T };
}

/** The standard four gates of a GPU-vs-reference comparison. */
export function referenceGates(id, c, { rmse = 0.005, bias = 0.002, label = 'CPU reference' } = {}) {
  return [
    gate(`${id}-radiance-rmse`, `relative RMSE of L, GPU vs ${label}`, c.rmse, rmse, c.rmse <= rmse),
    gate(`${id}-coverage-rmse`, `relative RMSE of 1 − T, GPU vs ${label}`, c.covRmse, rmse, c.covRmse <= rmse),
    gate(`${id}-flux-bias`, `|flux bias| of L, GPU vs ${label}`, Math.abs(c.bias), bias, Math.abs(c.bias) <= bias),
    gate(`${id}-nan-inf`, 'NaN + Inf texels in cloudRadiance', c.nonFinite, 0, c.nonFinite === 0),
    gate(`${id}-no-gpu-errors`, 'WebGPU validation errors', c.gpu.errors.length, 0, c.gpu.errors.length === 0, c.gpu.errors.join(' | ') || undefined),
  ];
}

export const meanCounter = (counters) => { let s = 0; for (const v of counters) s += v; return s / counters.length; };

/** Round for tables: 3 significant digits. */
export const sig = (v) => (v === 0 ? 0 : +v.toPrecision(3));
