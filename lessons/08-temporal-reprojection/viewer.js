// Lesson 08 viewer: the sparse route (one pixel of each 4×4 block marched per frame, full-resolution
// history reprojected along the cloud's own motion) against marching every pixel; the panel switches
// the route, the block size, reprojection (off = same-UV blending, the smearing variant), the history
// filter (Keys' six-point cubic, every tier's; Catmull–Rom, the earlier default; Lanczos-3; the
// cardinal cubic spline over 6 or 8 taps), a drift of the first layer's map along the wind with the
// history's count decay as its detail slides (off: driftPixels 1e6, the earlier default) and the
// history debug views (historyReason, historyAge; re-made after every change, since a route change
// replaces the history). The probe: the sparse route's density fetches per output pixel fall.
import { debugView } from 'webgpu-volumetric-clouds';
import { createViewer, UNSET } from '../../examples/viewer/viewer.js';

const route = (on) => ({ temporal: on ? { route: 'sparse', scale: 4 } : { route: 'full' } });

export default async (container) => {
  const state = { route: 'sparse', scale: 4, reprojection: true, historyFilter: 'keys6', drift: 0, driftDecay: true, view: 'none' };
  let view = null, composite = null;
  const showView = (v) => {
    view?.dispose(); view = null;
    composite ??= v.pipeline.outputNode;
    if (state.view !== 'none' && v.sky.history) view = debugView(v.sky, state.view);
    v.pipeline.outputNode = view ? view.node : composite;
    v.pipeline.needsUpdate = true;
  };
  const temporal = () => ({ temporal: { route: state.route, scale: state.scale, reprojection: state.reprojection, historyFilter: state.historyFilter, driftPixels: state.driftDecay ? UNSET : 1e6 } });
  // The first layer's map drifts `state.drift` m/s along the wind on top of it (motion.weather on the Y-up slab's x and z); its noise rides the air.
  const drift = (v) => {
    const layers = structuredClone(v.params.medium.density.layers), a = (v.wind.direction * Math.PI) / 180;
    layers[0].motion = { ...layers[0].motion, weather: [state.drift * Math.cos(a), state.drift * Math.sin(a)] };
    return { medium: { density: { layers } } };
  };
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
      gui.add(state, 'historyFilter', ['keys6', 'catmullRom', 'lanczos3', 'cardinal6', 'cardinal8']).name('history filter').onChange(() => v.update(temporal()));
      gui.add(state, 'drift', 0, 60, 1).name('layer drift on the wind (m/s)').onChange(() => v.update(drift(v)));
      gui.add(state, 'driftDecay').name('count decay as its detail slides').onChange(() => v.update(temporal()));
      gui.add(state, 'view', ['none', 'historyReason', 'historyAge']).name('debug view').onChange(() => showView(v));
    },
    probe: { label: 'sparse route (0 full, 1 sparse ¼)', low: 0, high: 1, expect: 'fetches-down', apply: (v, on) => v.update(route(on === 1)) },
  });
};
