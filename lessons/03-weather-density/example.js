// Lesson 03 live example: two weather layers (packed in one RGBA map) shaped by GPU-generated noise,
// marched only through their occupied altitude bands. The page reads the noise back once and runs
// the CPU oracle on the same textures, then checks that the far plane does not change the cost.
import { validateCloudConfig } from '../../examples/webgpu-weather-volume-clouds/config/index.js';
import { renderAndRead } from '../../validation/gpu/CloudFrame.js';
import { readVolume } from '../../validation/gpu/readback.js';
import { createLessonRenderer, fetchJson, drawReadback, normalizedOrThrow } from '../../validation/gpu/present.js';
import { renderReference } from '../../validation/reference/integrator.js';
import { weatherMapFor } from '../../validation/fixtures/weather-maps.js';

const relRmse = (a, b) => { let n = 0, d = 0; for (let i = 0; i < b.length; i++) { n += (a[i] - b[i]) ** 2; d += b[i] ** 2; } return Math.sqrt(n / d); };
const mean = (a) => a.reduce((s, v) => s + v, 0) / a.length;

export default async function run(container) {
  const renderer = await createLessonRenderer(container);
  const raw = await fetchJson(new URL('./live.json', import.meta.url));
  const config = normalizedOrThrow(validateCloudConfig, raw);
  const weatherMapData = weatherMapFor('weather-two-layer.f32');
  const g = await renderAndRead(renderer, config, { weatherMapData, keep: true });
  const { shape, detail } = config.medium.density.noise;
  const data = { weatherMap: weatherMapData, shape: await readVolume(renderer, g.frame.sky.textures.shape, shape.size),
    detail: await readVolume(renderer, g.frame.sky.textures.detail, detail.size) };
  g.frame.dispose();
  drawReadback(container, g.preview, config.camera.width, config.camera.height,
    `Two layers seen from the ground: bands ${config.medium.density.bands.map(([a, b]) => `${a}–${b} m`).join(' and ')}, the gap between them never marched.`);
  const ref = renderReference(config, data, config.march);
  const L = Float64Array.from({ length: ref.radiance.length }, (_, i) => g.radiance[4 * Math.floor(i / 3) + (i % 3)]);
  const cov = Float64Array.from(ref.transmittance, (_, i) => 1 - g.radiance[4 * i + 3]);
  const rmseL = relRmse(L, ref.radiance), rmseC = relRmse(cov, ref.transmittance.map((t) => 1 - t));
  const gates = [
    { id: 'weather-vs-cpu-oracle-L', metric: 'relative RMSE of L (GPU vs CPU on the same noise)', value: rmseL, threshold: 0.01, pass: rmseL <= 0.01 },
    { id: 'weather-vs-cpu-oracle-coverage', metric: 'relative RMSE of 1 − T', value: rmseC, threshold: 0.01, pass: rmseC <= 0.01 },
  ];
  const far = normalizedOrThrow(validateCloudConfig, { ...raw, camera: { ...raw.camera, far: 1e6 } });
  const gFar = await renderAndRead(renderer, far, { weatherMapData });
  const d = Math.abs(mean(gFar.counters) - mean(g.counters)) / mean(g.counters);
  gates.push({ id: 'far-plane-independent-cost', metric: '|Δ density fetches / pixel|, far 2e4 m vs 1e6 m (relative)', value: d, threshold: 0.05, pass: d <= 0.05 });
  renderer.dispose();
  return { gates };
}
