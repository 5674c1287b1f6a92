// Ray intervals through cloud shells (CPU float64), mirroring march/segments.js on the GPU.
// A shell's occupied altitude bands (merged on the CPU from the layers) each give at most two
// segments along a ray; gaps between bands are never marched.

/** Ray/sphere intersection [t0, t1] (empty: t1 < t0). */
export function raySphere(o, d, c, r) {
  const oc = [o[0] - c[0], o[1] - c[1], o[2] - c[2]];
  const b = oc[0] * d[0] + oc[1] * d[1] + oc[2] * d[2];
  const cc = oc[0] * oc[0] + oc[1] * oc[1] + oc[2] * oc[2] - r * r;
  const disc = b * b - cc;
  if (disc < 0) return [Infinity, -Infinity];
  const s = Math.sqrt(disc);
  return [-b - s, -b + s];
}

/**
 * Segments of the ray inside the bands, clipped to [tMin, tMax] and, for spheres, cut at the planet.
 * @param {object} shell normalized shell
 * @param {Array<[number, number]>} bands occupied altitude intervals, ascending
 * @returns {Array<[number, number]>}
 */
export function shellSegments(shell, bands, o, d, tMin, tMax) {
  const out = [];
  const push = (a, b) => { a = Math.max(a, tMin); b = Math.min(b, tMax); if (b > a) out.push([a, b]); };
  if (shell.kind === 'sphere') {
    const c = shell.planetCenter, R = shell.planetRadius;
    const [p0, p1] = raySphere(o, d, c, R);
    if (p1 > p0 && p0 > 0) tMax = Math.min(tMax, p0);   // the planet is opaque
    for (const [lo, hi] of bands) {
      const [a0, a1] = raySphere(o, d, c, R + hi);
      if (!(a1 > a0)) continue;
      const [b0, b1] = raySphere(o, d, c, R + lo);
      if (b1 > b0) { push(a0, Math.min(a1, b0)); push(Math.max(a0, b1), a1); } else push(a0, a1);
    }
  } else {
    const up = shell.up === 'y' ? 1 : 2;
    for (const [lo, hi] of bands) {
      if (Math.abs(d[up]) < 1e-12) { if (o[up] >= lo && o[up] <= hi) push(0, Infinity); continue; }
      const ta = (lo - o[up]) / d[up], tb = (hi - o[up]) / d[up];
      push(Math.min(ta, tb), Math.max(ta, tb));
    }
  }
  return out.sort((x, y) => x[0] - y[0]);
}

/** Distance from x along the sun direction s to where it leaves the outermost band (≤ cap); −1 if the planet blocks it. */
export function sunExitDistance(shell, bands, x, s, cap) {
  const top = bands[bands.length - 1][1];
  if (shell.kind === 'sphere') {
    const c = shell.planetCenter, R = shell.planetRadius;
    const [p0] = raySphere(x, s, c, R);
    const [, a1] = raySphere(x, s, c, R + top);
    if (p0 > 0 && p0 < a1) return -1;
    return Math.min(Math.max(a1, 0), cap);
  }
  const up = shell.up === 'y' ? 1 : 2;
  if (s[up] <= 1e-6) return cap;
  return Math.min(Math.max((top - x[up]) / s[up], 0), cap);
}

/**
 * Step counts per segment for a primary budget of N steps over the total length:
 * Δ = Σℓ/N, n_i = max(1, ⌈ℓ_i/Δ⌉) (one segment gets exactly N).
 */
export function stepCounts(segments, N) {
  const total = segments.reduce((s, [a, b]) => s + (b - a), 0);
  if (!(total > 0)) return segments.map(() => 0);
  const delta = total / N;
  return segments.map(([a, b]) => Math.max(1, Math.ceil((b - a) / delta - 1e-6)));
}

/**
 * The vertical through x for the sky-light term: the local up (slab axis, or radial for a sphere)
 * and the distances along it to the top of the highest band and down to the base of the lowest.
 * @returns {{ up: number[], lUp: number, lDown: number }}
 */
export function skyColumnWeather(shell, bands, x) {
  const top = bands[bands.length - 1][1], bottom = bands[0][0];
  if (shell.kind === 'sphere') {
    const c = shell.planetCenter, v = [x[0] - c[0], x[1] - c[1], x[2] - c[2]], r = Math.hypot(...v), alt = r - shell.planetRadius;
    return { up: v.map((a) => a / r), lUp: Math.max(top - alt, 0), lDown: Math.max(alt - bottom, 0) };
  }
  const k = shell.up === 'y' ? 1 : 2, up = [0, 0, 0];
  up[k] = 1;
  return { up, lUp: Math.max(top - x[k], 0), lDown: Math.max(x[k] - bottom, 0) };
}

/**
 * The stretches of the vertical through x that lie in the bands, as [from, len] along +up (upward) and
 * −up (downward): the column samples of the sky term and the escape weight are spent there only
 * (march/column.js), since the air between layers holds no cloud.
 */
export function columnStretchesWeather(shell, bands, x) {
  const { up } = skyColumnWeather(shell, bands, x);
  const h = shell.kind === 'sphere' ? Math.hypot(x[0] - shell.planetCenter[0], x[1] - shell.planetCenter[1], x[2] - shell.planetCenter[2]) - shell.planetRadius : x[shell.up === 'y' ? 1 : 2];
  const upward = bands.map(([b0, b1]) => { const from = Math.max(b0 - h, 0); return [from, Math.max(b1 - h - from, 0)]; });
  const downward = bands.map(([b0, b1]) => { const from = Math.max(h - b1, 0); return [from, Math.max(h - b0 - from, 0)]; });
  return { up, upward, downward };
}
