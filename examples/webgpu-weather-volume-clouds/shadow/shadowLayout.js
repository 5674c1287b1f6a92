// Layout of the cloud shadow product (lesson 06), plain JS shared by the GPU kernel, the march, the
// receivers and the CPU reference. Per cascade, an r32float volume res × res × slices in sun space:
// columns run along the sun direction from the top plane of the outermost band (a sheared
// orthographic projection); texel (a, b, k) holds the cloud optical depth τ from the top plane down to
// normalized depth w_k = k/(slices − 1) of the occupied altitude range. Cloud optical depth only: no
// atmospheric attenuation is baked in.
import { shellAxes } from '../accel/axes.js';

/**
 * @param {object} config normalized config (weather density in a slab shell)
 * @returns {{ axes, top: number, bottom: number, sunUp: number, cascades: Array<{ centre: [number, number], halfWidth: number }>, res: number, slices: number, substeps: number }}
 */
export function shadowLayout(config) {
  const d = config.medium.density, sh = config.shadow, ax = shellAxes(d.shell), s = config.sun.directionToSun;
  const top = d.bands[d.bands.length - 1][1], bottom = d.bands[0][0];
  const sunUp = Math.max(s[ax.up], 1e-3);
  const cam = config.camera.position;
  // Cascades centre on the camera's sun-projection onto the top plane, snapped to whole texels so the
  // grid does not swim as the camera moves.
  const along = (top - cam[ax.up]) / sunUp;
  const c0 = cam[ax.h[0]] + s[ax.h[0]] * along, c1 = cam[ax.h[1]] + s[ax.h[1]] * along;
  const cascades = sh.extents.map((halfWidth) => {
    const texel = (2 * halfWidth) / sh.resolution;
    return { centre: [Math.round(c0 / texel) * texel, Math.round(c1 / texel) * texel], halfWidth };
  });
  return { axes: ax, top, bottom, sunUp, cascades, res: sh.resolution, slices: sh.slices, substeps: sh.substeps };
}

/** The top-plane entry point (horizontal coords) and normalized depth w of a world point. */
export function shadowCoordinates(layout, sun, p) {
  const ax = layout.axes, h = p[ax.up];
  const along = (layout.top - h) / layout.sunUp;
  const x0 = p[ax.h[0]] + sun[ax.h[0]] * along, x1 = p[ax.h[1]] + sun[ax.h[1]] * along;
  const w = Math.min(1, Math.max(0, (layout.top - h) / (layout.top - layout.bottom)));
  return { x0, x1, w };
}

/** World position of column (a, b) of cascade c at normalized depth w. */
export function columnPoint(layout, sun, c, a, b, w) {
  const { centre, halfWidth } = layout.cascades[c], ax = layout.axes;
  const x0 = centre[0] - halfWidth + ((a + 0.5) / layout.res) * 2 * halfWidth;
  const x1 = centre[1] - halfWidth + ((b + 0.5) / layout.res) * 2 * halfWidth;
  const depth = w * (layout.top - layout.bottom), along = depth / layout.sunUp;
  const p = [0, 0, 0];
  p[ax.h[0]] = x0 - sun[ax.h[0]] * along; p[ax.h[1]] = x1 - sun[ax.h[1]] * along; p[ax.up] = layout.top - depth;
  return p;
}

/** Bytes of the product (Derived): cascades × res² × slices × 4 (r32float). */
export const shadowBytes = (layout) => layout.cascades.length * layout.res * layout.res * layout.slices * 4;
