// Causal precipitation: a conservative column model (an approximation, declared; not microphysics).
// Each cell of a coarse grid over the weather tile holds a condensed-water path W (kg m⁻²). The
// rendered medium fixes what W the cloud can hold: liquid water content LWC = (2/3)ρw r_eff βt ρ
// (Stephens 1978, β_ext = 3 LWC / (2 ρw r_eff) for droplets ≫ λ), so W_cap = (2/3)ρw r_eff τ_column,
// τ_column = βt · densityScale · thickness · ∫profile · fill · coverage. W relaxes to W_cap
// (condensation in, evaporation out) and rains out above a threshold (Kessler-type autoconversion):
//   dW/dt = (W_cap − W)/τc − max(W − W_crit, 0)/τr
// integrated with explicit substeps whose every flux is booked, so the water-mass books close to
// rounding. The emission is the downward mass flux through the cloud base (kg m⁻² s⁻¹), split into
// liquid and ice by the part of the layer above the freezing level, with a terminal-velocity fall delay.
import { profileColumn } from '../config/presets.js';
import { CloudBoundaryError, require_ } from './errors.js';

const RHO_WATER = 1000;                       // kg m⁻³
const CHANNEL = { r: 0, g: 1, b: 2, a: 3 };

/** Causal-mode defaults, each with its reason. */
export const CAUSAL_DEFAULTS = Object.freeze({
  layer: 0, //                  the precipitating layer (its base is where the flux is published)
  cells: 16, //                 16×16 columns over the weather tile: a coarse, mobile-friendly product
  effectiveRadius: 10e-6, //    m, a typical warm-cloud droplet effective radius
  fill: 0.5, //                 fraction of the covered column the shape/detail noise leaves filled
  autoconversionThreshold: 0.1, // kg m⁻², W above which rain forms (~100 g m⁻², deep cumulus)
  rainTimescale: 900, //        s, autoconversion + collection (~15 min for a shower to develop)
  condensationTimescale: 600, // s, how fast the column follows a change of coverage
  freezingLevel: 3000, //       m: precipitation formed above it leaves as ice
  fallSpeed: Object.freeze({ liquid: 5, ice: 1 }), // m/s, terminal velocities of rain and snow
  relativeUncertainty: Object.freeze({ effectiveRadius: 0.3, fill: 0.3, timescales: 0.5 }),
});

/** Check causal-mode options (typed, naming the field). */
export function causalOptions(o = {}, layers) {
  const c = { ...CAUSAL_DEFAULTS, ...o, fallSpeed: { ...CAUSAL_DEFAULTS.fallSpeed, ...o.fallSpeed }, relativeUncertainty: { ...CAUSAL_DEFAULTS.relativeUncertainty, ...o.relativeUncertainty } };
  const pos = (k) => require_(Number.isFinite(c[k]) && c[k] > 0, `precipitation.${k}`, 'not-positive', `must be a finite number > 0, got ${c[k]}`);
  ['effectiveRadius', 'fill', 'autoconversionThreshold', 'rainTimescale', 'condensationTimescale'].forEach(pos);
  require_(Number.isInteger(c.cells) && c.cells >= 1 && c.cells <= 256, 'precipitation.cells', 'out-of-range', `must be an integer in 1…256, got ${c.cells}`);
  require_(Number.isInteger(c.layer) && c.layer >= 0 && c.layer < layers.length, 'precipitation.layer', 'out-of-range', `must index one of the ${layers.length} layers`);
  require_(Number.isFinite(c.freezingLevel), 'precipitation.freezingLevel', 'not-finite', 'must be finite metres');
  for (const k of ['liquid', 'ice']) require_(c.fallSpeed[k] > 0, `precipitation.fallSpeed.${k}`, 'not-positive', 'must be > 0 m/s');
  for (const [k, v] of Object.entries(c.relativeUncertainty)) require_(Number.isFinite(v) && v >= 0, `precipitation.relativeUncertainty.${k}`, 'not-finite', `must be a finite number ≥ 0, got ${v}`);
  return c;
}

/**
 * The water path the rendered medium holds, per cell (kg m⁻²), from the weather map's data.
 * @param {object} density normalized weather density (layers, weatherMap) @param {Float32Array} map rgba, x fastest
 * @param {number} betaT m⁻¹ at ρ = 1 @param {number} coverageScale @param {object} c causal options
 */
export function waterCapacity(density, map, betaT, coverageScale, c) {
  const L = density.layers[c.layer], [n] = density.weatherMap.size, N = c.cells, k = CHANNEL[L.channel] ?? 0;
  const perCoverage = (2 / 3) * RHO_WATER * c.effectiveRadius * betaT * L.densityScale * (L.top - L.base) * profileColumn(L) * c.fill;
  const cap = new Float64Array(N * N);
  for (let j = 0; j < n; j++) for (let i = 0; i < n; i++) {
    const w = Math.min(1, Math.max(0, map[4 * (i + n * j) + k]) * L.coverage * coverageScale);
    cap[Math.floor((i * N) / n) + N * Math.floor((j * N) / n)] += w;
  }
  const texelsPerCell = (n * n) / (N * N);
  return cap.map((s) => (s / texelsPerCell) * perCoverage);
}

/**
 * Evolve the columns over [t0, t1] without touching `W0` (the provisional state). Every flux is booked.
 * @returns {{ W: Float64Array, emitted: Float64Array, condensed: number, evaporated: number, substeps: number, h: number }} per cell kg m⁻² (emitted), totals kg m⁻²·cell
 */
// #region lesson-11-columns
export function evolveColumns(W0, cap, dt, c) {
  const tMin = Math.min(c.rainTimescale, c.condensationTimescale);
  const m = Math.max(1, Math.ceil(dt / (0.05 * tMin))), h = dt / m;
  const W = Float64Array.from(W0), emitted = new Float64Array(W.length);
  let condensed = 0, evaporated = 0;
  for (let s = 0; s < m; s++) {
    for (let i = 0; i < W.length; i++) {
      const src = ((cap[i] - W[i]) / c.condensationTimescale) * h, rain = (Math.max(W[i] - c.autoconversionThreshold, 0) / c.rainTimescale) * h;
      W[i] += src - rain;
      if (src >= 0) condensed += src; else evaporated -= src;
      emitted[i] += rain;
    }
  }
  return { W, emitted, condensed, evaporated, substeps: m, h };
}
// #endregion

/** The liquid/ice split: the part of the precipitating layer above the freezing level forms ice. */
export function iceFraction(L, freezingLevel) {
  return Math.min(1, Math.max(0, (L.top - freezingLevel) / (L.top - L.base)));
}

/**
 * The closing ConservationGroup of one interval: water mass (kg) over the tile, stored and boundary fluxes.
 * @param {number} cellArea m² @param {number} tolerance kg
 */
export function conservationGroup({ groupId, before, after, evolved, cellArea, tolerance }) {
  const sum = (a) => a.reduce((x, y) => x + y, 0);
  const stored = { before: sum(before) * cellArea, after: sum(after) * cellArea };
  const boundaryFluxes = [
    { kind: 'BoundaryFlux', fluxId: 'condensation', direction: 'in', quantity: 'water mass', unit: 'kg', amount: evolved.condensed * cellArea },
    { kind: 'BoundaryFlux', fluxId: 'evaporation', direction: 'out', quantity: 'water mass', unit: 'kg', amount: evolved.evaporated * cellArea },
    { kind: 'BoundaryFlux', fluxId: 'precipitation-emission', direction: 'out', quantity: 'water mass', unit: 'kg', amount: sum(evolved.emitted) * cellArea },
  ];
  const net = boundaryFluxes.reduce((a, f) => a + (f.direction === 'in' ? f.amount : -f.amount), 0);
  const residual = stored.after - stored.before - net;
  return { kind: 'ConservationGroup', groupId, quantity: 'water mass', unit: 'kg', stored, boundaryFluxes, residual, tolerance, closed: Math.abs(residual) <= tolerance };
}

/** Check the books of an emission: fluxes finite and ≥ 0, the group closed, the emitted flux equal to its channels. */
export function checkConservation(g, field = 'emission.conservation') {
  if (!g || g.kind !== 'ConservationGroup') throw new CloudBoundaryError(field, 'missing', 'must be a ConservationGroup');
  for (const [i, f] of g.boundaryFluxes.entries()) require_(Number.isFinite(f.amount) && f.amount >= 0, `${field}.boundaryFluxes[${i}].amount`, 'negative', `must be finite and ≥ 0 kg, got ${f.amount}`);
  require_(Math.abs(g.residual) <= g.tolerance, `${field}.residual`, 'not-closed', `|${g.residual.toExponential(3)}| kg exceeds the tolerance ${g.tolerance.toExponential(3)} kg`);
  return g;
}
