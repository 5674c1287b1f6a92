// Lesson 10 viewer: the tier selector over the bench-like sky (the panel's "tier" list: reference,
// ultra, high, default, reduced — each with its shipped march, temporal route and shadow), and the
// technique switch between the tier's shadow product and its few marched sun steps, and the light
// samples (`march.lightOffset`): the tier's own, or pinned at midpoints or jittered for any tier; and
// the column samples per band (`lighting.columnSteps`): the tier's own, or a count for any tier; and
// the history filter (`temporal.historyFilter`, "What the history loses by being carried"): the tier's
// own (Keys' cubic for every tier since 2026-12-24), or one filter for every tier.
// And the scene: the sky, or one cumulus (a 32³ grid, 1.6 km across) for `temporal.route: "auto"`
// ("Choosing the route from the projected bound"): seen from afar it covers a few per cent of the image and runs the
// full route; scroll to dolly toward it and past 20 % (at the default tier: the 16 % limit × the 1.25 hysteresis) it swaps
// to the sparse route, back out below 12.8 % to full (the stats line shows the route and its evidence, sky.lastDecision).
// The probe: going from ultra to reduced cuts the density fetches per pixel. The viewer's own checks:
// the auto route follows a dolly toward the cumulus, swapping routes without a rebuild.
import { createViewer, UNSET } from '../../examples/viewer/viewer.js';

/** The cumulus's box (m, Y-up): 1.6 km on a side, its base at 1000 m, 7 km from the lesson's eye at (0, 500, 0), with the lesson's sun (azimuth 40°) behind that eye: its lit face toward it. */
export const CUMULUS = { centre: [-4500, 1800, -5400], half: 800 };

/**
 * A cumulus-like density on an n³ grid (i along x, j up, k along z): four Gaussian lobes, a dense core
 * where their largest exceeds 0.35 (ρ ramps 0 → 1 over the next 0.3), a flat base at 15 % of the box.
 */
export function cumulusDensity(n = 32) {
  const lobes = [[0.5, 0.4, 0.5, 0.2], [0.32, 0.5, 0.42, 0.14], [0.68, 0.52, 0.58, 0.14], [0.48, 0.66, 0.5, 0.13]];
  const data = new Float32Array(n * n * n);
  for (let k = 0; k < n; k++) for (let j = 0; j < n; j++) for (let i = 0; i < n; i++) {
    const u = [(i + 0.5) / n, (j + 0.5) / n, (k + 0.5) / n];
    let g = 0;
    for (const [x, y, z, s] of lobes) g = Math.max(g, Math.exp(-((u[0] - x) ** 2 + (u[1] - y) ** 2 + (u[2] - z) ** 2) / (2 * s * s)));
    data[i + n * (j + n * k)] = u[1] < 0.15 ? 0 : Math.min(1, Math.max(0, (g - 0.35) / 0.3));
  }
  const { centre: c, half: h } = CUMULUS;
  return { kind: 'grid', dims: [n, n, n], boundsMin: c.map((x) => x - h), boundsMax: c.map((x) => x + h), data };
}

/** The panel's scenes: the lesson's sky (the node's default weather layers), or the one cumulus. */
export const SCENES = { 'the sky (weather layers)': 'sky', 'one cumulus (a 32³ grid, 1.6 km)': 'cumulus' };

/** Show a scene: the cumulus replaces the density (the controls turn to it); the sky brings the weather back (and the lesson's view). */
export function showScene(v, choice) {
  if (!(choice in SCENES)) throw new Error(`scene: must be one of ${Object.keys(SCENES).join(', ')}, got ${choice}`);
  const current = v.params.medium.density, clear = Object.fromEntries(Object.keys(current).map((k) => [k, UNSET]));
  if (SCENES[choice] === 'cumulus') {
    if (current.kind === 'grid') return true;
    v.weatherDensity = current;
    if (!v.update({ medium: { density: { ...clear, ...cumulusDensity() } } })) return false;
    v.controls.target.fromArray(CUMULUS.centre); v.controls.update();
    return true;
  }
  if (current.kind === 'weather') return true;
  // The weather as it was, under the wind the panel shows now.
  if (!v.update({ medium: { density: { ...clear, ...v.weatherDensity, ...v.windPatch().medium.density } } })) return false;
  v.controls.reset();
  return true;
}

/** Put the eye `distance` m from the cumulus's centre, on the line from the centre to the lesson's eye. */
function eyeAtCumulus(v, distance) {
  const c = CUMULUS.centre, away = [0 - c[0], 500 - c[1], 0 - c[2]], n = Math.hypot(...away);
  v.camera.position.fromArray(c.map((x, i) => x + (away[i] / n) * distance));
  v.controls.target.fromArray(c); v.controls.update();
}

/**
 * The viewer's own checks: at the default tier (route "auto") the cumulus seen from 7 km runs the full
 * route, from 2.5 km the sparse route; the dolly between them swaps the routes (info.routeSwitches)
 * without building anything (info.builds); the high tier, whose route is explicit (sparse), keeps it from
 * 7 km and logs no decision. The scene, tier and view are then put back.
 */
export async function routeChecks(v) {
  const quality = v.params.quality, scene = v.params.medium.density.kind === 'grid' ? 'cumulus' : 'sky';
  const eye = v.camera.position.toArray(), target = v.controls.target.toArray();
  const name = (s) => Object.keys(SCENES).find((k) => SCENES[k] === s);
  v.update({ quality: 'default' });
  showScene(v, name('cumulus'));
  const read = async (distance) => {
    eyeAtCumulus(v, distance); await v.waitFrames(3);
    const d = v.sky.lastDecision.temporalRoute;
    return { route: v.sky.params.temporal.route, fraction: d?.evidence.projectedBoundFraction ?? NaN, builds: v.sky.info.builds, switches: v.sky.info.routeSwitches };
  };
  const far = await read(7000), near = await read(2500);
  // An explicit route is the app's: the high tier's sparse route is kept from afar, with no decision logged.
  v.update({ quality: 'high' });
  const kept = await read(7000), keptDecision = v.sky.lastDecision.temporalRoute;
  showScene(v, name(scene)); v.update({ quality });
  v.camera.position.fromArray(eye); v.controls.target.fromArray(target); v.controls.update();
  const pct = (x) => `${(x * 100).toFixed(1)} %`;
  return [
    { id: 'far-cumulus-runs-full-route', metric: `default tier, cumulus from 7 km: projected bound ${pct(far.fraction)} of the image; route ${far.route} (must be full, the bound below the 16 % limit)`, value: far.fraction, threshold: 0.16, pass: far.route === 'full' && far.fraction < 0.16 },
    { id: 'near-cumulus-runs-sparse-route', metric: `the same from 2.5 km: projected bound ${pct(near.fraction)}; route ${near.route} (must be sparse, the bound above the limit)`, value: near.fraction, threshold: 0.16, pass: near.route === 'sparse' && near.fraction >= 0.16 },
    { id: 'explicit-route-is-kept', metric: `high tier (route sparse, not auto), cumulus from 7 km: route ${kept.route}, decision ${keptDecision ? 'logged' : 'none'} (must be sparse, none)`, value: kept.route === 'sparse' ? 0 : 1, threshold: 0, pass: kept.route === 'sparse' && !keptDecision },
    { id: 'dolly-swaps-without-rebuild', metric: `builds during the dolly 7 → 2.5 km (route switches ${near.switches - far.switches}; a rebuild would count 1)`, value: near.builds - far.builds, threshold: 0, pass: near.builds === far.builds && near.switches > far.switches },
  ];
}

// On: no shadow params, so each tier keeps its own shadow (ultra/high: three cascades); off: marched sun steps.
export const sunRoute = (product) => ({ shadow: product ? UNSET : { mode: 'march' } });

/** The panel's light-sample choices: the tier's own (ultra, high jittered; default, reduced at midpoints), or pinned for every tier. */
export const LIGHT_SAMPLES = { "the tier's own": UNSET, 'midpoints (fixed)': 'fixed', 'jittered (blueNoise)': 'blueNoise' };
export const lightSamples = (choice) => {
  if (!(choice in LIGHT_SAMPLES)) throw new Error(`light samples: must be one of ${Object.keys(LIGHT_SAMPLES).join(', ')}, got ${choice}`);
  return { march: { lightOffset: LIGHT_SAMPLES[choice] } };
};

/** The panel's column-sample choices (lesson 10, "The thick view"): the tier's own (ultra 6, high 4, default 3, reduced 2), or a count for every tier. */
export const COLUMN_SAMPLES = { "the tier's own": UNSET, '2': 2, '3': 3, '4': 4, '6': 6, "16 (the reference's)": 16 };
export const columnSamples = (choice) => {
  if (!(choice in COLUMN_SAMPLES)) throw new Error(`column samples: must be one of ${Object.keys(COLUMN_SAMPLES).join(', ')}, got ${choice}`);
  return { lighting: { columnSteps: COLUMN_SAMPLES[choice] } };
};

/** The panel's history-filter choices: the tier's own, or pinned for every tier (the full route of `reference` keeps no history). */
export const HISTORY_FILTERS = { "the tier's own": UNSET, 'Catmull–Rom (4×4)': 'catmullRom', "Keys' cubic (6×6)": 'keys6', 'Lanczos-3 (6×6)': 'lanczos3',
  'cardinal spline (6×6)': 'cardinal6', 'cardinal spline (8×8)': 'cardinal8' };
export const historyFilter = (choice) => {
  if (!(choice in HISTORY_FILTERS)) throw new Error(`history filter: must be one of ${Object.keys(HISTORY_FILTERS).join(', ')}, got ${choice}`);
  return { temporal: { historyFilter: HISTORY_FILTERS[choice] } };
};

export default async (container) => createViewer(container, {
  title: '10 — Error-bounded tiers',
  params: { quality: 'default' },
  view: { position: [0, 500, 0], target: [848, 1030, 0] },
  sun: { elevation: 25, azimuth: 40 },
  technique: { label: 'sun through the shadow product (off: marched steps)', patch: sunRoute, on: true },
  controls: (gui, v) => {
    gui.add({ light: "the tier's own" }, 'light', Object.keys(LIGHT_SAMPLES)).name('light samples').onChange((k) => v.update(lightSamples(k)));
    gui.add({ column: "the tier's own" }, 'column', Object.keys(COLUMN_SAMPLES)).name('column samples per band').onChange((k) => v.update(columnSamples(k)));
    gui.add({ filter: "the tier's own" }, 'filter', Object.keys(HISTORY_FILTERS)).name('history filter').onChange((k) => v.update(historyFilter(k)));
    gui.add({ scene: Object.keys(SCENES)[0] }, 'scene', Object.keys(SCENES)).name('scene (scroll toward the cumulus: the route follows)').onChange((k) => showScene(v, k));
  },
  checks: routeChecks,
  probe: { label: 'tier (0 ultra, 1 reduced)', low: 0, high: 1, expect: 'fetches-down', apply: (v, on) => v.update({ quality: on === 1 ? 'reduced' : 'ultra' }) },
});
