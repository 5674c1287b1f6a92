// Capability gate: one WebGPURenderer, no second renderer branch, no silent WebGL fallback.
import { WebGPURenderer } from 'three/webgpu';

/** Thrown when the canonical compute/storage path cannot run; `capability` names what is missing. */
export class CloudCapabilityError extends Error {
  constructor(capability, message) {
    super(message);
    this.name = 'CloudCapabilityError';
    this.capability = capability;
  }
}

/**
 * Throws CloudCapabilityError unless the renderer runs on the WebGPU backend with the features the
 * kernels need. Note: on the WebGL2 backend `isWebGPUBackend` is undefined, not false.
 * @param {WebGPURenderer} renderer an initialized renderer
 */
export function assertWebGPUBackend(renderer) {
  if (!renderer.backend || renderer.backend.isWebGPUBackend !== true) {
    throw new CloudCapabilityError('webgpu-backend',
      'WebGPU backend unavailable: the volumetric cloud kernels need compute shaders and storage textures; this browser gave three.js its WebGL fallback.');
  }
  if (!renderer.hasFeature('float32-filterable')) {
    throw new CloudCapabilityError('float32-filterable',
      "WebGPU adapter lacks 'float32-filterable': r32float density volumes cannot be sampled with linear filtering.");
  }
  return renderer;
}

/**
 * Create and initialize the one renderer, then pass it through the capability gate; a later device
 * loss becomes a CloudDeviceLostError (thrown by the clouds node's next frame, and given to `onDeviceLost`).
 * @param {ConstructorParameters<typeof WebGPURenderer>[0]} [params]
 * @param {{ onDeviceLost?: (e: CloudDeviceLostError) => void }} [o]
 */
export async function createCloudRenderer(params = {}, { onDeviceLost = null } = {}) {
  const renderer = new WebGPURenderer({ antialias: false, ...params });
  await renderer.init();
  return watchDeviceLoss(assertWebGPUBackend(renderer), onDeviceLost);
}

/**
 * The WebGPU device was lost (driver reset, `device.destroy()`, a GPU removed): typed, with three's
 * loss info. Nothing of the lost device can be reused: dispose the clouds node and the renderer, then
 * create new ones (the node's textures and kernels are rebuilt from its params).
 */
export class CloudDeviceLostError extends Error {
  /** @param {{ api?: string, message?: string, reason?: string | null }} info three's device-loss info */
  constructor(info = {}) {
    super(`WebGPU device lost (${info.reason ?? 'unknown reason'}): ${info.message || 'no message'}; dispose the clouds node and the renderer and create new ones`);
    this.name = 'CloudDeviceLostError';
    this.reason = info.reason ?? null;
    this.api = info.api ?? 'WebGPU';
  }
}

const lostDevices = new WeakMap();

/**
 * Record a device loss of `renderer` as a CloudDeviceLostError (three calls `renderer.onDeviceLost`);
 * the app's own handler, if any, still runs, then `onLost(error)`. Idempotent.
 */
export function watchDeviceLoss(renderer, onLost = null) {
  if (onLost) (renderer.__cloudLossListeners ??= []).push(onLost);   // every caller's callback, watched or not
  if (renderer.__cloudLossWatched) return renderer;
  const record = (info) => {
    if (lostDevices.has(renderer)) return;
    const error = new CloudDeviceLostError(info);
    lostDevices.set(renderer, error);
    for (const cb of renderer.__cloudLossListeners ?? []) cb(error);
  };
  const previous = renderer.onDeviceLost?.bind(renderer);
  renderer.onDeviceLost = (info) => { previous?.(info); record(info); };
  // three skips losses with reason "destroyed" (device.destroy()); after one the clouds cannot render either.
  renderer.backend?.device?.lost?.then((info) => record({ api: 'WebGPU', message: info.message, reason: info.reason ?? null }));
  renderer.__cloudLossWatched = true;
  return renderer;
}

/** The CloudDeviceLostError of a renderer whose device was lost, or null. */
export const deviceLostError = (renderer) => lostDevices.get(renderer) ?? null;
