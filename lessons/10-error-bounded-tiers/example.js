// Lesson 10 live example, in this page: the default tier's sun through the shadow product (what the
// tier ships) and through its own 4 marched steps (what it shipped before), each converged over 16
// frames on the full route, against the converged reference of the same lighting model (sun marched
// in 64 steps, 16 column samples per band) — the product is several times closer.
import { validateCloudConfig, TIER_SHADOW } from '../../examples/webgpu-weather-volume-clouds/config/index.js';
import { TEMPORAL_SCENARIOS } from '../../validation/gpu/temporal.js';
import { splitRadianceT, relativeRmse } from '../../validation/metrics.js';
import { createLessonRenderer, fetchJson, drawReadback, normalizedOrThrow } from '../../validation/gpu/present.js';

export default async function run(container) {
  const renderer = await createLessonRenderer(container);
  const raw = await fetchJson(new URL('./live.json', import.meta.url));
  const c = raw.camera, W = c.width, H = c.height, OFFSETS = 16;
  const cfg = (patch) => normalizedOrThrow(validateCloudConfig, { ...raw, temporal: { route: 'full', pixelJitter: 'stratified' }, ...patch });
  const reference = cfg({ quality: 'ultra', shadow: { mode: 'march' }, lighting: { columnSteps: 16 },
    march: { primarySteps: 256, lightSteps: 64, adaptive: false, earlyExit: false, maxStepOpticalDepth: 0.1, maxSubsteps: 32 } });
  const frame = { position: c.position, target: c.target, up: c.up, time: 0, frameIndex: 0, read: true };
  // Each variant converged the same way as the reference (its own 16-frame mean), so what differs is the sun, not noise.
  const mean = async (config) => (await TEMPORAL_SCENARIOS.temporalSequence(renderer, { config, data: null, frames: [frame], reference: { config, offsets: OFFSETS }, dt: 1 / 60 })).reads[0].ref;
  const ref = await mean(reference);
  const L = (v) => splitRadianceT(v).L;
  const preview = (v) => Float32Array.from(v, (x, i) => (i % 4 === 3 ? 1 : Math.min(1, x * 3)));
  drawReadback(container, preview(ref), W, H, 'converged reference (L × 3)', 5);
  const errs = [];
  for (const [name, shadow] of [['default tier, shadow product', { ...TIER_SHADOW.default }], ['default tier, sun marched in 4 steps', { mode: 'march' }]]) {
    const out = await mean(cfg({ quality: 'default', shadow }));
    errs.push(relativeRmse(L(out), L(ref)));
    drawReadback(container, preview(out), W, H, `${name}: relative RMSE ${errs.at(-1).toFixed(3)} (L × 3)`, 5);
  }
  renderer.dispose();
  return { gates: [
    { id: 'product within the default budget', metric: 'default tier with the shadow product, converged: relative RMSE of L vs the reference', value: errs[0], threshold: 0.04, pass: errs[0] <= 0.04 },
    { id: 'marched sun misses it (the wrong variant)', metric: 'the same tier with its 4 marched sun steps (must exceed 3× the product\'s error)', value: errs[1] / errs[0], threshold: 3, pass: errs[1] > 3 * errs[0] },
  ] };
}
