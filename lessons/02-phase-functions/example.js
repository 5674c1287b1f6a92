// Lesson 02 live example: the same slab under different phase functions, each checked in the page
// against the closed form (GPU readback) and for normalization (numerical integral).
import { validateCloudConfig } from '../../examples/webgpu-weather-volume-clouds/config/index.js';
import { renderAndRead } from '../../validation/gpu/CloudFrame.js';
import { createLessonRenderer, fetchJson, drawReadback, normalizedOrThrow } from '../../validation/gpu/present.js';
import { evaluatePhase } from '../../examples/webgpu-weather-volume-clouds/medium/phase.js';
import { layerClosedFormImage } from '../../validation/reference/closed-forms.js';

const PHASES = [
  ['HG g = −0.5', { kind: 'hg', g: -0.5 }], ['isotropic', { kind: 'isotropic' }], ['HG g = 0.8', { kind: 'hg', g: 0.8 }],
  ['HG g = 0.95', { kind: 'hg', g: 0.95 }], ['dual lobe 0.85 / −0.3', { kind: 'dualLobe', g1: 0.85, g2: -0.3, w1: 0.75, w2: 0.25 }],
  ['Cornette–Shanks g = 0.8', { kind: 'cornetteShanks', g: 0.8 }],
];

/** 2π∫₋₁¹ p(μ) dμ by Simpson's rule with nodes packed toward μ = ±1. */
function sphereIntegral(phase, n = 20000) {
  const h = 2 / n; let sum = 0;
  for (let i = 0; i <= n; i++) {
    const s = -1 + i * h, mu = Math.sin((Math.PI * s) / 2), jac = (Math.PI / 2) * Math.cos((Math.PI * s) / 2);
    sum += (i === 0 || i === n ? 1 : i % 2 ? 4 : 2) * evaluatePhase(phase, mu) * jac;
  }
  return 2 * Math.PI * (h / 3) * sum;
}

export default async function run(container) {
  const renderer = await createLessonRenderer(container);
  const gates = [];
  const layerRaw = await fetchJson(new URL('../01-beer-lambert/layer-check.json', import.meta.url));
  const sceneRaw = await fetchJson(new URL('../01-beer-lambert/scene.json', import.meta.url));
  for (const [label, phase] of PHASES) {
    const norm = sphereIntegral(normalizedOrThrow(validateCloudConfig, { ...layerRaw, medium: { ...layerRaw.medium, phase } }).medium.phase);
    gates.push({ id: `normalized ${label}`, metric: '|2π∫p dμ − 1|', value: Math.abs(norm - 1), threshold: 1e-6, pass: Math.abs(norm - 1) <= 1e-6 });
    if (phase.kind !== 'hg') continue;
    // GPU vs closed form on the homogeneous layer (camera below, μ ≠ μ0).
    const layer = normalizedOrThrow(validateCloudConfig, { ...layerRaw, medium: { ...layerRaw.medium, phase } });
    const g = await renderAndRead(renderer, layer);
    const cf = layerClosedFormImage(layer, 'below');
    let worst = 0;
    for (let i = 0; i < cf.T.length; i++) for (let c = 0; c < 3; c++) worst = Math.max(worst, Math.abs(g.radiance[4 * i + c] - cf.L[3 * i + c]) / cf.L[3 * i + c]);
    gates.push({ id: `closed form ${label}`, metric: 'max relative error of L (GPU vs closed form)', value: worst, threshold: 0.005, pass: worst <= 0.005 });
  }
  // Looking toward the sun shows the forward peak; looking away shows the back-scatter lobe.
  for (const [label, phase] of [PHASES[1], PHASES[2], PHASES[4]]) {
    const c = normalizedOrThrow(validateCloudConfig, { ...sceneRaw, camera: { ...sceneRaw.camera, width: 48, height: 30, target: [1200, -4000, 3300] },
      medium: { ...sceneRaw.medium, phase }, march: { subpixel: 4, primarySteps: 64, lightSteps: 16 } });
    const g = await renderAndRead(renderer, c);
    drawReadback(container, g.preview, c.camera.width, c.camera.height, `${label}, looking toward the sun`, 5);
  }
  renderer.dispose();
  return { gates };
}
