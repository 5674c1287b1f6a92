// PNG output for previews (pngjs). Input: display-referred (already tone-mapped, sRGB-encoded) rgba floats.
import { writeFileSync } from 'node:fs';
import { PNG } from 'pngjs';

/** Encode rgba floats in [0,1] (row 0 = top) as an 8-bit PNG, optionally scaled up by an integer factor (nearest). */
export function encodePng(rgba, width, height, scale = 1) {
  const png = new PNG({ width: width * scale, height: height * scale });
  for (let y = 0; y < height * scale; y++) for (let x = 0; x < width * scale; x++) {
    const s = 4 * (Math.floor(y / scale) * width + Math.floor(x / scale)), d = 4 * (y * width * scale + x);
    for (let c = 0; c < 3; c++) png.data[d + c] = Math.round(255 * Math.min(1, Math.max(0, rgba[s + c] || 0)));
    png.data[d + 3] = 255;
  }
  return PNG.sync.write(png);
}

export const writePng = (file, rgba, width, height, scale = 1) => writeFileSync(file, encodePng(rgba, width, height, scale));
