// The macrocell grid's layout and conservative majorant, in plain JS (the CPU mirror of the GPU
// build in MacrocellGrid.js, used by the reference, the tests and the memory table).
//
// Cells tile the weather map's world tile horizontally (texelsPerCell² texels each, periodic like the
// map) and the occupied altitude range vertically (altitudeSlices equal slices). A cell's majorant is
// an upper bound of ρ over the cell and over a time window [t0, t1], ignoring shape, detail and
// turbulence (they only move or lower ρ under coverage × profile):
//   ρ ≤ densityScale·(1 + precip)·c·P,   c = min(w·coverage·scale, 1)^(1 − 0.7·anvil·ĥ),
// maximised over the cell: w over every texel whose bilinear footprint touches the cell at any
// weather offset the window reaches, dilated by one texel; the exponent at its smallest (top of the
// slice); P ≤ min(rise(ĥ_top), fall(ĥ_bottom)) since the profile is a rising ramp times a falling one.
import { shellAxes } from './axes.js';

const smoothstep = (e0, e1, x) => { const t = Math.min(1, Math.max(0, (x - e0) / (e1 - e0))); return t * t * (3 - 2 * t); };
const mod = (a, n) => ((a % n) + n) % n;
const fract = (v) => v - Math.floor(v);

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

/** Horizontal weather velocity of layer L (m/s): common advection plus the layer's relative motion. */
export function weatherVelocity(density, L) {
  const ax = shellAxes(density.shell), A = density.advection;
  return [A[ax.h[0]] + L.motion.weather[0], A[ax.h[1]] + L.motion.weather[1]];
}

/** Horizontal weather offset of layer L at the density's time (m): (A_h + v_weather)·t. */
export function weatherOffset(density, L) {
  const v = weatherVelocity(density, L);
  return [v[0] * density.time, v[1] * density.time];
}

/**
 * The weather map's uv shift of layer L over the window [t0, t1], reduced in float64 to a small
 * range: the sample uv of a tile point u at time t is u − s(t), s(t) = v·t/extent; returns
 * [[sMin_u, sMax_u], [sMin_v, sMax_v]] with s(t) ∈ [sMin, sMax] modulo whole tiles.
 */
export function weatherShiftRange(density, L, [t0, t1]) {
  const v = weatherVelocity(density, L), ext = density.weatherMap.extent;
  return [0, 1].map((i) => {
    const base = fract((v[i] * t0) / ext[i]), delta = (v[i] * (t1 - t0)) / ext[i];
    return [base + Math.min(0, delta), base + Math.max(0, delta)];
  });
}

/** Default window (s): the time the fastest layer's weather needs to travel `texels` texels (∞ when still). */
export function majorantWindow(density, texels = 2) {
  const texel = Math.min(density.weatherMap.extent[0] / density.weatherMap.size[0], density.weatherMap.extent[1] / density.weatherMap.size[1]);
  const speed = Math.max(...density.layers.map((L) => Math.hypot(...weatherVelocity(density, L))));
  return speed > 0 ? (texels * texel) / speed : Infinity;
}

/** Texel index range (inclusive, unwrapped) whose bilinear support touches tile-uv span [u0, u1] shifted by [sMin, sMax], dilated by one. */
export function texelRange(u0, u1, [sMin, sMax], n) {
  return [Math.floor((u0 - sMax) * n - 0.5) - 1, Math.floor((u1 - sMin) * n - 0.5) + 2];
}

/** Upper bound of the profile P over [hn0, hn1]. */
export function profileMajorant(L, hn0, hn1) {
  const rise = smoothstep(0, Math.max(L.profile.rampUp, 1e-4), hn1);
  const fall = 1 - smoothstep(1 - Math.max(L.profile.rampDown, 1e-4), 1, hn0);
  return Math.min(rise, fall);
}

const CH = { r: 0, g: 1, b: 2, a: 3 };

/**
 * The majorant of cell (i, j, l) from the weather map (rgba floats) over the time window.
 * @param {[number, number]} [window] [t0, t1] (s); default the density's own time
 */
export function cellMajorant(density, layout, map, i, j, l, window = [density.time, density.time]) {
  const a0 = layout.altitude[0] + l * layout.sliceHeight, a1 = a0 + layout.sliceHeight;
  const scale = density.coverageScale ?? 1;
  let majorant = 0;
  for (const L of density.layers) {
    if (L.top < a0 || L.base > a1) continue;
    const hn0 = Math.min(1, Math.max(0, (a0 - L.base) / (L.top - L.base))), hn1 = Math.min(1, Math.max(0, (a1 - L.base) / (L.top - L.base)));
    const P = profileMajorant(L, hn0, hn1);
    if (P <= 0) continue;
    const [su, sv] = weatherShiftRange(density, L, window), [nx, ny] = layout.texels, [cx, cy] = layout.cells;
    const [tx0, tx1] = texelRange(i / cx, (i + 1) / cx, su, nx), [ty0, ty1] = texelRange(j / cy, (j + 1) / cy, sv, ny);
    let w = 0;
    for (let ty = ty0; ty <= ty1; ty++) for (let tx = tx0; tx <= tx1; tx++) w = Math.max(w, map[4 * (mod(tx, nx) + nx * mod(ty, ny)) + CH[L.channel]]);
    const cw = Math.min(1, Math.max(0, w) * L.coverage * scale);
    const c = cw > 0 ? Math.pow(cw, 1 - 0.7 * L.anvilBias * hn1) : 0;
    majorant = Math.max(majorant, L.densityScale * (1 + L.precipitation) * c * P);
  }
  return majorant;
}

/** The whole grid on the CPU (x fastest, then y, then altitude slice): `majorants[i + cx·(j + cy·l)]`. */
export function buildMacrocellsCPU(density, march, map, window) {
  const layout = macrocellLayout(density, march), [cx, cy, cz] = layout.cells;
  const out = new Float32Array(cx * cy * cz);
  for (let l = 0; l < cz; l++) for (let j = 0; j < cy; j++) for (let i = 0; i < cx; i++) out[i + cx * (j + cy * l)] = cellMajorant(density, layout, map, i, j, l, window);
  return { layout, majorants: out };
}

/** Cell index of a world point (periodic horizontally, clamped vertically). */
export function cellOf(layout, p) {
  const ax = layout.axes, h = p[ax.up];
  const i = mod(Math.floor((p[ax.h[0]] - layout.origin[0]) / layout.cellSize[0]), layout.cells[0]);
  const j = mod(Math.floor((p[ax.h[1]] - layout.origin[1]) / layout.cellSize[1]), layout.cells[1]);
  const l = Math.min(layout.cells[2] - 1, Math.max(0, Math.floor((h - layout.altitude[0]) / layout.sliceHeight)));
  return [i, j, l];
}
