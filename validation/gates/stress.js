// Issue 11 §4: the stress matrix on the GPU. Each case (validation/stress-cases.js) renders in
// reference quality against its closed form, and in the default tier twice: with its lighting
// approximations off against the closed form within the tier's budget, and as shipped (octaves, sky
// light) for range only. Every pixel of every render: finite, T ∈ [0, 1], L ≥ 0, and L at most the
// energy bound E·Σ_i b^i max p_i·(1 − T) (what the scattered light can be, given what was removed
// from the beam). Plus the clock at 1e6 s against the CPU oracle and the capability refusal.
// A real-time tier writes half floats, so its flux error is taken relative to at least the smallest
// normal half float per texel (6.1e-5): below that it may flush to 0; reference writes float32.
import { validateCloudConfig } from '../../examples/webgpu-weather-volume-clouds/config/index.js';
import { scatteringOctaves } from '../../examples/webgpu-weather-volume-clouds/medium/shell.js';
import { STRESS_CASES, stressConfig, stressClosedForm } from '../stress-cases.js';
import { loadConfigFile } from '../fixtures.js';
import { gate, compareWithReference, referenceGates, sig } from './common.js';
import { benchConfig, DT } from './temporal-common.js';

export const LESSON = 'stress';

const normalize = (raw) => {
  const r = validateCloudConfig(raw);
  if (!r.ok) throw new Error(r.errors.map((e) => e.message).join('; '));
  return r.normalized;
};
const peakHG = (g) => (1 + Math.abs(g)) / (4 * Math.PI * (1 - Math.abs(g)) ** 2);
const APPROXIMATIONS_OFF = { multipleScattering: { enabled: false }, skyLight: { enabled: false }, powder: { enabled: false } };
const BUDGET = { reference: 0.01, default: 0.04 };

/** Range and energy checks of one readback; returns the count of offending pixels and the worst bound ratio. */
function rangeCheck(radiance, config) {
  const E = Math.max(...config.sun.irradiance), g = config.medium.phase.g;
  const octaves = scatteringOctaves(config.lighting);
  const peak = octaves.reduce((s, [, b, c]) => s + b * peakHG(g * c), 0);
  let bad = 0, worst = 0;
  for (let i = 0; i < radiance.length / 4; i++) {
    const L = [radiance[4 * i], radiance[4 * i + 1], radiance[4 * i + 2]], T = radiance[4 * i + 3];
    const finite = L.every(Number.isFinite) && Number.isFinite(T);
    if (!finite || T < 0 || T > 1 || L.some((v) => v < 0)) { bad++; continue; }
    const bound = E * peak * (1 - T);
    const ratio = Math.max(...L) / Math.max(bound, 1e-30);
    if (Math.max(...L) > bound * (1 + 1e-3) + 1e-7) bad++;
    worst = Math.max(worst, Math.max(...L) > 1e-7 ? ratio : 0);
  }
  return { bad, worst };
}

/** The smallest normal half float: real-time tiers write rgba16float, where radiance below it may flush to 0. */
const HALF_MIN_NORMAL = 6.103515625e-5;

/**
 * |flux error| against the closed form, or the mean L where the closed form has no light. For a
 * real-time tier (half-float target) the error is relative to max(flux, texels × HALF_MIN_NORMAL).
 */
function closedFormError(radiance, cf, halfFloat) {
  let a = 0, b = 0, dT = 0;
  for (let i = 0; i < cf.T.length; i++) {
    for (let c = 0; c < 3; c++) { a += radiance[4 * i + c]; b += cf.L[3 * i + c]; }
    dT = Math.max(dT, Math.abs(radiance[4 * i + 3] - cf.T[i]));
  }
  const scale = halfFloat ? Math.max(b, cf.L.length * HALF_MIN_NORMAL) : b;
  return { err: b > 1e-20 ? Math.abs(a - b) / scale : a / cf.T.length, dT, dark: !(b > 1e-20) };
}

export async function runGates({ lab, log }) {
  const gates = [], rows = [];
  log(`  stress matrix (${STRESS_CASES.length} cases × reference, default without and with its approximations)`);
  for (const k of STRESS_CASES) {
    const row = [k.id];
    for (const [quality, lighting] of [['reference', null], ['default', APPROXIMATIONS_OFF], ['default', null]]) {
      const config = normalize(stressConfig({ ...k, quality, ...(lighting ? { lighting } : {}) }));
      const g = await lab.render(config, null);
      const tag = `stress-${k.id}-${quality}${quality === 'default' ? (lighting ? '-single' : '-shipped') : ''}`;
      const range = rangeCheck(g.radiance, config);
      gates.push(gate(`${tag}-range`, 'pixels non-finite, T ∉ [0,1], L < 0 or L above E·Σb^i max p_i·(1 − T)', range.bad + g.errors.length, 0, range.bad + g.errors.length === 0,
        g.errors.length ? g.errors.join(' | ') : `largest L / bound ${sig(range.worst)}`));
      if (lighting || quality === 'reference') {
        const c = closedFormError(g.radiance, stressClosedForm(config), quality !== 'reference'), budget = BUDGET[quality];
        const ok = c.dark ? c.err <= 1e-6 : c.err <= budget;
        gates.push(gate(`${tag}-closed-form`, c.dark ? 'mean L where the closed form is dark (≤ 1e-6)' : '|relative flux error| vs the closed form', c.err, c.dark ? 1e-6 : budget, ok && c.dT <= 2e-3,
          `max |ΔT| ${sig(c.dT)} (≤ 2e-3)`));
        row.push(c.dark ? 'dark' : sig(c.err));
      } else row.push(sig(range.worst));
    }
    rows.push(row);
  }

  // The checks can fail: the old midpoint source on ρ = 100, and the energy bound of a forward-scattering
  // render checked as if the sun were a quarter as bright.
  const dense = normalize(stressConfig({ ...STRESS_CASES.find((k) => k.id === 'rho-100'), march: { thickSteps: 'midpoint' } }));
  const gd = await lab.render(dense, null), cd = closedFormError(gd.radiance, stressClosedForm(dense), false);
  gates.push(gate('stress-rho-100-midpoint-is-caught', '|relative flux error| of the midpoint source at ρ = 100 (must exceed 0.01)', cd.err, 0.01, cd.err > 0.01));
  const bright = normalize(stressConfig({ id: 'bound', betaT: 0.001, camera: 'below', sunZ: 0.999, g: 0.9 }));   // forward scattering: L near its bound
  const gb = await lab.render(bright, null);
  const dim = rangeCheck(gb.radiance, { ...bright, sun: { ...bright.sun, irradiance: bright.sun.irradiance.map((v) => v / 4) } });
  gates.push(gate('stress-energy-bound-is-caught', 'pixels flagged when the bound assumes a sun 4× dimmer than rendered (must be > 0)', dim.bad, 0, dim.bad > 0));

  // The clock far from zero: 1e6 s of advection, GPU vs the CPU oracle (float64 phases on both sides).
  log('  time 1e6 s (weather-below, GPU vs CPU oracle)');
  const fx = loadConfigFile('validation/fixtures/weather-below.json');
  const late = structuredClone(fx.config); late.medium.density.time = 1e6;
  const cl = await compareWithReference(lab, fx, normalize(late), { primarySteps: late.march.primarySteps, lightSteps: late.march.lightSteps, subpixel: late.march.subpixel });
  gates.push(...referenceGates('stress-time-1e6', cl, { rmse: 0.01, bias: 0.005, label: 'CPU oracle' }));

  // The capability gate refuses three's WebGL2 fallback with a typed error.
  log('  capability refusal (forceWebGL, no adapter)');
  const cap = await lab.scenario('capabilityRefusal', {});
  gates.push(gate('capability-webgl-refused', 'WebGL2 backend refused with CloudCapabilityError("webgpu-backend") (1 = yes)', cap.thrown?.typed && cap.thrown.capability === 'webgpu-backend' && !cap.backendIsWebGPU ? 1 : 0, 1,
    !!(cap.thrown?.typed && cap.thrown.capability === 'webgpu-backend' && !cap.backendIsWebGPU), cap.thrown?.message?.slice(0, 120)));
  gates.push(gate('capability-no-adapter-refused', 'a renderer without a backend refused with CloudCapabilityError (1 = yes)', cap.noAdapter?.typed ? 1 : 0, 1, !!cap.noAdapter?.typed));

  // A lost device is a typed error; a new renderer and node render the same frame again.
  log('  device loss (a second renderer, device.destroy(), re-created)');
  const lossFx = loadConfigFile('validation/fixtures/weather-coverage-30.json');
  const loss = await lab.scenario('deviceLoss', { config: normalize(structuredClone(lossFx.config)), data: lossFx.weatherMap });
  const typed = !!(loss.thrown?.typed && loss.thrown.reason === 'destroyed');
  gates.push(gate('device-loss-typed-error', 'the frame after device loss throws CloudDeviceLostError (reason "destroyed") and onDeviceLost ran once (1 = yes)', typed && loss.lostEvents === 1 ? 1 : 0, 1, typed && loss.lostEvents === 1 && loss.finiteBefore, loss.thrown?.message?.slice(0, 140)));
  gates.push(gate('device-loss-recreated', 'max |Δ| of the frame from a re-created renderer and node vs the frame before the loss', loss.maxDiffRecreated, 1e-6, loss.finiteAfter && loss.maxDiffRecreated <= 1e-6));

  // Soak: 1000 frames of a moving camera through the node's temporal route, random camera cuts,
  // a tier switch every 100 frames, two NaN frames; history never poisoned, memory back where it was.
  log('  soak (1000 frames, random cuts, tier switches, NaN frames)');
  const soakConfig = benchConfig(48, 27, () => ({ quality: 'default', temporal: { route: 'sparse', scale: 4 } }));
  const soak = await lab.scenario('soak', { config: soakConfig, frames: 1000, readEvery: 50, switchEvery: 100, qualities: ['default', 'high', 'reduced', 'ultra'],
    cutProbability: 0.01, nanAt: [333, 777], dt: DT });
  const KEYS = ['textures', 'texturesSize', 'renderTargets', 'uniformBuffers', 'storageAttributes', 'geometries', 'attributes'];
  const drift = KEYS.filter((k) => soak.start[k] !== soak.end[k]).map((k) => `${k} ${soak.start[k]} → ${soak.end[k]}`);
  gates.push(gate('soak-1000-history-never-poisoned', `output texels non-finite, T ∉ [0,1] or L < 0 in ${soak.reads} reads over 1000 frames (${soak.cuts} cuts, ${soak.switches} tier switches, 2 NaN frames, ${soak.resets} resets)`, soak.bad, 0, soak.bad === 0 && soak.reads === 20));
  gates.push(gate('soak-1000-memory-stable', 'renderer.info.memory fields changed between frame 1 and frame 1000 (same tier at both ends)', drift.length, 0, drift.length === 0, drift.join('; ') || undefined));
  gates.push(gate('soak-1000-cuts-reset', 'history resets ≥ camera cuts + tier switches (each must reset)', soak.resets, soak.cuts + soak.switches, soak.resets >= soak.cuts + soak.switches));

  const tables = [{ title: 'Stress matrix (4×4 px per case, GPU): |relative flux error| vs the closed form (reference ≤ 1 %, default tier with its lighting approximations off ≤ 4 %; "dark": no light reaches the camera, L ≤ 1e-6), and for the shipped default tier the largest L over its energy bound',
    columns: ['case', 'reference', 'default (single scattering)', 'default as shipped: max L / bound'], rows }];
  return { gates, tables };
}
