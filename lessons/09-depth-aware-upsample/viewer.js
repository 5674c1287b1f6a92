// Lesson 09 viewer: the reduced route (one pixel per block, no history) upsampled to full resolution,
// depth-aware or blind bilinear, with a dark mast in front of the clouds so the silhouette shows what
// the guide buys; the panel also switches to the sparse route of lesson 08. The probe: the reduced
// route's fetches per output pixel fall against marching every pixel.
import * as THREE from 'three/webgpu';
import { createViewer } from '../../examples/viewer/viewer.js';

const route = (on) => ({ temporal: on ? { route: 'reduced', scale: 4, upsample: 'depthAware' } : { route: 'full' } });

export default async (container) => {
  const state = { route: 'reduced', scale: 4, upsample: 'depthAware' };
  const temporal = () => ({ temporal: { route: state.route, scale: state.scale, upsample: state.upsample } });
  const viewer = await createViewer(container, {
    title: '09 — Depth-aware upsample',
    params: { quality: 'default' },
    view: { position: [0, 60, 0], target: [3000, 1800, -5000] },
    sun: { elevation: 25, azimuth: 140 },
    technique: { label: 'reduced ¼ + depth-aware upsample', patch: route, on: true },
    controls(gui, v) {
      gui.add(state, 'route', ['full', 'reduced', 'sparse']).name('route').onChange(() => v.update(temporal()));
      gui.add(state, 'scale', [2, 4]).name('block (pixels)').onChange(() => v.update(temporal()));
      gui.add(state, 'upsample', ['depthAware', 'bilinear']).name('upsample').onChange(() => v.update(temporal()));
    },
    probe: { label: 'reduced route (0 full, 1 reduced ¼)', low: 0, high: 1, expect: 'fetches-down', apply: (v, on) => v.update(route(on === 1)) },
  });
  // A mast and a crossbar 300 m ahead: thin geometry in front of the clouds (its silhouette is the test).
  const mat = new THREE.MeshStandardNodeMaterial({ color: 0x202428, roughness: 0.9 });
  const mast = new THREE.Mesh(new THREE.BoxGeometry(4, 160, 4), mat), bar = new THREE.Mesh(new THREE.BoxGeometry(90, 3, 3), mat);
  mast.position.set(150, 80, -260); bar.position.set(150, 140, -260);
  viewer.scene.add(mast, bar);
  return viewer;
};
