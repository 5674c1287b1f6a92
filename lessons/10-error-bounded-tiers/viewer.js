// Lesson 10 viewer: the tier selector over the bench-like sky (the panel's "tier" list: reference,
// ultra, high, default, reduced — each with its shipped march, temporal route and shadow), and the
// technique switch between the tier's shadow product and its few marched sun steps, and the light
// samples (`march.lightOffset`): the tier's own, or pinned at midpoints or jittered for any tier; and
// the column samples per band (`lighting.columnSteps`): the tier's own, or a count for any tier; and
// the history filter (`temporal.historyFilter`, "What the history loses by being carried"): the tier's
// own (ultra, high Keys' cubic; default, reduced Catmull–Rom), or one filter for every tier.
// The probe: going from ultra to reduced cuts the density fetches per pixel.
import { createViewer, UNSET } from '../../examples/viewer/viewer.js';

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
  },
  probe: { label: 'tier (0 ultra, 1 reduced)', low: 0, high: 1, expect: 'fetches-down', apply: (v, on) => v.update({ quality: on === 1 ? 'reduced' : 'ultra' }) },
});
