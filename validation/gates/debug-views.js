// Gates of the lab's debug views (debug/debugViews.js): each slice kernel, as the pipeline runs it
// after a frame, read back and compared with the CPU float64 oracle at the same points —
//   densitySlice  = ρ(x) of the weather density (read-back noise volumes, the GPU's filtering);
//   majorantSlice ≥ ρ everywhere (a debug view of a bound that is not a bound would mislead);
//   shadowProduct = e^{−τ} with τ integrated along the sun ray to the top of the layers.
// Each has a wrong variant that the same comparison must reject.
import { loadConfigFile } from '../fixtures.js';
import { gate, sig } from './common.js';
import { validateCloudConfig } from '../../examples/webgpu-weather-volume-clouds/config/index.js';
import { weatherDensitySampler, shellAxes } from '../reference/weather.js';

export const LESSON = 'debug-views';

const SIZE = 32;

export async function runGates({ lab, log }) {
  const gates = [], rows = [];
  const fx = loadConfigFile('validation/fixtures/weather-below.json');
  const raw = structuredClone(fx.config);
  raw.quality = 'high';
  raw.march = { ...raw.march, emptySpaceSkipping: 'macrocells' };
  raw.shadow = { mode: 'map' };
  raw.debug = { counters: true };
  const r = validateCloudConfig(raw);
  if (!r.ok) throw new Error(r.errors.map((e) => e.message).join('; '));
  const config = r.normalized, density = config.medium.density, ax = shellAxes(density.shell);
  const cam = config.camera.position, top = density.layers.at(-1).top;
  const betaT = config.medium.betaS[0] + config.medium.betaA[0], sun = config.sun.directionToSun;

  // A slice inside the layer (density, majorant) and one below it (the full column's shadow).
  const inside = (density.layers[0].base + density.layers[0].top) / 2, below = density.layers[0].base - 300, extent = 8000;
  log(`  slices at ${inside} m and ${below} m, ${extent} m square, ${SIZE}² texels (weather-below, macrocells, shadow product)`);
  const a = await lab.scenario('debugSlices', { config, data: fx.weatherMap, views: ['densitySlice', 'majorantSlice'], altitude: inside, extent, size: SIZE });
  const b = await lab.scenario('debugSlices', { config, data: fx.weatherMap, views: ['shadowProduct'], altitude: below, extent, size: SIZE });
  const rho = weatherDensitySampler(density, { weatherMap: fx.weatherMap, shape: a.shape, detail: a.detail });
  /** World point of slice texel (i, j) at altitude h: the slice is centred on the camera (debugViews.js). */
  const point = (i, j, h) => {
    const p = [0, 0, 0];
    p[ax.h[0]] = cam[ax.h[0]] + ((i + 0.5) / SIZE - 0.5) * extent;
    p[ax.h[1]] = cam[ax.h[1]] + ((j + 0.5) / SIZE - 0.5) * extent;
    p[ax.up] = h;
    return p;
  };

  // Density: the slice against ρ at the same points, and against ρ 150 m higher (the wrong variant).
  let worst = 0, worstWrong = 0, peak = 0, violations = 0, tight = 0;
  for (let j = 0; j < SIZE; j++) for (let i = 0; i < SIZE; i++) {
    const k = j * SIZE + i, g = a.slices.densitySlice[k], cpu = rho(point(i, j, inside)), up = rho(point(i, j, inside + 150));
    peak = Math.max(peak, cpu);
    worst = Math.max(worst, Math.abs(g - cpu)); worstWrong = Math.max(worstWrong, Math.abs(g - up));
    const m = a.slices.majorantSlice[k];
    if (m < cpu * (1 - 1e-5) - 1e-7) violations++;
    if (m > 0 && m < 1.5 * Math.max(cpu, 1e-3)) tight++;
  }
  const TOL = 1e-4;   // of the slice's peak density: float32 against float64 on the same read-back volumes (measured ~7e-7)
  gates.push(gate('density-slice-vs-cpu', `max |ρ_GPU − ρ_CPU| / max ρ over ${SIZE}² slice texels at ${inside} m`, worst / peak, TOL, peak > 0 && worst / peak <= TOL));
  gates.push(gate('density-slice-wrong-altitude-is-caught', `the same against ρ 150 m higher (must exceed ${TOL})`, worstWrong / peak, TOL, worstWrong / peak > TOL));
  gates.push(gate('majorant-slice-bounds-density', 'slice texels where the majorant view is below ρ_CPU (macrocell bound)', violations, 0, violations === 0));
  gates.push(gate('majorant-slice-is-not-trivial', 'slice texels where the bound is within 1.5× of ρ (a bound that is everywhere huge shows nothing)', tight, 1, tight >= 1));

  // Shadow product: e^{−τ} against the CPU integral toward the sun (texels inside a cascade).
  const transmittanceTo = (p, s) => {
    const len = (top - p[ax.up]) / s[ax.up], N = 256;
    let tau = 0;
    for (let q = 0; q < N; q++) { const t = ((q + 0.5) / N) * len; tau += rho([p[0] + s[0] * t, p[1] + s[1] * t, p[2] + s[2] * t]) * (len / N) * betaT; }
    return Math.exp(-tau);
  };
  const mirrored = [-sun[0], -sun[1], -sun[2]]; mirrored[ax.up] = sun[ax.up];   // the sun from the other side: a wrong variant
  let sum = 0, sumWrong = 0, n = 0, shaded = 0;
  for (let j = 0; j < SIZE; j++) for (let i = 0; i < SIZE; i++) {
    const g = b.slices.shadowProduct[j * SIZE + i];
    if (g < 0) continue;                                     // outside every cascade (shown magenta)
    const p = point(i, j, below), cpu = transmittanceTo(p, sun);
    sum += Math.abs(g - cpu); sumWrong += Math.abs(g - transmittanceTo(p, mirrored)); n++;
    if (cpu < 0.9) shaded++;
  }
  const STOL = 0.01;   // mean |ΔT|: lesson 06 bounds τ by 1 % at the texels; trilinear lookup between them adds (deterministic, ~6e-3)
  gates.push(gate('shadow-slice-vs-cpu', `mean |T_view − e^{−τ_CPU}| over ${n} slice texels inside a cascade (${shaded} with T < 0.9)`, n ? sum / n : 1, STOL, n > SIZE * SIZE / 4 && shaded > 10 && sum / n <= STOL));
  gates.push(gate('shadow-slice-mirrored-sun-is-caught', `the same against the sun mirrored about the up axis (must exceed ${STOL})`, n ? sumWrong / n : 0, STOL, n > 0 && sumWrong / n > STOL));
  rows.push(['densitySlice', `${inside} m`, sig(worst / peak), sig(worstWrong / peak)]);
  rows.push(['majorantSlice', `${inside} m`, `${violations} below ρ`, '—']);
  rows.push(['shadowProduct', `${below} m`, sig(n ? sum / n : 1), sig(n ? sumWrong / n : 0)]);
  const tables = [{ title: 'Debug views against the CPU oracle (weather-below, 32² slices, 8 km square)', columns: ['view', 'altitude', 'error', 'wrong variant'], rows }];
  return { gates, tables, images: [], bundles: [] };
}
