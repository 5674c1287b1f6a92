// Lesson 06 live example: clouds over a ground plane whose material samples the cloud shadow product.
// The page checks the ground's shadow transmittance against the CPU integral of the same density
// along the sun ray, and the clouds lit through the product against the marched sun.
import { Scene, Color, Mesh, PlaneGeometry, MeshBasicNodeMaterial, RenderTarget, FloatType, LinearSRGBColorSpace } from 'three/webgpu';
import { vec3, positionWorld } from 'three/tsl';
import { validateCloudConfig } from '../../examples/webgpu-weather-volume-clouds/config/index.js';
import { CloudFrame, renderAndRead } from '../../validation/gpu/CloudFrame.js';
import { readTexture, readVolume } from '../../validation/gpu/readback.js';
import { createLessonRenderer, fetchJson, drawReadback, normalizedOrThrow } from '../../validation/gpu/present.js';
import { cameraBasis, rayDirection } from '../../examples/webgpu-weather-volume-clouds/camera-model.js';
import { weatherDensitySampler } from '../../validation/reference/weather.js';
import { shadowLayout, shadowCoordinates } from '../../examples/webgpu-weather-volume-clouds/shadow/shadowLayout.js';
import { weatherMapFor } from '../../validation/fixtures/weather-maps.js';

const GROUND = [0.12, 0.14, 0.08];

export default async function run(container) {
  const renderer = await createLessonRenderer(container);
  const raw = await fetchJson(new URL('./live.json', import.meta.url));
  const config = normalizedOrThrow(validateCloudConfig, raw);
  const weatherMapData = weatherMapFor('weather-two-layer.f32');
  const { width: W, height: H } = config.camera;
  renderer.setSize(W, H, false);

  // The frame first (it owns the shadow product), then the receiver that samples it.
  const scene = new Scene();
  scene.background = new Color().setRGB(...config.background, LinearSRGBColorSpace);
  const frame = new CloudFrame(renderer, config, { scene, weatherMapData });
  const ground = new MeshBasicNodeMaterial();
  ground.colorNode = vec3(...GROUND).mul(frame.sky.shadowTransmittance(positionWorld));
  scene.add(new Mesh(new PlaneGeometry(2e5, 2e5), ground));
  const out = new RenderTarget(W, H, { type: FloatType, depthBuffer: false });
  // Two frames: receivers are drawn in the scene pass, before the clouds refresh the product, so the
  // ground of frame n reads the product of frame n − 1.
  for (let k = 0; k < 2; k++) { await new Promise((r) => requestAnimationFrame(r)); frame.render(out); }
  const host = await readTexture(renderer, frame.scenePass.renderTarget.texture, W, H);
  const preview = await readTexture(renderer, out.texture, W, H);
  const mapLit = await readTexture(renderer, frame.sky.radianceTarget, W, H);
  const { shape, detail } = config.medium.density.noise;
  const data = { weatherMap: weatherMapData, shape: await readVolume(renderer, frame.sky.textures.shape, shape.size),
    detail: await readVolume(renderer, frame.sky.textures.detail, detail.size) };
  const texel = (2 * frame.sky.shadowMap.geometry.extents[0]) / frame.sky.shadowMap.geometry.res;   // Derived from the config
  drawReadback(container, preview, W, H, `Clouds and their shadows on the ground, both from one shadow product (finest cascade texel ${texel.toFixed(0)} m).`);
  frame.dispose(); out.dispose();
  
  // Ground receivers vs the CPU: T = exp(−∫σt) along the sun ray from the ground point through the band.
  const rho = weatherDensitySampler(config.medium.density, data), s = config.sun.directionToSun;
  const betaT = config.medium.betaS[0] + config.medium.betaA[0], top = config.medium.density.bands.at(-1)[1];
  const b = cameraBasis(config.camera);
  const SL = shadowLayout(config), c0 = SL.cascades[0];
  const err = [{ num: 0, den: 0, n: 0 }, { num: 0, den: 0, n: 0 }];   // finest cascade, coarser cascades
  for (let y = 0; y < H; y++) for (let x = 0; x < W; x++) {
    const d = rayDirection(b, x + 0.5, y + 0.5, W, H);
    if (d[2] >= 0) continue;
    const t = -b.origin[2] / d[2], g = [b.origin[0] + d[0] * t, b.origin[1] + d[1] * t, 0];
    const len = top / s[2], N = 256;
    let tau = 0;
    for (let i = 0; i < N; i++) { const u = ((i + 0.5) / N) * len; tau += rho([g[0] + s[0] * u, g[1] + s[1] * u, g[2] + s[2] * u]) * (len / N) * betaT; }
    const expected = GROUND[1] * Math.exp(-tau), got = host[4 * (y * W + x) + 1];
    const sc = shadowCoordinates(SL, s, g), texel = (2 * c0.halfWidth) / SL.res;
    const k = Math.abs(sc.x0 - c0.centre[0]) < c0.halfWidth - texel && Math.abs(sc.x1 - c0.centre[1]) < c0.halfWidth - texel ? 0 : 1;
    err[k].num += (got - expected) ** 2; err[k].den += expected ** 2; err[k].n++;
  }
  const [fine, coarse] = err.map((e) => (e.n ? Math.sqrt(e.num / e.den) : 0));
  const marched = normalizedOrThrow(validateCloudConfig, { ...raw, shadow: { mode: 'march' } });
  const gm = await renderAndRead(renderer, marched, { weatherMapData });
  let a = 0, c = 0;
  for (let i = 0; i < mapLit.length; i++) if (i % 4 !== 3) { a += (mapLit[i] - gm.radiance[i]) ** 2; c += gm.radiance[i] ** 2; }
  const litErr = Math.sqrt(a / c);
  renderer.dispose();
  return { gates: [
    { id: 'ground-shadow-finest-cascade', metric: `relative RMSE of ground radiance vs CPU sun-ray integral, ${err[0].n} pixels in the finest cascade`, value: fine, threshold: 0.1, pass: err[0].n > 0 && fine <= 0.1 },
    { id: 'ground-shadow-coarser-cascade', metric: `the same, ${err[1].n} pixels in the coarser cascade (at least 20 must fall in it)`, value: coarse, threshold: 0.2, pass: err[1].n >= 20 && coarse <= 0.2 },
    { id: 'map-lit-vs-marched', metric: 'relative RMSE of cloud L, shadow product vs marched sun', value: litErr, threshold: 0.02, pass: litErr <= 0.02 },
  ] };
}
