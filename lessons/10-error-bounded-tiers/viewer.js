// Lesson 10 viewer: the tier selector over the bench-like sky (the panel's "tier" list: reference,
// ultra, high, default, reduced — each with its shipped march, temporal route and shadow), and the
// technique switch between the tier's shadow product and its few marched sun steps. The probe: going
// from ultra to reduced cuts the density fetches per pixel.
import { createViewer, UNSET } from '../../examples/viewer/viewer.js';

// On: no shadow params, so each tier keeps its own shadow (ultra/high: three cascades); off: marched sun steps.
export const sunRoute = (product) => ({ shadow: product ? UNSET : { mode: 'march' } });

export default async (container) => createViewer(container, {
  title: '10 — Error-bounded tiers',
  params: { quality: 'default' },
  view: { position: [0, 500, 0], target: [848, 1030, 0] },
  sun: { elevation: 25, azimuth: 40 },
  technique: { label: 'sun through the shadow product (off: marched steps)', patch: sunRoute, on: true },
  probe: { label: 'tier (0 ultra, 1 reduced)', low: 0, high: 1, expect: 'fetches-down', apply: (v, on) => v.update({ quality: on === 1 ? 'reduced' : 'ultra' }) },
});
