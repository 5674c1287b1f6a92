// Lesson 01 viewer: a homogeneous slab 1000–1600 m up (a box density, Y-up) over a ground with a
// tower that pokes through it. Beer–Lambert and single scattering only; the panel sets βs and βa
// (m⁻¹) and the step counts. Thicker medium → less light through: the probe checks exactly that.
import * as THREE from 'three/webgpu';
import { createViewer } from '../../examples/viewer/viewer.js';

export default (container) => createViewer(container, {
  title: '01 — Beer–Lambert',
  params: { temporal: { route: 'full' }, // every pixel every frame: the temporal route is lesson 08's
    quality: 'high',
    medium: { density: { kind: 'box', value: 1, boundsMin: [-30000, 1000, -30000], boundsMax: [30000, 1600, 30000] }, betaS: 0.002, betaA: 0.0001, phase: { kind: 'hg', g: 0.6 } },
    march: { offset: 'fixed', adaptive: false, earlyExit: false },
  },
  view: { position: [0, 60, 3000], target: [0, 1300, -3000] },
  sun: { elevation: 50, azimuth: 200 },
  scene(scene) {
    const tower = new THREE.Mesh(new THREE.BoxGeometry(800, 1437, 800), new THREE.MeshStandardNodeMaterial({ color: new THREE.Color().setRGB(0.3, 0.12, 0.08, THREE.LinearSRGBColorSpace) }));
    tower.position.set(0, 1437 / 2, -3000);
    scene.add(tower);
  },
  controls(gui, v) {
    const m = { betaS: 0.002, betaA: 0.0001, primarySteps: 96, lightSteps: 6 };
    gui.add(m, 'betaS', 0.0001, 0.02, 0.0001).name('βs (m⁻¹)').onChange(() => v.update({ medium: { betaS: m.betaS } }));
    gui.add(m, 'betaA', 0, 0.01, 0.0001).name('βa (m⁻¹)').onChange(() => v.update({ medium: { betaA: m.betaA } }));
    gui.add(m, 'primarySteps', 4, 256, 1).name('primary steps').onChange(() => v.update({ march: { primarySteps: m.primarySteps } }));
    gui.add(m, 'lightSteps', 1, 64, 1).name('light steps').onChange(() => v.update({ march: { lightSteps: m.lightSteps } }));
  },
  probe: { label: 'βs (m⁻¹)', low: 0.0005, high: 0.01, expect: 'transmittance-down', apply: (v, betaS) => v.update({ medium: { betaS } }) },
});
