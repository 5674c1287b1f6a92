// The macrocell grid's layout and conservative bound, in plain JS (shared by the GPU build kernel,
// which mirrors `cellBound`, and by the CPU reference and tests).
//
// Cells tile the weather map's world tile horizontally (texelsPerCell² texels each, periodic like the
// map) and the occupied altitude range vertically (altitudeSlices equal slices). A cell's bound is an
// upper bound of ρ over the cell that ignores shape and erosion (both only lower ρ):
//   ρ ≤ densityScale·(1 + precip)·c·P,   c = (w·coverage)^(1 − 0.7·anvil·ĥ),
// maximised over the cell: w over every texel whose bilinear footprint touches the cell, dilated by
// one texel (so sub-texel advection offsets stay covered); the exponent at its smallest (top of the
// slice); P ≤ min(rise(ĥ_top), fall(ĥ_bottom)) since the profile is a rising ramp times a falling one.
import { shellAxes } from './axes.js';

const smoothstep = (e0, e1, x) => { const t = Math.min(1, Math.max(0, (x - e0) / (e1 - e0))); return t * t * (3 - 2 * t); };
const mod = (a, n) => ((a % n) + n) % n;

/**
 * @param {object} density normalized weather density in a slab shell
 * @param {{ macrocells: { texelsPerCell: number, altitudeSlices: number } }} march
 */
export function macrocellLayout(density, march) {
  const { texelsPerCell, altitudeSlices } = march.macrocells;
  const [nx, ny] = density.weatherMap.size, [ex, ey] = density.weatherMap.extent;
  const cells = [Math.ceil(nx / texelsPerCell), Math.ceil(ny / texelsPerCell), altitudeSlices];
  const lo = density.bands[0][0], hi = density.bands[density.bands.length - 1][1];
  return { cells, cellSize: [ex / cells[0], ey / cells[1]], altitude: [lo, hi], sliceHeight: (hi - lo) / altitudeSlices,
    origin: density.weatherMap.origin, extent: [ex, ey], texels: [nx, ny], axes: shellAxes(density.shell) };
}

/** Horizontal weather offset of layer L at the density's time (m): (A_h + v_weather)·t. */
export function weatherOffset(density, L) {
  const ax = shellAxes(density.shell), A = density.advection;
  return [(A[ax.h[0]] + L.motion.weather[0]) * density.time, (A[ax.h[1]] + L.motion.weather[1]) * density.time];
}

/** Texel index range (inclusive, unwrapped) whose bilinear support touches world span [x0, x1], dilated by one. */
export function texelRange(x0, x1, origin, offset, extent, n) {
  const u0 = (x0 - origin - offset) / extent, u1 = (x1 - origin - offset) / extent;
  return [Math.floor(u0 * n - 0.5) - 1, Math.floor(u1 * n - 0.5) + 2];
}

/** Upper bound of the profile P over [hn0, hn1]. */
export function profileBound(L, hn0, hn1) {
  const rise = smoothstep(0, Math.max(L.profile.rampUp, 1e-4), hn1);
  const fall = 1 - smoothstep(1 - Math.max(L.profile.rampDown, 1e-4), 1, hn0);
  return Math.min(rise, fall);
}

const CH = { r: 0, g: 1, b: 2, a: 3 };

/** The bound of cell (i, j, l) from the weather map (rgba floats). */
export function cellBound(density, layout, map, i, j, l) {
  const a0 = layout.altitude[0] + l * layout.sliceHeight, a1 = a0 + layout.sliceHeight;
  let bound = 0;
  for (const L of density.layers) {
    if (L.top < a0 || L.base > a1) continue;
    const hn0 = Math.min(1, Math.max(0, (a0 - L.base) / (L.top - L.base))), hn1 = Math.min(1, Math.max(0, (a1 - L.base) / (L.top - L.base)));
    const P = profileBound(L, hn0, hn1);
    if (P <= 0) continue;
    const off = weatherOffset(density, L), [nx, ny] = layout.texels;
    const [tx0, tx1] = texelRange(layout.origin[0] + i * layout.cellSize[0], layout.origin[0] + (i + 1) * layout.cellSize[0], layout.origin[0], off[0], layout.extent[0], nx);
    const [ty0, ty1] = texelRange(layout.origin[1] + j * layout.cellSize[1], layout.origin[1] + (j + 1) * layout.cellSize[1], layout.origin[1], off[1], layout.extent[1], ny);
    let w = 0;
    for (let ty = ty0; ty <= ty1; ty++) for (let tx = tx0; tx <= tx1; tx++) w = Math.max(w, map[4 * (mod(tx, nx) + nx * mod(ty, ny)) + CH[L.channel]]);
    const cw = w * L.coverage;
    const c = cw > 0 ? Math.pow(cw, 1 - 0.7 * L.anvilBias * hn1) : 0;
    bound = Math.max(bound, L.densityScale * (1 + L.precipitation) * c * P);
  }
  return bound;
}

/** The whole grid on the CPU (x fastest, then y, then altitude slice). */
export function buildMacrocellsCPU(density, march, map) {
  const layout = macrocellLayout(density, march), [cx, cy, cz] = layout.cells;
  const out = new Float32Array(cx * cy * cz);
  for (let l = 0; l < cz; l++) for (let j = 0; j < cy; j++) for (let i = 0; i < cx; i++) out[i + cx * (j + cy * l)] = cellBound(density, layout, map, i, j, l);
  return { layout, bounds: out };
}

/** Cell index of a world point (periodic horizontally, clamped vertically). */
export function cellOf(layout, p) {
  const ax = layout.axes, h = p[ax.up];
  const i = mod(Math.floor((p[ax.h[0]] - layout.origin[0]) / layout.cellSize[0]), layout.cells[0]);
  const j = mod(Math.floor((p[ax.h[1]] - layout.origin[1]) / layout.cellSize[1]), layout.cells[1]);
  const l = Math.min(layout.cells[2] - 1, Math.max(0, Math.floor((h - layout.altitude[0]) / layout.sliceHeight)));
  return [i, j, l];
}
