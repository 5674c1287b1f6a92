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
 * Create and initialize the one renderer, then pass it through the capability gate.
 * @param {ConstructorParameters<typeof WebGPURenderer>[0]} [params]
 */
export async function createCloudRenderer(params = {}) {
  const renderer = new WebGPURenderer({ antialias: false, ...params });
  await renderer.init();
  return assertWebGPUBackend(renderer);
}
