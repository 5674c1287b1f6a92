// Lesson 04 viewer: the march's cost controls — primary steps, a fixed or blue-noise first-sample
// offset, adaptive steps and bounded early exit — on a cumulus sky. The switch turns adaptive steps
// and early exit on and off together: on, the march takes fewer density fetches per pixel (probe).
import { createViewer } from '../../examples/viewer/viewer.js';

const tech = (on) => ({ march: { adaptive: on, earlyExit: on } });

export default (container) => createViewer(container, {
  title: '04 — Blue noise, adaptive steps, early exit',
  params: { temporal: { route: 'full' }, // every pixel every frame: the temporal route is lesson 08's
    quality: 'high', march: { primarySteps: 64 } },
  view: { position: [0, 90, 0], target: [-3000, 1300, -3500] },
  technique: { label: 'adaptive steps + early exit', patch: tech, on: true },
  controls(gui, v) {
    const m = { primarySteps: 64, blueNoise: true, radianceBudget: 1e-4 };
    gui.add(m, 'primarySteps', 4, 256, 1).name('primary steps').onChange(() => v.update({ march: { primarySteps: m.primarySteps } }));
    gui.add(m, 'blueNoise').name('blue-noise offset').onChange((on) => v.update({ march: { offset: on ? 'blueNoise' : 'fixed' } }));
    gui.add(m, 'radianceBudget', 1e-5, 1e-2, 1e-5).name('early-exit budget').onChange(() => v.update({ march: { radianceBudget: m.radianceBudget } }));
  },
  probe: { label: 'adaptive + early exit (0 off, 1 on)', low: 0, high: 1, expect: 'fetches-down', apply: (v, on) => v.update(tech(on === 1)) },
});
