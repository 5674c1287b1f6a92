// Lesson 07 viewer: the sky presets (CLOUD_PRESETS) behind a SkyMesh sky, lit by the fitted
// multiple-scattering octaves and the sky/ground light; the switch turns both off (single scattering
// from the sun only, the dark-based look), and the probe checks that they add light.
import { CLOUD_PRESETS } from 'webgpu-volumetric-clouds';
import { createViewer } from '../../examples/viewer/viewer.js';

const tech = (on) => ({ lighting: { multipleScattering: { enabled: on }, skyLight: { enabled: on } } });
const preset = (name) => ({ medium: { density: structuredClone(CLOUD_PRESETS[name]) } });

export default async (container) => {
  const state = { preset: 'cumulus', octaves: true, skyLight: true };
  return createViewer(container, {
    title: '07 — What single scattering misses',
    params: { temporal: { route: 'full' }, // every pixel every frame: the temporal route is lesson 08's
    quality: 'default', ...preset(state.preset) },
    view: { position: [0, 40, 0], target: [3000, 1500, -5000] },
    sun: { elevation: 30, azimuth: 150 },
    technique: { label: 'multiple scattering + sky light', patch: tech, on: true },
    controls(gui, v) {
      gui.add(state, 'preset', Object.keys(CLOUD_PRESETS)).name('sky preset').onChange((p) => v.update(preset(p)));
      gui.add(state, 'octaves').name('multiple-scattering octaves').onChange((on) => v.update({ lighting: { multipleScattering: { enabled: on } } }));
      gui.add(state, 'skyLight').name('sky and ground light').onChange((on) => v.update({ lighting: { skyLight: { enabled: on } } }));
      gui.add(v.hemisphere, 'intensity', 0, 3, 0.05).name('sky light (HemisphereLight ×)');
    },
    probe: { label: 'multiple scattering + sky light (0 off, 1 on)', low: 0, high: 1, expect: 'radiance-up', apply: (v, on) => v.update(tech(on === 1)) },
  });
};
