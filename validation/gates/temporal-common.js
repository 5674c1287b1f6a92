// Shared pieces of the temporal gates (lessons 08–09) and the frame bench: the bench scene at a
// size, route variants of it, scripted paths, and errors against a converged reference.
import { loadConfigFile } from '../fixtures.js';
import { validateCloudConfig } from '../../examples/webgpu-weather-volume-clouds/config/index.js';
import { withoutReplacedDecayLength } from '../../examples/webgpu-weather-volume-clouds/config/rules.js';
import { splitRadianceT, relativeRmse } from '../metrics.js';

export const BENCH_FIXTURE = 'validation/fixtures/frame-bench.json';
/**
 * Measured beside the shipped history (lesson 08's tables, bench:tiers, bench:tier-motion): the earlier
 * default, whose variance clip acts on every pixel (the shipped one clips only the pixels marched this
 * frame), and the Lanczos-3 history, better at 64×36 and worse at 192×112.
 */
export const CLIP_ALL = Object.freeze({ clipPixels: 'all' });
export const CLIP_ALL_NAME = 'clip on every pixel (earlier default)';
export const LANCZOS_HISTORY = Object.freeze({ historyFilter: 'lanczos3' });
export const LANCZOS_NAME = 'Lanczos-3 history (6×6)';
/**
 * A normalized temporal section with `patch` over it. A patched decay length (motionPixels or motionDegrees)
 * replaces the other unit's, as an app's does over its tier's: normalized params hold exactly one (the history throws on both).
 */
export const patchTemporal = (temporal, patch = {}) => ({ ...withoutReplacedDecayLength(temporal, patch), ...patch });
export const DT = 1 / 60;                                   // s per frame of every script (the clock and the response)

/** The bench scene at width×height with `patch(raw)` applied; normalized. */
export function benchConfig(width, height, patch = () => ({})) {
  const fx = loadConfigFile(BENCH_FIXTURE), raw = structuredClone(fx.raw);
  raw.camera.width = width; raw.camera.height = height;
  const p = patch(raw);
  for (const [k, v] of Object.entries(p)) raw[k] = v && typeof v === 'object' && !Array.isArray(v) && raw[k] && typeof raw[k] === 'object' ? { ...raw[k], ...v } : v;
  const r = validateCloudConfig(raw, { baseDir: 'validation/fixtures' });
  if (!r.ok) throw new Error(r.errors.map((e) => e.message).join('; '));
  return r.normalized;
}

const rotY = ([x, y, z], a) => [x * Math.cos(a) + z * Math.sin(a), y, -x * Math.sin(a) + z * Math.cos(a)];
const add = (a, b) => a.map((v, i) => v + b[i]), scale = (a, s) => a.map((v) => v * s);

/**
 * Frames of a script. `still`: the bench pose, the clock stopped. `motion`: after `settle` still
 * frames, the view turns (yaw `yawDeg` per frame: the orbit), moves forward `dolly` m per frame and
 * the clock runs (20 m/s wind in the scene), for `frames` frames.
 */
export function pathFrames(config, { settle = 0, frames = 0, yawDeg = 0, dolly = 0, clock = true, reads = [], start = 0 } = {}) {
  const c = config.camera, fwd0 = c.target.map((v, i) => v - c.position[i]);
  const out = [];
  for (let k = 0; k < settle + frames; k++) {
    const m = Math.max(0, k - settle), yaw = (yawDeg * Math.PI / 180) * m;
    const fwd = rotY(fwd0, yaw), flat = rotY([fwd0[0], 0, fwd0[2]], yaw), len = Math.hypot(...flat);
    const position = add(c.position, scale(flat, (dolly * m) / len));
    out.push({ position, target: add(position, fwd), up: c.up, time: clock ? m * DT : 0, frameIndex: start + k, read: reads.includes(k) });
  }
  return out;
}

/**
 * Relative RMSE of L and of 1 − T of an rgba (L, T) readback against a reference readback. With
 * `refNoise` (half the difference of the reference's two half means, which has the variance of the
 * reference itself), also the error with the reference's own noise taken out: out and reference are
 * independent, so E|out − ref|² = |out − truth|² + |ref − truth|² (`Lcorrected`).
 */
export function temporalError(out, ref, refNoise = null) {
  const A = splitRadianceT(out), B = splitRadianceT(ref);
  const e = { L: relativeRmse(A.L, B.L), cover: relativeRmse(A.T.map((t) => 1 - t), B.T.map((t) => 1 - t)) };
  if (refNoise) {
    const N = splitRadianceT(refNoise);
    let num = 0, den = 0, noise = 0;
    for (let i = 0; i < B.L.length; i++) { num += (A.L[i] - B.L[i]) ** 2; den += B.L[i] ** 2; noise += N.L[i] ** 2; }
    e.refNoiseL = Math.sqrt(noise / den);
    e.Lcorrected = Math.sqrt(Math.max(0, num - noise) / den);
  }
  return e;
}

/** RMS over several frames' relative errors (the motion path's one number). */
export const rms = (xs) => Math.sqrt(xs.reduce((s, x) => s + x * x, 0) / xs.length);

export const nonFinite = (a) => { let n = 0; for (const v of a) if (!Number.isFinite(v)) n++; return n; };
