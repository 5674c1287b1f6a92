// Lesson 08 viewer: the sparse route (one pixel of each 4×4 block marched per frame, full-resolution
// history reprojected along the cloud's own motion) against marching every pixel; the panel switches
// the route, the block size and reprojection (off = same-UV blending, the smearing variant). The
// history debug views (historyReason, historyAge) are in the cloud lab. The probe: the sparse route's
// density fetches per output pixel fall.
import { createViewer } from '../../examples/viewer/viewer.js';

const route = (on) => ({ temporal: on ? { route: 'sparse', scale: 4 } : { route: 'full' } });

export default async (container) => {
  const state = { route: 'sparse', scale: 4, reprojection: true };
  const temporal = () => ({ temporal: { route: state.route, scale: state.scale, reprojection: state.reprojection } });
  return createViewer(container, {
    title: '08 — Temporal reprojection',
    params: { quality: 'default' },
    view: { position: [0, 60, 0], target: [3000, 1800, -5000] },
    sun: { elevation: 25, azimuth: 140 },
    wind: { speed: 20, direction: 20 },
    technique: { label: 'sparse ¼ + reprojection', patch: route, on: true },
    controls(gui, v) {
      gui.add(state, 'route', ['full', 'reduced', 'sparse']).name('route').onChange(() => v.update(temporal()));
      gui.add(state, 'scale', [2, 4]).name('block (pixels)').onChange(() => v.update(temporal()));
      gui.add(state, 'reprojection').name('reproject (off: same-UV)').onChange(() => v.update(temporal()));
    },
    probe: { label: 'sparse route (0 full, 1 sparse ¼)', low: 0, high: 1, expect: 'fetches-down', apply: (v, on) => v.update(route(on === 1)) },
  });
};
