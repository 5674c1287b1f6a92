// Lesson 08 gate: the history fetch itself. The resolve kernel resamples last frame's history at the
// reprojected position with a separable interpolating filter, each texel weighted by how well its ray
// end matches this pixel's, and carries the sample count bilinearly (temporal/resolveKernel.js
// historyLoad). Here that TSL function runs on the GPU over a known image (random texels, so every
// frequency is present; blocks of texels ending nearer and farther, silhouettes) at positions inside and
// beyond the edges, for every filter, and is compared with the same resample in float64. Wrong
// variants — the taps one texel late, another filter's weights, no ray-end weighting, a nearest-texel
// count — are scored against the same GPU readback and must fail the tolerance.
import { gate, sig } from './common.js';
import { RESAMPLE_FILTERS } from '../resample-response.js';
import { MIN_HISTORY_WEIGHT } from '../../examples/webgpu-weather-volume-clouds/temporal/resolveKernel.js';

const W = 12, H = 10, N = 640;
/**
 * Ray ends: texels x < NEAR_EDGE end nearer (ln −0.2: a history texel of geometry in front), texels
 * x ≥ SILHOUETTE farther (ln 0.3), the rest where this pixel's ray does (0); tolerance 0.2.
 */
const NEAR_EDGE = 3, SILHOUETTE = 8, LN_NEAR = -0.2, LN_FAR = 0.3, LN_END = 0, TOLERANCE = 0.2;
/** At least this share of the positions must be compared (the weight-sum cut must not empty the check). */
const MIN_USED = 0.9;
/** float32 against float64 on values of order 1: a formula or tap slip is ≥ 1e-2 (the wrong variants). */
export const RESAMPLE_TOLERANCE = 1e-4;

/** A small deterministic generator (LCG), so the fixture is the same on every run. */
function lcg(seed) { let s = seed >>> 0; return () => ((s = (Math.imul(s, 1664525) + 1013904223) >>> 0) / 2 ** 32); }

export function resampleFixture() {
  const r = lcg(20261221), f32 = Math.fround;
  const image = Array.from({ length: W * H * 4 }, () => f32(r()));
  const aux = Array.from({ length: W * H * 4 }, (_, i) => { const c = i % 4, x = (i >> 2) % W; return f32(c === 0 ? (x < NEAR_EDGE ? LN_NEAR : x >= SILHOUETTE ? LN_FAR : LN_END) : c === 1 ? 16 * r() : 0); });
  // Random positions over the image and one texel beyond it (the edge clamp), then the fractions 0 and ≈ 1.
  const positions = [];
  for (let k = 0; k < N - 64; k++) positions.push(f32(-1 + (W + 2) * r()), f32(-1 + (H + 2) * r()));
  for (let k = 0; k < 32; k++) positions.push(f32(Math.floor(W * r()) + 0.5), f32(Math.floor(H * r()) + 0.5));
  for (let k = 0; k < 32; k++) positions.push(f32(Math.floor(W * r()) + 1.499), f32(Math.floor(H * r()) + 0.5));
  return { width: W, height: H, image, aux, positions, lnEnd: LN_END, tolerance: TOLERANCE };
}

/**
 * The float64 resample historyLoad computes, with switches for the wrong variants.
 * @param {{ weights?: string, tapShift?: number, depthMatch?: boolean, count?: 'bilinear' | 'nearest' }} v
 */
export function cpuHistoryLoad(fx, filter, v = {}) {
  const { width: w, height: h, image, aux, positions, lnEnd, tolerance } = fx, weights = RESAMPLE_FILTERS[v.weights ?? filter];
  const shift = v.tapShift ?? 0, n = positions.length / 2, value = new Float64Array(n * 4), extra = new Float64Array(n * 4);
  const clampI = (i, m) => Math.min(Math.max(i, 0), m - 1);
  for (let k = 0; k < n; k++) {
    const qx = positions[2 * k] - 0.5, qy = positions[2 * k + 1] - 0.5, x0 = Math.floor(qx), y0 = Math.floor(qy), fx_ = qx - x0, fy = qy - y0;
    const wx = weights(fx_), wy = weights(fy), sum = [0, 0, 0, 0];
    let wSum = 0, count = 0;
    for (const [dj, wj] of wy) for (const [di, wi] of wx) {
      const t = clampI(y0 + dj + shift, h) * w + clampI(x0 + di + shift, w);
      const match = v.depthMatch === false ? 1 : Math.exp(-(((aux[4 * t] - lnEnd) / tolerance) ** 2));
      const ww = wi * wj * match;
      for (let c = 0; c < 4; c++) sum[c] += image[4 * t + c] * ww;
      wSum += ww;
      if ((di === 0 || di === 1) && (dj === 0 || dj === 1)) count += v.count === 'nearest'
        ? (di === Math.round(fx_) && dj === Math.round(fy) ? aux[4 * t + 1] : 0)
        : aux[4 * t + 1] * (di === 0 ? 1 - fx_ : fx_) * (dj === 0 ? 1 - fy : fy);
    }
    const norm = Math.abs(wSum) > 1e-3 ? wSum : 1;
    for (let c = 0; c < 4; c++) value[4 * k + c] = sum[c] / norm;
    extra[4 * k] = wSum; extra[4 * k + 1] = count;
  }
  return { value, extra };
}

/** max |a − b| over the channels, at the positions `use` keeps (all when null). */
const maxAbs = (a, b, channels = [0, 1, 2, 3], use = null) => { let m = 0; for (let i = 0; i < a.length; i++) if (channels.includes(i % 4) && (!use || use[i >> 2])) m = Math.max(m, Math.abs(a[i] - b[i])); return m; };
/**
 * The values are compared where the kernel uses them: a weight sum below MIN_HISTORY_WEIGHT is a
 * disocclusion (no history texel ends where this ray does), and there the normalization divides by
 * nearly cancelling weights, so float32 rounding is amplified without reaching the image.
 */
const used = (cpu) => Array.from({ length: cpu.extra.length / 4 }, (_, k) => Math.abs(cpu.extra[4 * k]) >= MIN_HISTORY_WEIGHT);

/** The wrong variants of each filter, scored against that filter's GPU readback. */
const WRONG = (filter) => [
  ['taps one texel late', { tapShift: 1 }],
  [`${filter === 'catmullRom' ? 'keys6' : 'catmullRom'} weights`, { weights: filter === 'catmullRom' ? 'keys6' : 'catmullRom' }],
  ['no ray-end weighting', { depthMatch: false }],
  ['nearest-texel count', { count: 'nearest' }],
];

export async function historyResampleGates({ lab, log }) {
  log('  history resample (GPU historyLoad vs float64)');
  const fx = resampleFixture(), filters = Object.keys(RESAMPLE_FILTERS);
  const r = await lab.scenario('historyResample', { ...fx, filters });
  const gates = [], rows = [];
  gates.push(gate('resample-no-gpu-errors', 'WebGPU validation errors (history resample)', r.errors.length, 0, r.errors.length === 0, r.errors.join(' | ') || undefined));
  for (const filter of filters) {
    const gpu = r[filter], cpu = cpuHistoryLoad(fx, filter), use = used(cpu), nUsed = use.filter(Boolean).length;
    const ev = maxAbs(gpu.value, cpu.value, undefined, use), ew = maxAbs(gpu.extra, cpu.extra, [0]), ec = maxAbs(gpu.extra, cpu.extra, [1]);
    rows.push({ filter, variant: 'float64 resample (the kernel\'s)', maxAbsValue: sig(ev), maxAbsWeight: sig(ew), maxAbsCount: sig(ec), positionsUsed: nUsed, tolerance: RESAMPLE_TOLERANCE });
    gates.push(gate(`resample-${filter}-positions-used`, `${filter}: share of the ${N} positions whose weight sum is ≥ ${MIN_HISTORY_WEIGHT} (compared)`, nUsed / N, MIN_USED, nUsed / N >= MIN_USED));
    gates.push(gate(`resample-${filter}-value`, `${filter}: max |GPU − float64| of the resampled rgba at the ${nUsed} of ${N} positions whose weight sum is ≥ ${MIN_HISTORY_WEIGHT} (the kernel uses those)`, ev, RESAMPLE_TOLERANCE, ev <= RESAMPLE_TOLERANCE));
    gates.push(gate(`resample-${filter}-weight-count`, `${filter}: max |GPU − float64| of the weight sum and the carried count`, Math.max(ew, ec), RESAMPLE_TOLERANCE, Math.max(ew, ec) <= RESAMPLE_TOLERANCE));
    for (const [name, v] of WRONG(filter)) {
      const wrong = cpuHistoryLoad(fx, filter, v), e = v.count ? maxAbs(gpu.extra, wrong.extra, [1]) : maxAbs(gpu.value, wrong.value, undefined, use);
      rows.push({ filter, variant: `wrong: ${name}`, [v.count ? 'maxAbsCount' : 'maxAbsValue']: sig(e), tolerance: RESAMPLE_TOLERANCE });
      gates.push(gate(`resample-${filter}-wrong-${name.replace(/[^a-z0-9]+/gi, '-').toLowerCase()}-fails`, `${filter}, wrong variant (${name}): max |GPU − it| (must exceed the tolerance)`, e, RESAMPLE_TOLERANCE, e > RESAMPLE_TOLERANCE));
    }
  }
  return { gates, tables: [{ title: `The history fetch on the GPU against its float64 resample (${W}×${H} random texels, ${N} positions inside and one texel beyond the edges, texels x < ${NEAR_EDGE} ending nearer and x ≥ ${SILHOUETTE} farther)`, rows }] };
}
