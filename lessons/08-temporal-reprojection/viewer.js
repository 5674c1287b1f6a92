// Lesson 08 viewer: the sparse route (one pixel of each 4×4 block marched per frame, full-resolution
// history reprojected along the cloud's own motion) against marching every pixel; the panel switches
// the route, the block size, reprojection (off = same-UV blending, the smearing variant), the history
// filter (Catmull–Rom, the default tier's; Keys' six-point cubic, ultra's and high's; Lanczos-3; the
// cardinal cubic spline over 6 or 8 taps) and the
// history debug views (historyReason, historyAge; re-made after every change, since a route change
// replaces the history). The probe: the sparse route's density fetches per output pixel fall.
import { debugView } from 'webgpu-volumetric-clouds';
import { createViewer } from '../../examples/viewer/viewer.js';

const route = (on) => ({ temporal: on ? { route: 'sparse', scale: 4 } : { route: 'full' } });

export default async (container) => {
  const state = { route: 'sparse', scale: 4, reprojection: true, historyFilter: 'catmullRom', view: 'none' };
  let view = null, composite = null;
  const showView = (v) => {
    view?.dispose(); view = null;
    composite ??= v.pipeline.outputNode;
    if (state.view !== 'none' && v.sky.history) view = debugView(v.sky, state.view);
    v.pipeline.outputNode = view ? view.node : composite;
    v.pipeline.needsUpdate = true;
  };
  const temporal = () => ({ temporal: { route: state.route, scale: state.scale, reprojection: state.reprojection, historyFilter: state.historyFilter } });
  return createViewer(container, {
    title: '08 — Temporal reprojection',
    params: { quality: 'default' },
    view: { position: [0, 60, 0], target: [3000, 1800, -5000] },
    sun: { elevation: 25, azimuth: 140 },
    wind: { speed: 20, direction: 20 },
    technique: { label: 'sparse ¼ + reprojection', patch: route, on: true },
    afterUpdate: (v) => { if (state.view !== 'none') showView(v); },
    controls(gui, v) {
      gui.add(state, 'route', ['full', 'reduced', 'sparse']).name('route').onChange(() => v.update(temporal()));
      gui.add(state, 'scale', [2, 4]).name('block (pixels)').onChange(() => v.update(temporal()));
      gui.add(state, 'reprojection').name('reproject (off: same-UV)').onChange(() => v.update(temporal()));
      gui.add(state, 'historyFilter', ['catmullRom', 'keys6', 'lanczos3', 'cardinal6', 'cardinal8']).name('history filter').onChange(() => v.update(temporal()));
      gui.add(state, 'view', ['none', 'historyReason', 'historyAge']).name('debug view').onChange(() => showView(v));
    },
    probe: { label: 'sparse route (0 full, 1 sparse ¼)', low: 0, high: 1, expect: 'fetches-down', apply: (v, on) => v.update(route(on === 1)) },
  });
};
