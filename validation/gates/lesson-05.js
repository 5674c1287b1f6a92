// Lesson 05 gates: conservative macrocells + DDA never change the picture, never skip an occupied
// sample, cut density fetches, and are selected only where a paired A/B says they pay.
import { loadConfigFile } from '../fixtures.js';
import { gate, meanCounter, sig } from './common.js';
import { splitRadianceT, relativeRmse, maxAbsError, percentile } from '../metrics.js';
import { validateCloudConfig } from '../../examples/webgpu-weather-volume-clouds/config/index.js';
import { buildMacrocellsCPU, cellOf } from '../../examples/webgpu-weather-volume-clouds/majorant/macrocellLayout.js';
import { chooseEmptySpaceSkipping, occupiedCellFraction, MACROCELL_OCCUPANCY_LIMIT } from '../../examples/webgpu-weather-volume-clouds/majorant/selection.js';
import { weatherDensitySampler } from '../reference/weather.js';
import { renderReference } from '../reference/integrator.js';
import { mulberry32 } from '../../examples/webgpu-weather-volume-clouds/noise/blueNoise.js';

export const LESSON = '05-macrocells';

/** Interleaved frame pairs of the A/B timing, and the sign-test count at which a pick is wrong (P(X ≥ 15 | n = 21, ½) = 0.039). */
export const PAIRS = 21, SIGN_LIMIT = 15;
const COVERAGES = [10, 30, 60, 90];

const withSkipping = (config, mode) => {
  const c = structuredClone(config); c.march.emptySpaceSkipping = mode;
  const r = validateCloudConfig(c);
  if (!r.ok) throw new Error(r.errors.map((e) => e.message).join('; '));
  return r.normalized;
};

export async function runGates({ lab, log }) {
  const gates = [], rows = [], abRows = [], images = [];
  for (const cov of COVERAGES) {
    log(`  weather-coverage-${cov}`);
    const fx = loadConfigFile(`validation/fixtures/weather-coverage-${cov}.json`);
    const plain = withSkipping(fx.config, 'altitudeIntervals'), macro = withSkipping(fx.config, 'macrocells');
    const a = await lab.render(plain, fx.weatherMap, { readNoise: true });
    const b = await lab.render(macro, fx.weatherMap, { debugSkipped: true });
    const A = splitRadianceT(a.radiance), B = splitRadianceT(b.radiance);
    const dL = relativeRmse(B.L, A.L), dT = maxAbsError(B.T, A.T);
    const occSkipped = b.occupiedSkipped.reduce((s, v) => s + v, 0);
    const ratio = meanCounter(a.counters) / meanCounter(b.counters);
    // The GPU grid equals the CPU construction, and it bounds the density at random points (CPU oracle on the read-back noise).
    const cpu = buildMacrocellsCPU(macro.medium.density, macro.march, fx.weatherMap, b.macrocellWindow);
    const gridErr = maxAbsError(b.macrocells, cpu.majorants);
    const rho = weatherDensitySampler(macro.medium.density, { weatherMap: fx.weatherMap, shape: a.shape, detail: a.detail });
    const rnd = mulberry32(cov), [lo, hi] = cpu.layout.altitude, ext = macro.medium.density.weatherMap.extent;
    let violations = 0;
    for (let k = 0; k < 20000; k++) {
      const p = [rnd() * ext[0] * 2 - ext[0], rnd() * ext[1] * 2 - ext[1], lo + rnd() * (hi - lo)];
      const [i, j, l] = cellOf(cpu.layout, p), [cx, cy] = cpu.layout.cells;
      if (rho(p) > cpu.majorants[i + cx * (j + cy * l)] + 1e-6) violations++;
    }
    gates.push(gate(`coverage-${cov}-picture-unchanged-L`, 'relative RMSE of L, macrocells vs altitudeIntervals', dL, 1e-4, dL <= 1e-4));
    gates.push(gate(`coverage-${cov}-picture-unchanged-T`, 'max |ΔT|, macrocells vs altitudeIntervals', dT, 1e-4, dT <= 1e-4));
    gates.push(gate(`coverage-${cov}-no-occupied-sample-skipped`, 'skipped lattice samples with ρ > 0 (debug counter)', occSkipped, 0, occSkipped === 0));
    gates.push(gate(`coverage-${cov}-grid-gpu-equals-cpu`, 'max |bound_GPU − bound_CPU|', gridErr, 1e-5, gridErr <= 1e-5));
    gates.push(gate(`coverage-${cov}-bound-is-conservative`, 'random points with ρ above their cell bound (of 20000)', violations, 0, violations === 0));
    // What the grid can remove: the interval route's lattice samples that lie in empty cells (CPU, the same
    // lattice marched with ρ replaced by a count), against the fetches it removed (GPU counters). Work
    // inside occupied cells (split steps, sun marches) is the same on both routes, so this share does not
    // move when that work changes; the fetch ratio does (3× before thick steps were split, 2.51× before
    // the sun was marched per substep).
    // The CPU lattice is the GPU's only where neither route stretches, jitters or ends its rays early.
    if (plain.march.adaptive || plain.march.earlyExit || plain.march.offset !== 'fixed') throw new Error(`weather-coverage-${cov}: the empty-work count needs march.adaptive false, earlyExit false and offset "fixed"`);
    let lattice = 0, inEmpty = 0;
    const [cx, cy] = cpu.layout.cells;
    renderReference(plain, { weatherMap: fx.weatherMap, shape: a.shape, detail: a.detail }, { primarySteps: plain.march.primarySteps, lightSteps: plain.march.lightSteps, subpixel: plain.march.subpixel,
      mapModel: (m) => ({ ...m, rho: (p) => { const [i, j, l] = cellOf(cpu.layout, p); lattice++; if (!(cpu.majorants[i + cx * (j + cy * l)] > 0)) inEmpty++; return 0; } }) });
    const px = plain.camera.width * plain.camera.height, saved = meanCounter(a.counters) - meanCounter(b.counters), removable = inEmpty / px;
    if (cov === 30) gates.push(gate('coverage-30-empty-work-removed', `density fetches removed by the grid ÷ the interval route's lattice samples in empty cells (${sig(saved)} of ${sig(removable)} per pixel; must be in [0.99, 1.01]: more would mean the two lattices differ)`, saved / removable, 0.99, saved / removable >= 0.99 && saved / removable <= 1.01));
    const occ = occupiedCellFraction(cpu.majorants);
    rows.push([`${cov} %`, sig(occ), Math.round(meanCounter(a.counters)), Math.round(meanCounter(b.counters)), sig(ratio), sig(inEmpty / lattice), sig(saved / removable), Math.round(meanCounter(b.probes)), sig(dL)]);
    // Paired A/B timing: the two routes dispatched round-robin in one run.
    const [tA, tB] = await lab.timePaired([plain, macro], fx.weatherMap, PAIRS);
    const p50 = { altitudeIntervals: percentile(tA, 50), macrocells: percentile(tB, 50) };
    const faster = p50.macrocells < p50.altitudeIntervals ? 'macrocells' : 'altitudeIntervals';
    const chosen = chooseEmptySpaceSkipping({ occupiedCellFraction: occ });
    // A pick is wrong when its own paired frames say so: a sign test over the interleaved pairs. If the
    // two routes cost the same, the picked one is slower in ≥ SIGN_LIMIT of PAIRS pairs with
    // probability < 4 %; no margin on the size of the difference. Near the crossover the routes tie
    // and the test cannot call either pick wrong; away from it the slower route loses nearly every pair.
    const mine = chosen === 'macrocells' ? tB : tA, other = chosen === 'macrocells' ? tA : tB;
    const slowerPairs = mine.filter((v, k) => v > other[k]).length;
    abRows.push([`${cov} %`, sig(occ), sig(percentile(tA, 50)), sig(percentile(tA, 95)), sig(percentile(tB, 50)), sig(percentile(tB, 95)), faster, chosen, `${slowerPairs}/${PAIRS}`]);
    gates.push(gate(`coverage-${cov}-selection-follows-measurement`, `paired frames (of ${PAIRS}) in which the picked route (${chosen}) is slower; wrong at ≥ ${SIGN_LIMIT} (sign test, p < 0.04 if they tied)`, slowerPairs, SIGN_LIMIT, slowerPairs < SIGN_LIMIT));
    if (cov === 30) images.push({ name: `${LESSON}-coverage-30.png`, rgba: b.preview, width: b.width, height: b.height, scale: 6, caption: 'weather-coverage-30 with macrocells (identical to the altitude-interval march)' });
  }
  // Under a jittered offset a step's split is decided at its centre (lesson 04, "Which steps split"), so
  // a step whose sample lies in an empty cell but whose centre is dense would add light the grid skips.
  // Density rises from 0 at an empty cell's faces, so it does not happen here even at 8 steps (the
  // longest steps, most of them thick): one jittered frame, both routes, the same picture.
  log('  weather-coverage-30, jittered offset, 8 steps (splits decided at the steps\' centres)');
  {
    const fx = loadConfigFile('validation/fixtures/weather-coverage-30.json');
    const jit = (mode) => { const c = withSkipping(fx.config, mode); c.march = { ...c.march, offset: 'blueNoise', primarySteps: 8 }; const r = validateCloudConfig(c); if (!r.ok) throw new Error(r.errors.map((e) => e.message).join('; ')); return r.normalized; };
    const a = await lab.render(jit('altitudeIntervals'), fx.weatherMap, { frames: [3] });
    const b = await lab.render(jit('macrocells'), fx.weatherMap, { frames: [3] });
    const A = splitRadianceT(a.frames[0]), B = splitRadianceT(b.frames[0]);
    const dL = relativeRmse(B.L, A.L), dT = maxAbsError(B.T, A.T);
    gates.push(gate('coverage-30-jittered-picture-unchanged-L', 'relative RMSE of L, macrocells vs altitudeIntervals, one jittered frame at 8 steps', dL, 1e-4, dL <= 1e-4));
    gates.push(gate('coverage-30-jittered-picture-unchanged-T', 'max |ΔT|, the same', dT, 1e-4, dT <= 1e-4));
  }
  const tables = [
    { title: 'Macrocells against altitude intervals, by coverage (weather-coverage-* fixtures; high tier: 128 steps, 6 light steps, 1 sub-pixel ray)',
      columns: ['coverage', 'occupied cells', 'fetches / px (intervals)', 'fetches / px (macrocells)', 'reduction', 'share of lattice samples in empty cells', 'of those, removed', 'cell probes / px', 'rel. RMSE of L between them'], rows },
    { title: `Paired A/B march timings (${PAIRS} frames round-robin, SwiftShader relative work) and the selection rule (limit ${MACROCELL_OCCUPANCY_LIMIT}, the crossover of the recorded run)`,
      columns: ['coverage', 'occupied cells', 'intervals p50 ms', 'intervals p95 ms', 'macrocells p50 ms', 'macrocells p95 ms', 'measured faster', 'rule chooses', 'pairs the pick lost'], rows: abRows },
  ];
  return { gates, tables, images, bundles: [] };
}
