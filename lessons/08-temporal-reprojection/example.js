// Lesson 08 live example: the sparse route on the frame bench's scene at 96×56, in this page —
// history converges toward the converged reference of the still frame, a 5 km teleport gives the frame
// a node without history gives (bit for bit), and a frame of NaN samples leaves nothing non-finite.
import { validateCloudConfig } from '../../examples/webgpu-weather-volume-clouds/config/index.js';
import { TEMPORAL_SCENARIOS } from '../../validation/gpu/temporal.js';
import { createLessonRenderer, fetchJson, drawReadback, normalizedOrThrow } from '../../validation/gpu/present.js';

const relRmseL = (a, b, noise = null) => {
  let n = 0, d = 0, z = 0;
  for (let i = 0; i < b.length; i++) if (i % 4 < 3) { n += (a[i] - b[i]) ** 2; d += b[i] ** 2; if (noise) z += noise[i] ** 2; }
  return Math.sqrt(Math.max(0, n - z) / d);          // the reference's own noise (from its half means) taken out
};

export default async function run(container) {
  const renderer = await createLessonRenderer(container);
  const raw = await fetchJson(new URL('./live.json', import.meta.url));
  const sparse = normalizedOrThrow(validateCloudConfig, { ...raw, temporal: { route: 'sparse', scale: 4 } });
  const full = normalizedOrThrow(validateCloudConfig, { ...raw, temporal: { route: 'full' } });
  const c = sparse.camera, W = c.width, H = c.height, still = (k, extra = {}) => ({ position: c.position, target: c.target, up: c.up, time: 0, frameIndex: k, ...extra });
  const seq = (frames, reference = null) => TEMPORAL_SCENARIOS.temporalSequence(renderer, { config: sparse, data: null, frames, reference, dt: 1 / 60 });
  const gates = [];

  const frames = Array.from({ length: 64 }, (_, k) => still(k, { read: k === 15 || k === 63 }));
  const conv = await seq(frames, { config: full, offsets: 8 });
  const [e16, e64] = conv.reads.map((r) => relRmseL(r.out, r.ref, r.refNoise));
  const preview = (v) => Float32Array.from(v, (x, i) => (i % 4 === 3 ? 1 : Math.min(1, x * 3)));
  drawReadback(container, preview(conv.reads[1].out), W, H, 'sparse ¼ after 64 frames (L × 3)', 4);
  drawReadback(container, preview(conv.reads[1].ref), W, H, 'converged reference (L × 3)', 4);
  gates.push({ id: 'history converges', metric: `relative RMSE of L vs the converged reference: frame 64 ÷ frame 16 (${e64.toFixed(3)} ÷ ${e16.toFixed(3)}; four samples per pixel against one)`, value: e64 / e16, threshold: 0.75, pass: e64 / e16 <= 0.75 });

  const cut = Array.from({ length: 24 }, (_, k) => still(k, k >= 16 ? { position: [c.position[0] + 5000, c.position[1], c.position[2]], target: [c.target[0] + 5000, c.target[1], c.target[2]], read: k === 16 } : {}));
  const a = await seq(cut), b = await seq([{ ...cut[16] }]);
  let diff = 0; for (let i = 0; i < a.reads[0].out.length; i++) diff = Math.max(diff, Math.abs(a.reads[0].out[i] - b.reads[0].out[i]));
  gates.push({ id: 'teleport resets history', metric: `max |Δ| vs a node without history (reset cause: ${a.reads[0].lastReset?.cause})`, value: diff, threshold: 0, pass: diff === 0 });

  const poisoned = Array.from({ length: 24 }, (_, k) => still(k, { nan: k === 8, read: k === 8 || k === 23 }));
  const p = await seq(poisoned);
  let bad = 0; for (const r of p.reads) for (const v of r.out) if (!Number.isFinite(v)) bad++;
  gates.push({ id: 'NaN never reaches history', metric: 'non-finite texels on the NaN frame and 15 frames later', value: bad, threshold: 0, pass: bad === 0 && p.reads[0].latticeNonFinite > 0 });
  renderer.dispose();
  return { gates };
}
