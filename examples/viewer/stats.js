// Per-frame numbers a viewer shows under its canvas: GPU milliseconds from WebGPU timestamp queries
// (compute + render passes of the last resolved frame; "n/a" where the adapter has none), density
// fetches per pixel read back from the clouds' cost counters (debug.counters), the render scale and
// the cloud target's size. Readbacks are throttled and never overlap.
import { TimestampQuery } from 'three/webgpu';

/** Mean of channel r of an rgba32float readback with WebGPU's 256-byte row padding. */
export function meanRed(raw, width, height) {
  const row = Math.ceil((width * 16) / 256) * 64;   // floats per padded row
  let sum = 0;
  for (let y = 0; y < height; y++) for (let x = 0; x < width; x++) sum += raw[y * row + 4 * x];
  return sum / (width * height);
}

/**
 * @param {HTMLElement} el where the line of numbers goes
 * @param {{ renderer, sky, viewer }} ctx
 */
export function createStats(el, { renderer, sky, viewer }) {
  const stats = { gpuMs: null, fetchesPerPixel: null, frames: 0 };
  let busy = false, last = 0;
  const timestamps = renderer.hasFeature('timestamp-query');

  async function sample() {
    busy = true;
    try {
      if (timestamps) {
        const c = await renderer.resolveTimestampsAsync(TimestampQuery.COMPUTE), r = await renderer.resolveTimestampsAsync(TimestampQuery.RENDER);
        if (Number.isFinite(c) || Number.isFinite(r)) stats.gpuMs = (c || 0) + (r || 0);
      }
      const t = sky.counterTarget, w = t?.image.width, h = t?.image.height;   // read the size right before the copy is recorded
      // per output pixel: a temporal route marches one pixel per block, so the lattice mean is scaled by its share
      if (t && w > 1) stats.fetchesPerPixel = meanRed(await renderer.readRenderTargetPixelsAsync({ textures: [t] }, 0, 0, w, h), w, h) * (w * h) / Math.max(1, sky.info.width * sky.info.height);
    } catch { /* a frame in flight during a resize: the next sample will do */ }
    busy = false;
  }

  return Object.assign(stats, {
    /** Call once per presented frame. */
    tick(now) {
      stats.frames++;
      if (!busy && now - last > 500) { last = now; sample(); }
      const gpu = stats.gpuMs === null ? (timestamps ? '…' : 'n/a (no timestamp-query)') : `${stats.gpuMs.toFixed(1)} ms`;
      const fetches = stats.fetchesPerPixel === null ? '…' : stats.fetchesPerPixel.toFixed(0);
      // The route this frame ran and, under temporal.route "auto", the evidence it was chosen on (sky.lastDecision).
      const auto = sky.lastDecision?.temporalRoute?.evidence, pct = (x) => `${(100 * x).toFixed(1)} %`;
      const route = `route ${sky.params.temporal?.route ?? 'full'}${auto ? ` (auto: bound ${pct(auto.projectedBoundFraction)} of the image, limit ${pct(auto.limit)})` : ''}`;
      el.textContent = `GPU ${gpu} · ${fetches} density fetches / px · render scale ${viewer.scale.toFixed(2)} · clouds ${sky.info.width}×${sky.info.height} · ${sky.params.quality} · ${route}` +
        (viewer.lastError ? ` · not applied: ${viewer.lastError}` : '');
    },
  });
}
