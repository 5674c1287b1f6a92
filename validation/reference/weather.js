// CPU float64 weather-shaped density: the oracle for medium/weatherDensity.js, term by term.
// It samples the same generated noise volumes and weather map (read back from the GPU once) with
// the GPU's filtering conventions: texel centres at (i + ½)/n, linear interpolation, repeat wrap.

const mod = (a, n) => ((a % n) + n) % n;
const smoothstep = (e0, e1, x) => { const t = Math.min(1, Math.max(0, (x - e0) / (e1 - e0))); return t * t * (3 - 2 * t); };
const saturate = (x) => Math.min(1, Math.max(0, x));

/** Trilinear, repeat-wrapped sampler of an n×n×n single-channel volume at uvw (period 1). */
export function volumeSamplerRepeat(data, n) {
  return (u, v, w) => {
    const x = u * n - 0.5, y = v * n - 0.5, z = w * n - 0.5;
    const x0 = Math.floor(x), y0 = Math.floor(y), z0 = Math.floor(z);
    const fx = x - x0, fy = y - y0, fz = z - z0;
    const X0 = mod(x0, n), X1 = mod(x0 + 1, n), Y0 = mod(y0, n), Y1 = mod(y0 + 1, n), Z0 = mod(z0, n), Z1 = mod(z0 + 1, n);
    const at = (a, b, c) => data[a + n * (b + n * c)];
    const c00 = at(X0, Y0, Z0) * (1 - fx) + at(X1, Y0, Z0) * fx, c10 = at(X0, Y1, Z0) * (1 - fx) + at(X1, Y1, Z0) * fx;
    const c01 = at(X0, Y0, Z1) * (1 - fx) + at(X1, Y0, Z1) * fx, c11 = at(X0, Y1, Z1) * (1 - fx) + at(X1, Y1, Z1) * fx;
    return (c00 * (1 - fy) + c10 * fy) * (1 - fz) + (c01 * (1 - fy) + c11 * fy) * fz;
  };
}

/** Bilinear, repeat-wrapped sampler of an nx×ny RGBA map; returns channel `ch` (0..3). */
export function mapSamplerRepeat(data, nx, ny) {
  return (u, v, ch) => {
    const x = u * nx - 0.5, y = v * ny - 0.5;
    const x0 = Math.floor(x), y0 = Math.floor(y), fx = x - x0, fy = y - y0;
    const X0 = mod(x0, nx), X1 = mod(x0 + 1, nx), Y0 = mod(y0, ny), Y1 = mod(y0 + 1, ny);
    const at = (a, b) => data[4 * (a + nx * b) + ch];
    return (at(X0, Y0) * (1 - fx) + at(X1, Y0) * fx) * (1 - fy) + (at(X0, Y1) * (1 - fx) + at(X1, Y1) * fx) * fy;
  };
}

const CH = { r: 0, g: 1, b: 2, a: 3 };

/** Up axis index and the two horizontal axis indices of a shell. */
export { shellAxes } from '../../examples/webgpu-weather-volume-clouds/majorant/axes.js';
import { shellAxes } from '../../examples/webgpu-weather-volume-clouds/majorant/axes.js';

/** Altitude of a point for a normalized shell (slab: the up coordinate; sphere: |x − c| − R). */
export function altitudeFn(shell) {
  if (shell.kind === 'sphere') {
    const c = shell.planetCenter, R = shell.planetRadius;
    return (p) => Math.hypot(p[0] - c[0], p[1] - c[1], p[2] - c[2]) - R;
  }
  const up = shellAxes(shell).up;
  return (p) => p[up];
}

/** Offsets (uvw) of the detail volume giving the turbulence vector's components (medium/weatherDensity.js). */
export const TURBULENCE_OFFSETS = [[0, 0, 0], [0.31, 0.57, 0.13], [0.71, 0.19, 0.47]];

/**
 * ρ(x) for a normalized weather density.
 * @param {object} density config.medium.density (kind 'weather')
 * @param {{ weatherMap: Float32Array, shape: Float32Array, detail: Float32Array }} data
 * @param {{ erosion?: boolean }} [opts] erosion: false gives the uneroded mass (for tests of "detail only erodes")
 */
export function weatherDensitySampler(density, data, opts = {}) {
  const erode = opts.erosion !== false;
  const ax = shellAxes(density.shell), altitude = altitudeFn(density.shell);
  const W = mapSamplerRepeat(data.weatherMap, density.weatherMap.size[0], density.weatherMap.size[1]);
  const S3 = volumeSamplerRepeat(data.shape, density.noise.shape.size);
  const D3 = volumeSamplerRepeat(data.detail, density.noise.detail.size);
  const A = density.advection, t = density.time, o = density.weatherMap.origin, ext = density.weatherMap.extent;
  const scale = density.coverageScale ?? 1;
  const Ah = [A[ax.h[0]], A[ax.h[1]]];
  return (p) => {
    const h = altitude(p);
    for (const L of density.layers) {
      const hn = (h - L.base) / (L.top - L.base);
      if (!(hn >= 0 && hn <= 1)) continue;
      const P = smoothstep(0, Math.max(L.profile.rampUp, 1e-4), hn) * (1 - smoothstep(1 - Math.max(L.profile.rampDown, 1e-4), 1, hn));
      const mw = L.motion.weather;
      const u = (p[ax.h[0]] - o[0] - (Ah[0] + mw[0]) * t) / ext[0], v = (p[ax.h[1]] - o[1] - (Ah[1] + mw[1]) * t) / ext[1];
      const w = Math.min(1, Math.max(0, W(u, v, CH[L.channel])) * L.coverage * scale);
      const c = w > 0 ? Math.pow(w, 1 - 0.7 * L.anvilBias * hn) : 0;
      // Turbulence: a bounded displacement of the shape/detail lookups (never of coverage or altitude).
      let q = p;
      const turb = L.turbulence ?? { amplitude: 0, scale: 1 }, mt = L.motion.turbulence ?? [0, 0, 0];
      if (turb.amplitude > 0) {
        const a = [0, 1, 2].map((i) => (p[i] - (A[i] + mt[i]) * t) / turb.scale);
        q = [0, 1, 2].map((i) => p[i] + turb.amplitude * (2 * D3(a[0] + TURBULENCE_OFFSETS[i][0], a[1] + TURBULENCE_OFFSETS[i][1], a[2] + TURBULENCE_OFFSETS[i][2]) - 1));
      }
      const ms = L.motion.shape, md = L.motion.detail;
      const S = S3((q[0] - (A[0] + ms[0]) * t) / L.shapeScale, (q[1] - (A[1] + ms[1]) * t) / L.shapeScale, (q[2] - (A[2] + ms[2]) * t) / L.shapeScale);
      const shaped = saturate((S - (1 - c)) / Math.max(c, 1e-4));
      const type = L.typeChannel ? Math.min(Math.max(W(u, v, CH[L.typeChannel]), 0), 1) : L.cloudType;   // per texel from the map (clamped, as the kernel does), or the layer's constant
      const M = c * P * (S + (shaped - S) * type) * (1 + L.precipitation * (1 - hn));
      if (!erode) return L.densityScale * M;
      const D = D3((q[0] - (A[0] + md[0]) * t) / L.detailScale, (q[1] - (A[1] + md[1]) * t) / L.detailScale, (q[2] - (A[2] + md[2]) * t) / L.detailScale);
      const e = L.erosion * (1 - 0.7 * hn);
      return L.densityScale * Math.max(0, M - e * D * (1 - saturate(M)));
    }
    return 0;
  };
}
