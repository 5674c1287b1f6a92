// Browser-side readback of any GPU texture as floats: strips WebGPU's 256-byte row padding and
// decodes half floats. Fenced with queue.onSubmittedWorkDone() (computeAsync is not a fence).
import { RedFormat, RGFormat, HalfFloatType } from 'three/webgpu';

export function halfToFloat(h) {
  const s = h & 0x8000 ? -1 : 1, e = (h >> 10) & 0x1f, f = h & 0x3ff;
  if (e === 0) return s * 2 ** -14 * (f / 1024);
  if (e === 31) return f ? NaN : s * Infinity;
  return s * 2 ** (e - 15) * (1 + f / 1024);
}

export const gpuDone = (renderer) => renderer.backend.device.queue.onSubmittedWorkDone();

/**
 * @param {number} [z] slice of a 3D texture
 * @returns {Promise<Float32Array>} w·h·channels values, row 0 = top row of the texture.
 */
export async function readTexture(renderer, tex, w, h, z = 0) {
  await gpuDone(renderer);
  const raw = await renderer.readRenderTargetPixelsAsync({ textures: [tex] }, 0, 0, w, h, 0, z);
  const ch = tex.format === RedFormat ? 1 : tex.format === RGFormat ? 2 : 4;
  const rowElems = (Math.ceil((w * ch * raw.BYTES_PER_ELEMENT) / 256) * 256) / raw.BYTES_PER_ELEMENT;
  const out = new Float32Array(w * h * ch);
  const half = tex.type === HalfFloatType;
  for (let j = 0; j < h; j++) for (let i = 0; i < w * ch; i++) {
    const v = raw[j * rowElems + i];
    out[j * w * ch + i] = half ? halfToFloat(v) : v;
  }
  return out;
}

/** Run fn inside WebGPU validation + out-of-memory error scopes; returns error messages. */
export async function scopedErrors(renderer, fn) {
  const dev = renderer.backend.device;
  dev.pushErrorScope('out-of-memory'); dev.pushErrorScope('validation');
  const errors = [];
  let value;
  try { value = await fn(); } catch (e) { errors.push('JS: ' + (e && e.message || e)); }
  for (let k = 0; k < 2; k++) { const e = await dev.popErrorScope(); if (e) errors.push(e.message); }
  return { value, errors };
}

export function toBase64(typed) {
  const bytes = new Uint8Array(typed.buffer, typed.byteOffset, typed.byteLength);
  let s = '';
  for (let i = 0; i < bytes.length; i += 0x8000) s += String.fromCharCode.apply(null, bytes.subarray(i, i + 0x8000));
  return btoa(s);
}

export function fromBase64(b64) {
  const s = atob(b64), out = new Uint8Array(s.length);
  for (let i = 0; i < s.length; i++) out[i] = s.charCodeAt(i);
  return out;
}

/** Read a whole n×n×n single-channel 3D texture, slice by slice (x fastest, then y, then z). */
export async function readVolume(renderer, tex, n) {
  const out = new Float32Array(n * n * n);
  for (let z = 0; z < n; z++) out.set(await readTexture(renderer, tex, n, n, z), z * n * n);
  return out;
}

/** Read a whole single-channel 3D texture of size [nx, ny, nz] (x fastest, then y, then z). */
export async function readVolumeXYZ(renderer, tex, [nx, ny, nz]) {
  const out = new Float32Array(nx * ny * nz);
  for (let z = 0; z < nz; z++) out.set(await readTexture(renderer, tex, nx, ny, z), z * nx * ny);
  return out;
}
