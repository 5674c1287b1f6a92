// Lesson 11 gates: the environment/lighting boundary. GPU readbacks of the clouds() node standalone
// and bound to a CloudBoundaryScheduler (validation/gpu/boundary.js), and the boundary's CPU books.
import { loadConfigFile } from '../fixtures.js';
import { gate, sig } from './common.js';
import { relativeRmse, splitRadianceT } from '../metrics.js';
import { validateCloudConfig } from '../../examples/webgpu-weather-volume-clouds/config/index.js';
import { physicsContext } from '../../examples/webgpu-weather-volume-clouds/boundary/context.js';
import { physicsInstant } from '../../examples/webgpu-weather-volume-clouds/boundary/time.js';
import { environmentForcingSnapshot } from '../../examples/webgpu-weather-volume-clouds/boundary/forcing.js';
import { lightingTransportSnapshot } from '../../examples/webgpu-weather-volume-clouds/boundary/lighting.js';
import { CloudBoundaryScheduler } from '../../examples/webgpu-weather-volume-clouds/boundary/scheduler.js';

export const LESSON = '11-environment-boundary';

const maxAbs = (a, b) => { let m = 0; for (let i = 0; i < a.length; i++) m = Math.max(m, Math.abs(a[i] - b[i])); return m; };
const relL = (a, b) => relativeRmse(splitRadianceT(a).L, splitRadianceT(b).L);

export async function runGates({ lab, log }) {
  const gates = [], tables = [];
  const fx = loadConfigFile('validation/fixtures/weather-coverage-30.json');
  const raw = structuredClone(fx.config);
  raw.medium.density.advection = [12, 0, 4];
  // Macrocells on: a latched wind that differs from the params' must re-window the majorant grid, or
  // the grid bounds the wrong place and skips cloud (the bound vs equivalent-standalone gate shows it).
  raw.march = { ...raw.march, emptySpaceSkipping: 'macrocells' };
  const r = validateCloudConfig(raw);
  if (!r.ok) throw new Error(r.errors.map((e) => e.message).join('; '));
  const config = r.normalized, T = 400, transmittance = [0.8, 0.7, 0.55];

  log('  standalone vs bound (wind, clock, sun from snapshots)');
  const b = await lab.scenario('boundaryBinding', { config, data: fx.weatherMap, time: T, wind2: [-6, 0, 9], transmittance });
  const same = maxAbs(b.boundSame.img, b.standalone.img);
  gates.push(gate('bound-to-own-snapshots-equals-standalone', 'max |Δ| of (L, T), the node bound to a scheduler fed its own standalone snapshots vs standalone', same, 1e-6, same <= 1e-6));
  const eq = relL(b.boundVarying.img, b.standaloneEquivalent.img), wrong = relL(b.boundVarying.img, b.standaloneLastWind.img);
  gates.push(gate('varying-wind-integrates-displacement', `relative RMSE of L, bound with the wind changing at ${T / 2} s vs standalone at the constant wind D(t)/t = [${b.displacement.map((x) => sig(x / T)).join(', ')}] m/s`, eq, 1e-4, eq <= 1e-4));
  gates.push(gate('varying-wind-last-wind-variant-is-caught', 'relative RMSE of L, same bound frame vs advection·t with the last wind alone (the clock-times-wind variant; must exceed 0.01)', wrong, 0.01, wrong > 0.01));
  const once = relL(b.boundAttenuated.img, b.standaloneOnce.img), twice = relL(b.boundAttenuated.img, b.standaloneTwice.img);
  gates.push(gate('atmospheric-factor-applied-once', `relative RMSE of L, bound with an unapplied atmospheric factor T = [${transmittance}] vs standalone at E·T`, once, 1e-6, once <= 1e-6));
  gates.push(gate('double-attenuation-variant-is-caught', 'relative RMSE of L, same vs standalone at E·T² (applied twice; must exceed 0.05)', twice, 0.05, twice > 0.05));
  gates.push(gate('boundary-no-rebuilds', 'kernel builds of the bound nodes beyond the first', Math.max(b.boundSame.info.builds, b.boundVarying.info.builds, b.boundAttenuated.info.builds) - 1, 0,
    Math.max(b.boundSame.info.builds, b.boundVarying.info.builds, b.boundAttenuated.info.builds) === 1));
  gates.push(gate('boundary-no-gpu-errors', 'WebGPU validation errors', b.errors.length, 0, b.errors.length === 0, b.errors.join(' | ') || undefined));

  log('  temporal pass reads CameraViewPublication');
  const tcfg = validateCloudConfig({ ...raw, temporal: { route: 'sparse', scale: 2 } });
  if (!tcfg.ok) throw new Error(tcfg.errors.map((e) => e.message).join('; '));
  const v = await lab.scenario('boundaryCameraView', { config: tcfg.normalized, data: fx.weatherMap, frames: 12, yawDeg: 1.5 });
  const vSame = maxAbs(v.app, v.own), vFrozen = relL(v.frozen, v.own);
  gates.push(gate('camera-view-app-published-equals-own', 'max |Δ|, 12 yawing frames of the sparse ½ route: app-published CameraViewPublication vs the node\'s own', vSame, 1e-6, vSame <= 1e-6));
  gates.push(gate('camera-view-stale-refused', 'a CameraViewPublication reused for a second frame is refused with CloudBoundaryError at "cameraView" (1 = yes)', v.stale?.field === 'cameraView' && v.stale?.code === 'stale' ? 1 : 0, 1, v.stale?.field === 'cameraView' && v.stale?.code === 'stale'));
  gates.push(gate('camera-view-is-read', 'relative RMSE of L, a publication whose previous view is always the current (no motion) vs the true one (must exceed 0.002)', vFrozen, 0.002, vFrozen > 0.002));

  // The books of causal precipitation over a run (CPU): residual, emitted mass, steady rate.
  log('  causal precipitation books (CPU, 2 h at 10 s steps)');
  const ctx = physicsContext({ contextId: 'gate', version: 1, clockId: 'sim' }), at = (s) => physicsInstant('sim', s);
  const params = { medium: { ...structuredClone(fx.config.medium), density: { ...structuredClone(fx.config.medium.density), weatherMap: { ...fx.config.medium.density.weatherMap, file: undefined, data: fx.weatherMap } } } };
  delete params.medium.density.weatherMap.file;
  const s = new CloudBoundaryScheduler({ context: ctx, params, mode: 'causal', precipitation: { autoconversionThreshold: 0.02 } });
  const light = lightingTransportSnapshot({ context: ctx, snapshotId: 'sun', revision: 0, sampleInstant: at(0), directionToSun: [0, 0.6, 0.8], solarIrradiance: [3, 3, 3] });
  let residual = 0, through = 0, emitted = 0, t0 = performance.now(), steps = 0;
  const rows = [];
  for (let k = 0; k <= 720; k++) {
    s.coverageScale = k < 240 ? 1 : k < 480 ? 2 : 0.5;
    s.step({ instant: at(k * 10), forcing: environmentForcingSnapshot({ context: ctx, snapshotId: 'wind', revision: k, sampleInstant: at(k * 10), airVelocity: [12, 4, 0], altitudeRange: [0, 5000] }), lighting: light });
    steps++;
    const e = s.committed.emission;
    if (e) { residual += e.conservation.residual; through += e.conservation.boundaryFluxes.reduce((a, f) => a + f.amount, 0); emitted += e.totalMass; }
    if (k % 120 === 0 && e) rows.push([k * 10, s.coverageScale, sig(e.totalMass / 10), sig(e.phaseFractions.ice), sig(e.uncertainty.relative)]);
  }
  const msPerStep = (performance.now() - t0) / steps;
  gates.push(gate('precipitation-conservation-residual', `|Σ residual| ÷ mass moved over 720 steps (emitted ${sig(emitted)} kg)`, Math.abs(residual) / through, 1e-9, Math.abs(residual) / through <= 1e-9 && emitted > 0));
  tables.push({ title: 'Causal precipitation over the run (weather-coverage-30, a 600 m layer: W_crit lowered to 0.02 kg m⁻² so it drizzles; 16×16 columns; coverage scale 1 → 2 → 0.5, where 2 changes little because coverage clamps at 1)', columns: ['t (s)', 'coverage ×', 'emission (kg/s over the tile)', 'ice fraction', 'declared relative uncertainty'], rows });
  tables.push({ title: 'Cost of the boundary (CPU, this machine)', columns: ['what', 'value'], rows: [['scheduler step (latch, evolve 256 columns, derive, validate, commit)', `${msPerStep.toFixed(3)} ms`], ['GPU cost of binding', 'none: the same kernels and uniforms (gate bound-to-own-snapshots-equals-standalone: max |Δ| = ' + same + ')']] });
  return { gates, tables };
}
