// Lesson 04 live example: at 12 primary steps, a fixed midpoint offset bands; a blue-noise offset
// averaged over 16 frames converges. Both are compared in the page with a converged CPU march.
import { validateCloudConfig } from '../../examples/webgpu-weather-volume-clouds/config/index.js';
import { renderAndRead } from '../../validation/gpu/CloudFrame.js';
import { readVolume } from '../../validation/gpu/readback.js';
import { createLessonRenderer, fetchJson, drawReadback, normalizedOrThrow } from '../../validation/gpu/present.js';
import { renderReference } from '../../validation/reference/integrator.js';
import { weatherMapFor } from '../../validation/fixtures/weather-maps.js';

const FRAMES = 16, STEPS = 12;

function rmse(rgba, ref) {
  let n = 0, d = 0;
  for (let i = 0; i < ref.length; i++) { const g = rgba[4 * Math.floor(i / 3) + (i % 3)]; n += (g - ref[i]) ** 2; d += ref[i] ** 2; }
  return Math.sqrt(n / d);
}

export default async function run(container) {
  const renderer = await createLessonRenderer(container);
  const raw = await fetchJson(new URL('../03-weather-density/live.json', import.meta.url));
  const weatherMapData = weatherMapFor('weather-two-layer.f32');
  // Light samples at their midpoints in every config (lesson 10 jitters them): the first-sample offset alone is compared.
  const cfg = (march) => normalizedOrThrow(validateCloudConfig, { ...raw, march: { ...raw.march, lightOffset: 'fixed', ...march } });
  const fixed = cfg({ primarySteps: STEPS }), jitter = cfg({ primarySteps: STEPS, offset: 'blueNoise' });
  const gF = await renderAndRead(renderer, fixed, { weatherMapData, keep: true });
  const { shape, detail } = fixed.medium.density.noise;
  const data = { weatherMap: weatherMapData, shape: await readVolume(renderer, gF.frame.sky.textures.shape, shape.size),
    detail: await readVolume(renderer, gF.frame.sky.textures.detail, detail.size) };
  gF.frame.dispose();
  const gJ = await renderAndRead(renderer, jitter, { weatherMapData, frames: Array.from({ length: FRAMES }, (_, k) => k) });
  const avg = new Float32Array(gJ.radiance.length);
  for (const f of gJ.frames) for (let i = 0; i < f.length; i++) avg[i] += f[i] / FRAMES;
  const converged = cfg({ primarySteps: 512 });
  const ref = renderReference(converged, data, converged.march);
  const eF = rmse(gF.radiance, ref.radiance), eJ = rmse(avg, ref.radiance);
  drawReadback(container, gF.preview, fixed.camera.width, fixed.camera.height, `${STEPS} steps, fixed midpoint offset (relative RMSE ${eF.toFixed(4)})`);
  drawReadback(container, gJ.preview, fixed.camera.width, fixed.camera.height, `${STEPS} steps, blue-noise offset, one frame`);
  renderer.dispose();
  return { gates: [{ id: 'jitter-average-beats-fixed', metric: `rel. RMSE vs converged, ${FRAMES}-frame blue-noise average ÷ fixed`, value: eJ / eF, threshold: 1, pass: eJ < eF }] };
}
