// Showing readbacks in a page: a display-referred (already tone-mapped, sRGB) rgba float readback is
// drawn into a 2D canvas. Presenting through a 2D canvas works everywhere, including headless
// SwiftShader where presenting to a WebGPU canvas destroys the device.
import { createCloudRenderer, CloudCapabilityError } from '../../examples/webgpu-weather-volume-clouds/capability.js';

/**
 * @param {HTMLElement} container
 * @param {Float32Array} preview rgba in [0, 1], row 0 = top
 * @param {string} caption
 * @param {number} [scale] CSS upscale (nearest)
 * @returns {HTMLElement} the figure
 */
export function drawReadback(container, preview, width, height, caption, scale = 6) {
  const fig = document.createElement('figure');
  const canvas = document.createElement('canvas');
  canvas.width = width; canvas.height = height;
  canvas.style.cssText = `width:${width * scale}px;max-width:100%;image-rendering:pixelated`;
  const img = new ImageData(width, height);
  for (let i = 0; i < width * height * 4; i++) img.data[i] = i % 4 === 3 ? 255 : Math.round(255 * Math.min(1, Math.max(0, preview[i])));
  canvas.getContext('2d').putImageData(img, 0, 0);
  const cap = document.createElement('figcaption'); cap.textContent = caption;
  fig.append(canvas, cap); container.append(fig);
  return fig;
}

/** Validate a config object for a live example; throws one error listing every field message. */
export function normalizedOrThrow(validate, raw) {
  const r = validate(raw);
  if (!r.ok) throw new Error(r.errors.map((e) => e.message).join('; '));
  return r.normalized;
}

/**
 * The lesson pages' renderer: one WebGPURenderer through the capability gate; when WebGPU is missing
 * the container says so in words and the CloudCapabilityError is rethrown for the page to report.
 */
export async function createLessonRenderer(container) {
  try {
    const renderer = await createCloudRenderer();
    renderer.setPixelRatio(1);
    return renderer;
  } catch (e) {
    if (e instanceof CloudCapabilityError) container.textContent = `This lesson needs WebGPU: ${e.message}`;
    throw e;
  }
}

/** Fetch a config (JSON) next to a lesson and validate it, with optional top-level overrides. */
export async function fetchConfig(validate, url, overrides = {}) {
  const raw = await (await fetch(url)).json();
  return { raw, config: normalizedOrThrow(validate, { ...raw, ...overrides }) };
}

/** Fetch a JSON file (a lesson's config) relative to a module URL. */
export const fetchJson = async (url) => (await fetch(url)).json();
