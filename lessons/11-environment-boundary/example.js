// Lesson 11 live example, in this page: the clouds() node standalone and bound to a scheduler —
// bound to its own snapshots it draws the same image; with the wind changing mid-way it draws the
// image of the integrated displacement (not of the last wind × the clock); an atmospheric factor is
// applied once (E·T, not E·T²).
import { validateCloudConfig } from '../../examples/webgpu-weather-volume-clouds/config/index.js';
import { BOUNDARY_SCENARIOS } from '../../validation/gpu/boundary.js';
import { createLessonRenderer, fetchJson, drawReadback, normalizedOrThrow } from '../../validation/gpu/present.js';

const relRmseL = (a, b) => { let n = 0, d = 0; for (let i = 0; i < b.length; i++) if (i % 4 < 3) { n += (a[i] - b[i]) ** 2; d += b[i] ** 2; } return Math.sqrt(n / d); };

export default async function run(container) {
  const renderer = await createLessonRenderer(container);
  const config = normalizedOrThrow(validateCloudConfig, await fetchJson(new URL('./live.json', import.meta.url)));
  const { width: W, height: H } = config.camera, T = 400, transmittance = [0.8, 0.7, 0.55];
  const b = await BOUNDARY_SCENARIOS.boundaryBinding(renderer, { config, data: null, time: T, wind2: [-6, 0, 9], transmittance });
  const preview = (v) => Float32Array.from(v, (x, i) => (i % 4 === 3 ? 1 : Math.min(1, x * 8)));
  drawReadback(container, preview(b.boundVarying.img), W, H, 'bound, the wind turned at 200 s (L × 8)', 6);
  drawReadback(container, preview(b.standaloneLastWind.img), W, H, 'the last wind × the clock (L × 8)', 6);
  let same = 0; for (let i = 0; i < b.standalone.img.length; i++) same = Math.max(same, Math.abs(b.standalone.img[i] - b.boundSame.img[i]));
  const eq = relRmseL(b.boundVarying.img, b.standaloneEquivalent.img), wrong = relRmseL(b.boundVarying.img, b.standaloneLastWind.img);
  const once = relRmseL(b.boundAttenuated.img, b.standaloneOnce.img), twice = relRmseL(b.boundAttenuated.img, b.standaloneTwice.img);
  const gates = [
    { id: 'bound = standalone', metric: 'max |Δ|, bound to its own snapshots vs standalone', value: same, threshold: 1e-6, pass: same <= 1e-6 },
    { id: 'wind integrated', metric: 'relative RMSE of L vs the constant wind D(t)/t', value: eq, threshold: 1e-4, pass: eq <= 1e-4 },
    { id: 'last-wind variant differs', metric: 'relative RMSE of L vs the last wind × the clock (must exceed 0.01)', value: wrong, threshold: 0.01, pass: wrong > 0.01 },
    { id: 'attenuation once', metric: 'relative RMSE of L vs standalone at E·T', value: once, threshold: 1e-6, pass: once <= 1e-6 },
    { id: 'double attenuation differs', metric: 'relative RMSE of L vs E·T² (must exceed 0.05)', value: twice, threshold: 0.05, pass: twice > 0.05 },
  ];
  renderer.dispose();
  return { gates };
}
