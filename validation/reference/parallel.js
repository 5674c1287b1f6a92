// Node-only: run renderReference over row bands on worker threads (one per core).
import { Worker } from 'node:worker_threads';
import { availableParallelism } from 'node:os';

const WORKER = new URL('./worker.js', import.meta.url);

/**
 * @returns {Promise<{ width, height, radiance: Float64Array, transmittance: Float64Array, fetches: Float64Array }>}
 */
export async function renderReferenceParallel(config, data, opts, threads = availableParallelism()) {
  const H = config.camera.height, W = config.camera.width;
  const bands = Math.max(1, Math.min(threads, H));
  const parts = await Promise.all(Array.from({ length: bands }, (_, b) => new Promise((ok, fail) => {
    const rowStart = Math.floor((b * H) / bands), rowEnd = Math.floor(((b + 1) * H) / bands);
    const w = new Worker(WORKER, { workerData: { config, data, opts: { ...opts, rowStart, rowEnd } } });
    w.once('message', ok); w.once('error', fail);
  })));
  const radiance = new Float64Array(W * H * 3), transmittance = new Float64Array(W * H), fetches = new Float64Array(W * H);
  for (const p of parts) {
    radiance.set(p.radiance, p.rowStart * W * 3); transmittance.set(p.transmittance, p.rowStart * W); fetches.set(p.fetches, p.rowStart * W);
  }
  return { width: W, height: H, radiance, transmittance, fetches };
}
