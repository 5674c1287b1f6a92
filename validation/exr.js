// radiance.exr writer: float32 RGBA, rgb = linear radiance, a = 1 − T (premultiplied coverage),
// pixel (0,0) at the top-left. Uses three's EXRExporter, which takes a DataTexture in three's
// bottom-up row order and writes EXR scanlines top-down, so rows are flipped going in.
import { DataTexture, RGBAFormat, FloatType } from 'three';
import { EXRExporter, NO_COMPRESSION } from 'three/addons/exporters/EXRExporter.js';

/**
 * @param {Float32Array} radianceT interleaved (L.r, L.g, L.b, T), row 0 = top
 * @returns {Promise<Uint8Array>} EXR file bytes
 */
export async function encodeRadianceExr(radianceT, width, height) {
  const data = new Float32Array(width * height * 4);
  for (let y = 0; y < height; y++) for (let x = 0; x < width; x++) {
    const s = 4 * (y * width + x), d = 4 * ((height - 1 - y) * width + x);
    data[d] = radianceT[s]; data[d + 1] = radianceT[s + 1]; data[d + 2] = radianceT[s + 2]; data[d + 3] = 1 - radianceT[s + 3];
  }
  const tex = new DataTexture(data, width, height, RGBAFormat, FloatType);
  return new EXRExporter().parse(tex, { type: FloatType, compression: NO_COMPRESSION });
}
