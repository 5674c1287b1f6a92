// CPU float64 reference integrator: the oracle for the GPU gates.
// Same optical model and conventions as the GPU kernel (camera model, voxel-centre trilinear
// sampling clamped over the outer half voxel, medium only inside the bounds, collimated sun of
// irradiance E, single scattering), but in float64, with its own (finer) step counts and
// stratified sub-pixel rays so it converges to the pixel-area average.
// Browser-safe: no Node imports, so the live lesson examples can run it on tiny images.
import { cameraBasis, rayDirection, stratifiedOffsets } from '../../examples/webgpu-weather-volume-clouds/camera-model.js';
import { evaluatePhase } from '../../examples/webgpu-weather-volume-clouds/medium/phase.js';
import { weatherDensitySampler } from './weather.js';
import { shellSegments, sunExitDistance, stepCounts, skyColumnWeather, columnStretchesWeather } from './intervals.js';
import { hemisphereUp, diffuseTransmission, phaseMeanCosine, groundRadiance } from '../../examples/webgpu-weather-volume-clouds/medium/skyLight.js';
import { marchedBands, scatteringOctaves, powderWeight, escapeKappa, escapeProbability } from '../../examples/webgpu-weather-volume-clouds/medium/shell.js';

/**
 * Slab intersection of a ray with an axis-aligned box.
 * @returns {[number, number]} [tEnter, tExit]; empty when tExit <= tEnter.
 */
export function rayBox(o, d, bmin, bmax) {
  let t0 = -Infinity, t1 = Infinity;
  for (let k = 0; k < 3; k++) {
    if (d[k] === 0) {
      if (o[k] < bmin[k] || o[k] > bmax[k]) return [Infinity, -Infinity];
      continue;
    }
    const a = (bmin[k] - o[k]) / d[k], b = (bmax[k] - o[k]) / d[k];
    t0 = Math.max(t0, Math.min(a, b));
    t1 = Math.min(t1, Math.max(a, b));
  }
  return [t0, t1];
}

/**
 * Dimensionless density ρ(x) for a normalized medium.density.
 * grid: samples at voxel centres boundsMin + (i + 0.5)/n · size, x fastest; trilinear; clamped to the
 * edge value over the outer half voxel (what a GPU linear sampler with clamp-to-edge does).
 * @param {object} density normalized medium.density
 * @param {Float32Array|null} data grid values (kind 'grid')
 * @returns {(p: number[]) => number}
 */
export function densitySampler(density, data) {
  if (density.kind === 'box') return () => density.value;
  const [nx, ny, nz] = density.dims;
  const bmin = density.boundsMin, bmax = density.boundsMax;
  const sx = nx / (bmax[0] - bmin[0]), sy = ny / (bmax[1] - bmin[1]), sz = nz / (bmax[2] - bmin[2]);
  const clamp = (v, hi) => (v < 0 ? 0 : v > hi ? hi : v);
  return (p) => {
    const ux = clamp((p[0] - bmin[0]) * sx - 0.5, nx - 1);
    const uy = clamp((p[1] - bmin[1]) * sy - 0.5, ny - 1);
    const uz = clamp((p[2] - bmin[2]) * sz - 0.5, nz - 1);
    const x0 = Math.floor(ux), y0 = Math.floor(uy), z0 = Math.floor(uz);
    const x1 = Math.min(x0 + 1, nx - 1), y1 = Math.min(y0 + 1, ny - 1), z1 = Math.min(z0 + 1, nz - 1);
    const fx = ux - x0, fy = uy - y0, fz = uz - z0;
    const at = (x, y, z) => data[x + nx * (y + ny * z)];
    const c00 = at(x0, y0, z0) * (1 - fx) + at(x1, y0, z0) * fx;
    const c10 = at(x0, y1, z0) * (1 - fx) + at(x1, y1, z0) * fx;
    const c01 = at(x0, y0, z1) * (1 - fx) + at(x1, y0, z1) * fx;
    const c11 = at(x0, y1, z1) * (1 - fx) + at(x1, y1, z1) * fx;
    return (c00 * (1 - fy) + c10 * fy) * (1 - fz) + (c01 * (1 - fy) + c11 * fy) * fz;
  };
}

/** Thick-step splitting when a config has no march section (the reference preset's). */
const THICK_DEFAULTS = { split: true, atCentre: true, maxStepOpticalDepth: 0.1, maxSubsteps: 32 };
/** Below this transmittance a thick step is not split (march/scatteringStep.js THICK_MIN_T). */
const THICK_MIN_T = 1e-6;

/** (1 − e^{−x})/x without cancellation for small x (the σt → 0 limit of the energy-conserving step). */
export function oneMinusExpOverX(x) {
  return x < 1e-4 ? 1 - x / 2 + (x * x) / 6 : -Math.expm1(-x) / x;
}

/**
 * Radiance and transmittance along one ray, single scattering, collimated sun.
 * Primary march: the ray's segments (bounds or shell bands ∩ [tMin, tMax]) share a budget of N
 * steps (Δ = Σℓ/N, n_i = max(1, ⌈ℓ_i/Δ⌉)); samples at fraction ξ of each step (½ = midpoint);
 * energy-conserving update L += T·j·(1 − e^{−σtΔs})/σt, T *= e^{−σtΔs}.
 * Sun transmittance: M equal midpoint steps from the sample to where the sun ray leaves the medium
 * (zero when the planet blocks it). A step with σtΔs above march.maxStepOpticalDepth at its centre (model.thick.atCentre; else at the sample; while T > 1e-6)
 * is split into m ≤ maxSubsteps substeps, τ☉ marched at each substep's sample and taken linear across the
 * substep with the slope of its neighbours' difference (march/scatteringStep.js; "splitEnds": at the step's two ends, linear between).
 * @param {number} [xi] first-sample offset in [0, 1) (default ½)
 * @param {number} [xiLight] offset of the sun and column samples in their intervals, [0, 1) (default ½: midpoints; march/sunTransmittance.js)
 */
export function integrateRay(model, o, d, tMin, tMax, xi = 0.5, xiLight = 0.5) {
  const { rho, betaS, betaT, sunDir, E, phase, primarySteps: N, lightSteps: M } = model;
  const segments = model.segments(o, d, tMin, tMax);
  const L = [0, 0, 0];
  let T = 1, fetches = 0;
  if (!segments.length) return { L, T, fetches };
  const counts = stepCounts(segments, N);
  const cosTheta = d[0] * sunDir[0] + d[1] * sunDir[1] + d[2] * sunDir[2];
  // Octave i (multiple-scattering approximation; one octave = single scattering): scattering ×b^i,
  // sun optical depth ×a^i, phase g ×c^i. Powder: source ×= mix(1, 1 − e^{−2τ☉}, weight).
  const octaves = model.octaves ?? [[1, 1, 1]], powder = model.powder ?? 0, sky = model.sky;
  const ph = octaves.map(([, , c]) => evaluatePhase(scalePhase(phase, c), cosTheta));
  const skyL = [0, 0, 0], kappa = model.kappa ?? Infinity, needColumn = !!sky || (kappa !== Infinity && octaves.length > 1);
  const x = [0, 0, 0], y = [0, 0, 0], q = [0, 0, 0];
  // τ☉ from a point: M steps (at (j + ξ☉)Δ) to where the sun ray leaves the medium (0 when it leaves at once or the planet blocks it).
  const tauSunAt = (p, tl) => {
    if (!(tl > 0)) return 0;
    const dl = tl / M;
    let tau = 0;
    for (let j = 0; j < M; j++) {
      const s = (j + xiLight) * dl;
      y[0] = p[0] + sunDir[0] * s; y[1] = p[1] + sunDir[1] * s; y[2] = p[2] + sunDir[2] * s;
      tau += rho(y) * dl; fetches++;
    }
    return tau * betaT;
  };
  const thick = model.thick ?? THICK_DEFAULTS;
  // One sample of constant σt over [step start, +ds]: the midpoint source, or (thick) τ☉ at both ends.
  const addSample = (p, r, ds, tauSun, tl, tauB) => {
    const col = needColumn ? columnDepths(model, p, xiLight) : null;
    const P = col ? escapeProbability(kappa, col.tauUp, col.tauDown) : 1;
    const sigmaT = r * betaT, eT = oneMinusExpOverX(sigmaT * ds);
    let source = 0;
    if (tl >= 0) {
      for (let o = 0, Pi = 1; o < octaves.length; o++, Pi *= P) {
        const a = octaves[o][0];
        // Midpoint: e^{−aτ☉}(1 − e^{−σt h})/(σt h). Thick: e^{−aτA − min(X,0)}(1 − e^{−|X|})/|X|, X = σt h + a(τB − τA).
        const f = tauB === null ? Math.exp(-a * tauSun) * eT
          : (() => { const X = sigmaT * ds + a * (tauB - tauSun); return Math.exp(-a * tauSun - Math.min(X, 0)) * oneMinusExpOverX(Math.abs(X)); })();
        source += ph[o] * octaves[o][1] * f * Pi;
      }
      if (powder) source *= 1 - powder + powder * -Math.expm1(-2 * (tauB === null ? tauSun : (tauSun + tauB) / 2));
    }
    if (sky) skyInScatter(model, col, d, skyL);
    const w = T * ds;
    for (let c = 0; c < 3; c++) L[c] += w * r * betaS[c] * (E[c] * source + skyL[c] * eT);
    T *= Math.exp(-sigmaT * ds);
  };
  segments.forEach(([t0, t1], k) => {
    const n = counts[k], ds = (t1 - t0) / n;
    for (let i = 0; i < n; i++) {
      const t = t0 + (i + xi) * ds;
      x[0] = o[0] + d[0] * t; x[1] = o[1] + d[1] * t; x[2] = o[2] + d[2] * t;
      const r = rho(x); fetches++;
      // The split is decided at the step's centre ("splitAtSample" and "splitEnds": at the jittered sample);
      // at ξ = ½ the sample is the centre and, as on the GPU, nothing more is fetched, nor below T = 1e-6 (no step splits there).
      let rs0 = r;
      if (thick.split && thick.atCentre && xi !== 0.5 && T > THICK_MIN_T) { const tc = t - (xi - 0.5) * ds; q[0] = o[0] + d[0] * tc; q[1] = o[1] + d[1] * tc; q[2] = o[2] + d[2] * tc; rs0 = rho(q); fetches++; }
      const isThick = thick.split && rs0 * betaT * ds > thick.maxStepOpticalDepth && T > THICK_MIN_T;
      if (r <= 0 && !isThick) continue;
      if (!isThick) {
        const tl = model.sunExit(x);
        addSample(x, r, ds, tl >= 0 ? tauSunAt(x, tl) : 0, tl, null);
        continue;
      }
      // Thick step (march/scatteringStep.js): m substeps, each with its own density sample and τ☉ marched at
      // that sample; across substep j, τ☉ on the line through τ_j with slope (τ_{j+1} − τ_{j−1})/(substeps between), ≥ 0.
      const m = Math.min(Math.ceil(rs0 * betaT * ds / thick.maxStepOpticalDepth), thick.maxSubsteps), hs = ds / m, start = t - xi * ds;
      const exitAt = (tt) => { q[0] = o[0] + d[0] * tt; q[1] = o[1] + d[1] * tt; q[2] = o[2] + d[2] * tt; return model.sunExit(q); };
      const at = (tt, tl) => { q[0] = o[0] + d[0] * tt; q[1] = o[1] + d[1] * tt; q[2] = o[2] + d[2] * tt; return tauSunAt(q, tl); };
      const ends = thick.sunAtEnds ? [at(start, exitAt(start)), at(start + ds, exitAt(start + ds))] : null;
      const exits = Array.from({ length: m }, (_, j) => exitAt(start + (j + xi) * hs));
      const tau = ends ? null : exits.map((tl, j) => at(start + (j + xi) * hs, tl));
      // A blocked neighbour (exit < 0: the planet's shadow, τ☉ = 0) is no neighbour for the slope (blockedNeighbours 'zero', the wrong variant, takes it).
      const lit = (j) => exits[j] >= 0 || thick.blockedNeighbours === 'zero';
      for (let j = 0; j < m; j++) {
        const ts = start + (j + xi) * hs, xs = [o[0] + d[0] * ts, o[1] + d[1] * ts, o[2] + d[2] * ts];
        const rs = rho(xs); fetches++;
        let tauA, tauB;
        if (ends) { tauA = ends[0] + (j / m) * (ends[1] - ends[0]); tauB = ends[0] + ((j + 1) / m) * (ends[1] - ends[0]); } else {
          const lo = j > 0 && lit(j - 1) ? j - 1 : j, hi = j < m - 1 && lit(j + 1) ? j + 1 : j, slope = hi > lo ? (tau[hi] - tau[lo]) / (hi - lo) : 0;
          tauA = Math.max(tau[j] - slope * xi, 0); tauB = Math.max(tau[j] + slope * (1 - xi), 0);
        }
        if (rs > 0) addSample(xs, rs, hs, tauA, exits[j], tauB);
      }
    }
  });
  return { L, T, fetches };
}

/**
 * Optical depths τ↑ / τ↓ straight up / down from x to the medium's bounds, `columnSteps`
 * samples (at (j + ξ☉)Δ, midpoints by default) in each stretch of the medium the vertical crosses (each band; the box for grids), shared by
 * the sky term and the escape-weighted octaves, and the up vector.
 */
function columnDepths(model, x, xiLight = 0.5) {
  const { rho, betaT, columnSteps: n } = model, col = model.skyColumn(x), y = [0, 0, 0];
  const tau = (dir, stretches) => {
    let total = 0;
    for (const [from, len] of stretches) {
      if (!(len > 0)) continue;
      const dl = len / n;
      let s = 0;
      for (let j = 0; j < n; j++) {
        const t = dir * (from + (j + xiLight) * dl);
        y[0] = x[0] + col.up[0] * t; y[1] = x[1] + col.up[1] * t; y[2] = x[2] + col.up[2] * t;
        s += rho(y);
      }
      total += s * dl * betaT;
    }
    return total;
  };
  return { up: col.up, tauUp: tau(1, col.upward), tauDown: tau(-1, col.downward) };
}

/** Sky and ground light for a ray along d at a sample with column depths col (medium/skyLight.js): L_sky·H·t(τ↑) + L_gnd·(1 − H)·t(τ↓). Writes into out. */
function skyInScatter(model, col, d, out) {
  const sky = model.sky;
  const H = hemisphereUp(-(d[0] * col.up[0] + d[1] * col.up[1] + d[2] * col.up[2]), sky.gEff);
  const up = diffuseTransmission(sky.diffusion, col.tauUp), down = diffuseTransmission(sky.diffusion, col.tauDown);
  for (let c = 0; c < 3; c++) out[c] = sky.radiance[c] * H * up + sky.ground[c] * (1 - H) * down;
}

/**
 * The sky term's constants from a normalized config, or null when it adds nothing (off, or a black
 * sky and ground): radiances, steps, k and γ·ḡ. The ground's radiance from its albedo uses the sun's
 * up-component at `upAtCamera` (the GPU's uniform does the same).
 */
export function skyModel(config, upAtCamera) {
  const sl = config.lighting?.skyLight, s = config.sky;
  if (!sl?.enabled || !s) return null;
  const E = config.sun.irradiance, sd = config.sun.directionToSun;
  const mu = sd[0] * upAtCamera[0] + sd[1] * upAtCamera[1] + sd[2] * upAtCamera[2];
  const ground = s.groundRadiance ?? groundRadiance(s.groundAlbedo, E, mu, s.radiance);
  if (s.radiance.every((v) => v === 0) && ground.every((v) => v === 0)) return null;
  return { radiance: s.radiance, ground, diffusion: sl.diffusion, gEff: sl.anisotropy * phaseMeanCosine(config.medium.phase) };
}

/** The phase config with its asymmetry scaled by c (octave i of the multiple-scattering approximation). */
function scalePhase(phase, c) {
  if (c === 1) return phase;
  if (phase.kind === 'dualLobe') return { ...phase, g1: phase.g1 * c, g2: phase.g2 * c };
  return { ...phase, g: phase.g * c };
}

/** Scalar extinction coefficient at ρ = 1; the kernel requires grey extinction (validated). */
export const greyExtinction = (medium) => medium.betaS[0] + medium.betaA[0];

/**
 * Build the per-render constants from a normalized config.
 * @param {object} config normalized config (examples/webgpu-weather-volume-clouds/config/index.js)
 * @param {Float32Array|{weatherMap: Float32Array, shape: Float32Array, detail: Float32Array}|null} data
 *   grid values, or the weather map and noise volumes read back from the GPU
 * @param {{primarySteps:number, lightSteps:number}} steps
 */
export function opticalModel(config, data, steps) {
  const m = config.medium, dens = m.density, sunDir = config.sun.directionToSun;
  const base = { betaS: m.betaS, betaT: greyExtinction(m), sunDir, E: config.sun.irradiance, phase: m.phase,
    primarySteps: steps.primarySteps, lightSteps: steps.lightSteps,
    thick: config.march ? { split: ['split', 'splitAtSample', 'splitEnds'].includes(config.march.thickSteps), atCentre: config.march.thickSteps === 'split', sunAtEnds: config.march.thickSteps === 'splitEnds', maxStepOpticalDepth: config.march.maxStepOpticalDepth, maxSubsteps: config.march.maxSubsteps } : THICK_DEFAULTS,
    octaves: scatteringOctaves(config.lighting), powder: powderWeight(config.lighting),
    kappa: escapeKappa(config.lighting), columnSteps: config.lighting?.columnSteps ?? 3 };
  if (dens.kind === 'weather') {
    const cap = config.march?.maxLightDistance ?? 20000, bands = marchedBands(dens, config.march ?? {});
    const cam = config.camera?.position ?? [0, 0, 0];
    return { ...base, rho: weatherDensitySampler(dens, data),
      segments: (o, d, a, b) => shellSegments(dens.shell, bands, o, d, a, b),
      sunExit: (x) => sunExitDistance(dens.shell, bands, x, sunDir, cap),
      skyColumn: (x) => columnStretchesWeather(dens.shell, dens.bands, x),
      sky: skyModel(config, skyColumnWeather(dens.shell, dens.bands, cam).up) };
  }
  const bmin = dens.boundsMin, bmax = dens.boundsMax;
  return { ...base, rho: densitySampler(dens, data),
    // Grids and boxes: the sky term's up is +z, its column the box's.
    skyColumn: (x) => ({ up: [0, 0, 1], upward: [[0, Math.max(bmax[2] - x[2], 0)]], downward: [[0, Math.max(x[2] - bmin[2], 0)]] }),
    sky: skyModel(config, [0, 0, 1]),
    segments: (o, d, a, b) => {
      const [t0, t1] = rayBox(o, d, bmin, bmax), s = Math.max(t0, a), e = Math.min(t1, b);
      return e > s ? [[s, e]] : [];
    },
    sunExit: (x) => Math.max(rayBox(x, sunDir, bmin, bmax)[1], 0) };
}

/**
 * Render rows [rowStart, rowEnd) of the image. Each pixel averages subpixel² stratified rays.
 * opts.opaqueViewDepth(px, py), optional: view-space depth (m, along the camera forward axis) of the
 * opaque scene at the pixel centre, or Infinity; rays stop there.
 * opts.firstSampleOffset(px, py), optional: first-sample offset ξ ∈ [0, 1) of the pixel (default ½, midpoints).
 * opts.thick, optional: fields over the model's split-step settings (e.g. { blockedNeighbours: 'zero' }, a wrong variant; validation/gates/lesson-03.js).
 * opts.mapModel(model), optional: the optical model to march instead (e.g. one whose ρ counts the samples; validation/gates/lesson-05.js).
 * opts.firstSampleOffsets / opts.lightSampleOffsets, optional: ξ and ξ☉ per pixel (row-major arrays, so they
 *   cross to worker threads), e.g. the GPU's blue-noise offsets of one frame (validation/gates/light-jitter.js).
 * @returns {{ width, height, rowStart, rowEnd, radiance: Float64Array, transmittance: Float64Array, fetches: Float64Array }}
 *   radiance is rgb per pixel, row-major from the top-left, only the requested rows.
 */
export function renderReference(config, data, opts) {
  const { primarySteps, lightSteps, subpixel } = opts;
  const cam = config.camera;
  const W = cam.width, H = cam.height;
  const rowStart = opts.rowStart ?? 0, rowEnd = opts.rowEnd ?? H;
  const basis = cameraBasis(cam);
  const base = opticalModel(config, data, { primarySteps, lightSteps });
  const thickModel = opts.thick ? { ...base, thick: { ...base.thick, ...opts.thick } } : base;
  const model = opts.mapModel ? opts.mapModel(thickModel) : thickModel;
  const offsets = stratifiedOffsets(subpixel);
  const n = (rowEnd - rowStart) * W;
  const radiance = new Float64Array(n * 3), transmittance = new Float64Array(n), fetches = new Float64Array(n);
  for (let py = rowStart; py < rowEnd; py++) for (let px = 0; px < W; px++) {
    const k = (py - rowStart) * W + px;
    let T = 0, F = 0; const L = [0, 0, 0];
    // Opaque host depth is one view depth per pixel (as a depth buffer stores it), shared by its sub-pixel rays.
    const depth = opts.opaqueViewDepth ? opts.opaqueViewDepth(px, py) : Infinity;
    for (const [ox, oy] of offsets) {
      const d = rayDirection(basis, px + ox, py + oy, W, H);
      const cosF = d[0] * basis.forward[0] + d[1] * basis.forward[1] + d[2] * basis.forward[2];
      const xi = opts.firstSampleOffsets ? opts.firstSampleOffsets[py * W + px] : opts.firstSampleOffset ? opts.firstSampleOffset(px, py) : 0.5;
      const r = integrateRay(model, basis.origin, d, cam.near / cosF, Math.min(cam.far, depth) / cosF, xi, opts.lightSampleOffsets ? opts.lightSampleOffsets[py * W + px] : 0.5);
      L[0] += r.L[0]; L[1] += r.L[1]; L[2] += r.L[2]; T += r.T; F += r.fetches;
    }
    const inv = 1 / offsets.length;
    radiance[3 * k] = L[0] * inv; radiance[3 * k + 1] = L[1] * inv; radiance[3 * k + 2] = L[2] * inv;
    transmittance[k] = T * inv; fetches[k] = F;
  }
  return { width: W, height: H, rowStart, rowEnd, radiance, transmittance, fetches };
}
