// Lesson 05 live example: the same broad-coverage view marched with and without macrocells. The page
// checks that the picture does not change, that no occupied sample was skipped (debug counter), and
// shows the fetch reduction the grid bought.
import { validateCloudConfig } from '../../examples/webgpu-weather-volume-clouds/config/index.js';
import { renderAndRead } from '../../validation/gpu/CloudFrame.js';
import { createLessonRenderer, fetchJson, drawReadback, normalizedOrThrow } from '../../validation/gpu/present.js';
import { weatherMapFor } from '../../validation/fixtures/weather-maps.js';

const mean = (a) => a.reduce((s, v) => s + v, 0) / a.length;

export default async function run(container) {
  const renderer = await createLessonRenderer(container);
  const raw = await fetchJson(new URL('./live.json', import.meta.url));
  const weatherMapData = weatherMapFor('weather-coverage-30.f32');
  const macro = normalizedOrThrow(validateCloudConfig, raw);
  const plain = normalizedOrThrow(validateCloudConfig, { ...raw, march: { ...raw.march, emptySpaceSkipping: 'altitudeIntervals' } });
  const a = await renderAndRead(renderer, plain, { weatherMapData });
  const b = await renderAndRead(renderer, macro, { weatherMapData, debugSkipped: true });
  let num = 0, den = 0, dT = 0;
  for (let i = 0; i < a.radiance.length; i++) {
    if (i % 4 === 3) dT = Math.max(dT, Math.abs(a.radiance[i] - b.radiance[i]));
    else { num += (a.radiance[i] - b.radiance[i]) ** 2; den += a.radiance[i] ** 2; }
  }
  const dL = Math.sqrt(num / den), occ = b.occupiedSkipped.reduce((s, v) => s + v, 0), ratio = mean(a.counters) / mean(b.counters);
  drawReadback(container, b.preview, macro.camera.width, macro.camera.height,
    `30 % coverage with macrocells: ${mean(a.counters).toFixed(0)} → ${mean(b.counters).toFixed(0)} density fetches per pixel (${ratio.toFixed(2)}×), ${mean(b.skipped).toFixed(0)} lattice samples skipped per pixel.`);
  renderer.dispose();
  return { gates: [
    { id: 'picture-unchanged', metric: 'relative RMSE of L, macrocells vs altitude intervals', value: dL, threshold: 1e-4, pass: dL <= 1e-4 },
    { id: 'transmittance-unchanged', metric: 'max |ΔT|', value: dT, threshold: 1e-4, pass: dT <= 1e-4 },
    { id: 'no-occupied-sample-skipped', metric: 'skipped samples with ρ > 0 (debug counter)', value: occ, threshold: 0, pass: occ === 0 },
    { id: 'fewer-fetches', metric: 'density fetches, intervals ÷ macrocells (must exceed 1)', value: ratio, threshold: 1, pass: ratio > 1 },
  ] };
}
