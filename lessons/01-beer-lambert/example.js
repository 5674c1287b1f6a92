// Lesson 01 live example: a homogeneous cloud slab over a ground plane with a tower that pokes
// through it, marched by the library's clouds() node inside the CLI's app (validation/gpu/CloudFrame.js).
// The page checks itself: the GPU readback against the CPU float64 reference, including the
// opaque-depth clip at the tower, and a homogeneous layer against its closed form.
import { Scene, Color, Mesh, BoxGeometry, PlaneGeometry, MeshBasicMaterial, LinearSRGBColorSpace } from 'three/webgpu';
import { validateCloudConfig } from '../../examples/webgpu-weather-volume-clouds/config/index.js';
import { renderAndRead } from '../../validation/gpu/CloudFrame.js';
import { createLessonRenderer, drawReadback } from '../../validation/gpu/present.js';
import { cameraBasis, rayDirection } from '../../examples/webgpu-weather-volume-clouds/camera-model.js';
import { renderReference, rayBox } from '../../validation/reference/integrator.js';
import { layerClosedFormImage } from '../../validation/reference/closed-forms.js';

const TOWER = { min: [-400, -3400, 0], max: [400, -2600, 1437] };   // metres; crosses the slab base at 1000 m

async function loadConfig(url) {
  const r = validateCloudConfig(await (await fetch(url)).json());
  if (!r.ok) throw new Error(r.errors.map((e) => e.message).join('; '));
  return r.normalized;
}

function hostScene(config, withTower) {
  const scene = new Scene();
  scene.background = new Color().setRGB(...config.background, LinearSRGBColorSpace);
  const ground = new Mesh(new PlaneGeometry(2e5, 2e5), new MeshBasicMaterial({ color: new Color().setRGB(0.05, 0.06, 0.04, LinearSRGBColorSpace) }));
  scene.add(ground);
  if (withTower) {
    const size = TOWER.max.map((v, i) => v - TOWER.min[i]);
    const tower = new Mesh(new BoxGeometry(...size), new MeshBasicMaterial({ color: new Color().setRGB(0.3, 0.12, 0.08, LinearSRGBColorSpace) }));
    tower.position.set(...TOWER.min.map((v, i) => v + size[i] / 2));
    scene.add(tower);
  }
  return scene;
}

/** View depth of the opaque scene at each pixel centre (ground plane z = 0 and the tower). */
function opaqueViewDepth(config) {
  const cam = config.camera, b = cameraBasis(cam);
  return (px, py) => {
    const d = rayDirection(b, px + 0.5, py + 0.5, cam.width, cam.height);
    let t = d[2] < 0 ? -b.origin[2] / d[2] : Infinity;
    const [t0, t1] = rayBox(b.origin, d, TOWER.min, TOWER.max);
    if (t1 > t0 && t0 > 0) t = Math.min(t, t0);
    return t * (d[0] * b.forward[0] + d[1] * b.forward[1] + d[2] * b.forward[2]);
  };
}

function relRmse(gpu, ref, pick) {
  let num = 0, den = 0;
  for (let i = 0; i < ref.length; i++) { const g = pick(gpu, i), d = g - ref[i]; num += d * d; den += ref[i] * ref[i]; }
  return Math.sqrt(num / den);
}

export default async function run(container) {
  const renderer = await createLessonRenderer(container);
  const gates = [];

  // 1. The lesson scene: slab + ground + tower, GPU vs CPU reference with the same per-pixel depth.
  const config = await loadConfig(new URL('./scene.json', import.meta.url));
  const gpu = await renderAndRead(renderer, config, { scene: hostScene(config, true) });
  const d = config.medium.density, thickness = d.boundsMax[2] - d.boundsMin[2];
  const tauVertical = d.value * (config.medium.betaS[0] + config.medium.betaA[0]) * thickness;   // Derived from the config
  drawReadback(container, gpu.preview, config.camera.width, config.camera.height,
    `GPU readback: a ${thickness} m homogeneous slab (vertical τ = ${tauVertical.toFixed(2)}) over a ground plane; the tower clips rays at its depth.`);
  const ref = renderReference(config, null, { ...config.march, opaqueViewDepth: opaqueViewDepth(config) });
  const rmseL = relRmse(gpu.radiance, ref.radiance, (g, i) => g[4 * Math.floor(i / 3) + (i % 3)]);
  const rmseCov = relRmse(gpu.radiance, ref.transmittance.map((t) => 1 - t), (g, i) => 1 - g[4 * i + 3]);
  gates.push({ id: 'scene-radiance-vs-cpu', metric: 'relative RMSE of L (GPU vs CPU, tower depth clip included)', value: rmseL, threshold: 0.005, pass: rmseL <= 0.005 });
  gates.push({ id: 'scene-coverage-vs-cpu', metric: 'relative RMSE of 1 − T (GPU vs CPU)', value: rmseCov, threshold: 0.005, pass: rmseCov <= 0.005 });

  // 2. The same slab seen from directly below without geometry: closed form per sub-pixel ray.
  const layer = await loadConfig(new URL('./layer-check.json', import.meta.url));
  const g2 = await renderAndRead(renderer, layer, { scene: hostScene(layer, false) });
  const cf = layerClosedFormImage(layer, 'below');
  let maxRel = 0, maxDT = 0;
  for (let i = 0; i < cf.T.length; i++) {
    maxDT = Math.max(maxDT, Math.abs(g2.radiance[4 * i + 3] - cf.T[i]));
    for (let c = 0; c < 3; c++) maxRel = Math.max(maxRel, Math.abs(g2.radiance[4 * i + c] - cf.L[3 * i + c]) / cf.L[3 * i + c]);
  }
  gates.push({ id: 'layer-closed-form-L', metric: 'max relative error of L vs closed form', value: maxRel, threshold: 0.005, pass: maxRel <= 0.005 });
  gates.push({ id: 'layer-closed-form-T', metric: 'max |T − e^(−τ/μ)|', value: maxDT, threshold: 1e-3, pass: maxDT <= 1e-3 });
  renderer.dispose();
  return { gates };
}
