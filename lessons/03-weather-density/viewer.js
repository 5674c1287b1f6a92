// Lesson 03 viewer: two weather layers (a cumulus layer and a thin higher sheet) over a procedural
// weather map; the panel moves the layers, changes their shape terms and flies the camera below,
// inside or above them. More coverage → more cloud
// → lower mean transmittance: the probe checks it with the run-time coverage multiplier.
import { createViewer } from '../../examples/viewer/viewer.js';

const layers = () => [
  { preset: 'cumulus', base: shape.base, top: shape.base + shape.thickness, cloudType: shape.cloudType, erosion: shape.erosion },
  { preset: 'stratocumulus', channel: 'g', base: 4500, top: 5000, coverage: 0.9 },
];
const shape = { base: 1500, thickness: 900, cloudType: 0.8, erosion: 0.55 };

export default (container) => createViewer(container, {
  title: '03 — Weather-shaped density',
  params: { temporal: { route: 'full' }, // every pixel every frame: the temporal route is lesson 08's
    quality: 'high', medium: { density: { kind: 'weather', weatherMap: { procedural: { seed: 7, coverage: [0.5, 0.4, 0, 0] }, size: [128, 128], extent: [24000, 24000] }, layers: layers() } } },
  view: { position: [0, 120, 0], target: [3000, 1600, -4000] },
  altitude: { min: 20, max: 7000 },   // fly below, through and above the two bands (lesson 03's segments)
  controls(gui, v) {
    const apply = () => v.update({ medium: { density: { layers: layers() } } });
    gui.add(shape, 'base', 500, 3000, 50).name('cumulus base (m)').onFinishChange(apply);
    gui.add(shape, 'thickness', 200, 2500, 50).name('cumulus thickness (m)').onFinishChange(apply);
    gui.add(shape, 'cloudType', 0, 1, 0.05).name('cloud type (0 strato … 1 cumulo)').onFinishChange(apply);
    gui.add(shape, 'erosion', 0, 1, 0.05).name('erosion by detail').onFinishChange(apply);
  },
  probe: { label: 'coverage ×', low: 0.3, high: 1.6, expect: 'transmittance-down', apply: (v, c) => { v.sky.coverage.value = c; } },
});
