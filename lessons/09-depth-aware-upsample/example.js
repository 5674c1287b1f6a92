// Lesson 09 live example: the reduced route at ¼ with a box 150 m in front of the clouds, in this
// page — the depth-aware upsample puts no cloud light on the box's silhouette, blind bilinear does.
import { validateCloudConfig } from '../../examples/webgpu-weather-volume-clouds/config/index.js';
import { TEMPORAL_SCENARIOS } from '../../validation/gpu/temporal.js';
import { silhouetteBleed } from '../../validation/temporal-metrics.js';
import { createLessonRenderer, fetchJson, drawReadback, normalizedOrThrow } from '../../validation/gpu/present.js';

export default async function run(container) {
  const renderer = await createLessonRenderer(container);
  const raw = await fetchJson(new URL('../08-temporal-reprojection/live.json', import.meta.url));
  const cfg = (temporal) => normalizedOrThrow(validateCloudConfig, { ...raw, temporal, march: { offset: 'fixed' } });
  const c = raw.camera, W = c.width, H = c.height;
  const frame = { position: c.position, target: c.target, up: c.up, time: 0, frameIndex: 0, read: true, box: [c.position[0] + 150, c.position[1] + 60, 0] };
  const r = await TEMPORAL_SCENARIOS.temporalSequence(renderer, { variants: [cfg({ route: 'reduced', scale: 4 }), cfg({ route: 'reduced', scale: 4, upsample: 'bilinear' })],
    data: null, frames: [frame], box: [10, 60, 30], reference: { config: cfg({ route: 'full' }), offsets: 1 }, dt: 1 / 60 });
  const gates = [];
  const preview = (v) => Float32Array.from(v, (x, i) => (i % 4 === 3 ? 1 : Math.min(1, x * 3)));
  ['depth-aware', 'blind bilinear'].forEach((name, v) => {
    const { out, ref, lnEnd } = r.runs[v].reads[0];
    drawReadback(container, preview(out), W, H, `${name} (L × 3)`, 4);
    const b = silhouetteBleed(out, ref, lnEnd, W, H);
    gates.push(v === 0
      ? { id: 'depth-aware: no bleed', metric: `cloud light on the box edge ÷ light on the sky edge (${b.objectEdge} and ${b.skyEdge} pixels)`, value: b.bleed, threshold: 0.02, pass: b.bleed <= 0.02 && b.objectEdge > 10 }
      : { id: 'bilinear bleeds (the wrong variant)', metric: 'the same ratio (must exceed 0.02)', value: b.bleed, threshold: 0.02, pass: b.bleed > 0.02 });
  });
  drawReadback(container, preview(r.runs[0].reads[0].ref), W, H, 'full-resolution march (L × 3)', 4);
  renderer.dispose();
  return { gates };
}
