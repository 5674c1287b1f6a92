// Lesson 07 live example: lesson 03's two-layer sky lit three ways — single scattering, + the fitted
// octaves, + sky and ground light — each GPU readback checked in the page against the CPU reference
// with the same approximations; the black-sky identity; and the energy bound of the shipped octaves.
import { validateCloudConfig } from '../../examples/webgpu-weather-volume-clouds/config/index.js';
import { scatteringOctaves, escapeKappa } from '../../examples/webgpu-weather-volume-clouds/medium/shell.js';
import { worstSunFluxRatio } from '../../examples/webgpu-weather-volume-clouds/medium/energy.js';
import { renderAndRead } from '../../validation/gpu/CloudFrame.js';
import { readVolume } from '../../validation/gpu/readback.js';
import { createLessonRenderer, fetchJson, drawReadback, normalizedOrThrow } from '../../validation/gpu/present.js';
import { renderReference } from '../../validation/reference/integrator.js';
import { weatherMapFor } from '../../validation/fixtures/weather-maps.js';

const relRmse = (a, b) => { let n = 0, d = 0; for (let i = 0; i < b.length; i++) { n += (a[i] - b[i]) ** 2; d += b[i] ** 2; } return Math.sqrt(n / d); };
const SKY = { radiance: [0.25, 0.32, 0.45], groundAlbedo: 0.1 };

export default async function run(container) {
  const renderer = await createLessonRenderer(container);
  const raw = await fetchJson(new URL('../03-weather-density/live.json', import.meta.url));
  const weatherMapData = weatherMapFor('weather-two-layer.f32');
  const variant = (lighting, sky) => normalizedOrThrow(validateCloudConfig, { ...raw, lighting, ...(sky ? { sky } : {}) });
  const OFF = { multipleScattering: { enabled: false }, skyLight: { enabled: false } };
  const cases = [
    ['single scattering', variant(OFF)],
    ['+ fitted octaves', variant({ ...OFF, multipleScattering: { enabled: true } })],
    ['+ sky and ground light', variant({ multipleScattering: { enabled: true }, skyLight: { enabled: true } }, SKY)],
  ];
  const gates = [];
  let data = null;
  for (const [label, config] of cases) {
    const g = await renderAndRead(renderer, config, { weatherMapData, keep: !data });
    if (!data) {
      const { shape, detail } = config.medium.density.noise;
      data = { weatherMap: weatherMapData, shape: await readVolume(renderer, g.frame.sky.textures.shape, shape.size), detail: await readVolume(renderer, g.frame.sky.textures.detail, detail.size) };
      g.frame.dispose();
    }
    drawReadback(container, g.preview, config.camera.width, config.camera.height, label, 6);
    const ref = renderReference(config, data, config.march);
    const L = Float64Array.from({ length: ref.radiance.length }, (_, i) => g.radiance[4 * Math.floor(i / 3) + (i % 3)]);
    const e = relRmse(L, ref.radiance);
    gates.push({ id: `${label}: GPU vs CPU`, metric: 'relative RMSE of L (same approximations, same noise)', value: e, threshold: 0.01, pass: e <= 0.01 });
  }
  // A black sky compiled in adds exactly nothing.
  const [a, b] = [await renderAndRead(renderer, cases[1][1], { weatherMapData }),
    await renderAndRead(renderer, variant({ multipleScattering: { enabled: true }, skyLight: { enabled: true } }, { radiance: [0, 0, 0], groundAlbedo: 0 }), { weatherMapData })];
  let differ = 0; for (let i = 0; i < a.radiance.length; i++) if (a.radiance[i] !== b.radiance[i]) differ++;
  gates.push({ id: 'black sky = sun only', metric: 'texels that differ (sky light compiled, black sky vs off)', value: differ, threshold: 0, pass: differ === 0 });
  // The shipped octaves inside the energy bound for this phase.
  const lit = cases[1][1];
  const w = worstSunFluxRatio(lit.medium.phase, scatteringOctaves(lit.lighting), escapeKappa(lit.lighting));
  gates.push({ id: 'energy bound', metric: `worst slab F_out/F_in of the shipped octaves (τ ${w.tau}, μ☉ ${w.muSun})`, value: w.ratio, threshold: 1, pass: w.ratio <= 1 });
  renderer.dispose();
  return { gates };
}
