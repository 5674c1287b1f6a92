// Layout of the cloud shadow product (lesson 06), plain JS shared by the GPU kernel, the march, the
// receivers and the CPU reference. Per cascade, an r32float volume res × res × slices in sun space:
// columns run along the sun direction from the top plane of the outermost band (a sheared
// orthographic projection); texel (a, b, k) holds the cloud optical depth τ from the top plane down to
// normalized depth w_k = k/(slices − 1) of the occupied altitude range. Cloud optical depth only: no
// atmospheric attenuation is baked in. Cascades are re-centred on the camera whenever they refresh.
import { shellAxes } from '../majorant/axes.js';

/** Below this up component of the sun the product is not built (its columns shear by 1/up): the config rule, the node's "auto" decision and the refresh all use it. */
export const SHADOW_MIN_SUN_UP = 0.05;

/** The camera-independent part: axes, top/bottom planes, resolution and the cascades' half-widths. */
export function shadowGeometry(params) {
  const d = params.medium.density, sh = params.shadow;
  return { axes: shellAxes(d.shell), top: d.bands[d.bands.length - 1][1], bottom: d.bands[0][0],
    res: sh.resolution, slices: sh.slices, substeps: sh.substeps, extents: [...sh.extents] };
}

/** Sun's up component, clamped away from 0 (columns shear by 1/sunUp). */
export const sunUpOf = (geometry, sun) => Math.max(sun[geometry.axes.up], 1e-3);

/**
 * Cascade centres for a camera at world `cam` and a sun: the camera's sun-projection onto the top
 * plane, snapped to whole texels so the grid does not swim as the camera moves.
 * @returns {Array<{ centre: [number, number], halfWidth: number }>}
 */
export function cascadeCentres(geometry, cam, sun) {
  const ax = geometry.axes, sunUp = sunUpOf(geometry, sun);
  const along = (geometry.top - cam[ax.up]) / sunUp;
  const c0 = cam[ax.h[0]] + sun[ax.h[0]] * along, c1 = cam[ax.h[1]] + sun[ax.h[1]] * along;
  return geometry.extents.map((halfWidth) => {
    const texel = (2 * halfWidth) / geometry.res;
    return { centre: [Math.round(c0 / texel) * texel, Math.round(c1 / texel) * texel], halfWidth };
  });
}

/**
 * How far cascade `c` lags the current state, in its texels (2·halfWidth/res): the largest of
 * - the clouds' drift since it was built (each layer's weather, shape, detail and turbulence
 *   displacement, world metres; wind and per-layer motion move them apart);
 * - the sun's footprint shift: a column enters the top plane at x + s_h·(top − h)/s_up, so a new sun
 *   moves it by |Δ(s_h/s_up)|·(top − h) ≤ |Δ(s_h/s_up)|·(top − bottom);
 * and Infinity when the coverage multiplier or the weather map's data (`map`: its version) changed, the sun crossed SHADOW_MIN_SUN_UP (`validityFlip`),
 * or the camera's centre left the cascade's centre quarter (its fine texels would no longer surround it).
 * @param {{ axes, top: number, bottom: number, res: number }} geometry shadowGeometry(params)
 * @param {{ halfWidth: number, centre: [number, number], inputs: { sun: number[], coverage: number, map: number, drift: number[][] } }} c
 * @param {[number, number]} centre the snapped centre the cascade would take now
 * @param {{ sun: number[], coverage: number, map: number, drift: number[][] }} now
 */
export function cascadeLag(geometry, c, centre, now, validityFlip = false) {
  const was = c.inputs, texel = (2 * c.halfWidth) / geometry.res, ax = geometry.axes;
  if (validityFlip || was.coverage !== now.coverage || was.map !== now.map || was.drift.length !== now.drift.length) return Infinity;
  if (Math.max(Math.abs(centre[0] - c.centre[0]), Math.abs(centre[1] - c.centre[1])) > c.halfWidth / 4) return Infinity;
  let drift = 0;
  now.drift.forEach((d, k) => { drift = Math.max(drift, Math.hypot(d[0] - was.drift[k][0], d[1] - was.drift[k][1], d[2] - was.drift[k][2])); });
  const upA = sunUpOf(geometry, was.sun), upB = sunUpOf(geometry, now.sun);
  const sunShift = Math.hypot(now.sun[ax.h[0]] / upB - was.sun[ax.h[0]] / upA, now.sun[ax.h[1]] / upB - was.sun[ax.h[1]] / upA) * (geometry.top - geometry.bottom);
  return Math.max(drift, sunShift) / texel;
}

/**
 * The full layout for a config camera (CPU reference and tests).
 * @param {object} config normalized config (weather density in a slab shell)
 * @returns {{ axes, top: number, bottom: number, sunUp: number, cascades: Array<{ centre: [number, number], halfWidth: number }>, res: number, slices: number, substeps: number }}
 */
export function shadowLayout(config) {
  const g = shadowGeometry(config), s = config.sun.directionToSun;
  return { axes: g.axes, top: g.top, bottom: g.bottom, sunUp: sunUpOf(g, s), cascades: cascadeCentres(g, config.camera.position, s),
    res: g.res, slices: g.slices, substeps: g.substeps };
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
