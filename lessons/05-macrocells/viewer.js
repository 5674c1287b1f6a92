// Lesson 05 viewer: a sparse sky (30 % coverage of broad fields) with conservative macrocells on or
// off. On, empty cells are jumped over: fewer density fetches per pixel, the same picture (probe).
import { createViewer } from '../../examples/viewer/viewer.js';

const tech = (on) => ({ march: { emptySpaceSkipping: on ? 'macrocells' : 'altitudeIntervals' } });

export default (container) => createViewer(container, {
  title: '05 — Conservative macrocells',
  // Single scattering, as in the lesson's gates: lesson 07's column samples sit in occupied cells and
  // would be the same cost on both routes.
  params: { temporal: { route: 'full' }, // every pixel every frame: the temporal route is lesson 08's
    quality: 'high', march: { adaptive: false, earlyExit: false, offset: 'fixed' },
    lighting: { multipleScattering: { enabled: false }, skyLight: { enabled: false } },
    medium: { density: { kind: 'weather', weatherMap: { procedural: { seed: 31, octaves: 1, cellsPerTile: 2, coverage: [0.3, 0, 0, 0], algorithm: 'fbm-v1' }, size: [64, 64], extent: [16000, 16000] },
      layers: [{ preset: 'cumulus', base: 1500, top: 2100 }] } } },
  view: { position: [0, 900, 0], target: [8000, 2300, -2500] },
  technique: { label: 'macrocells', patch: tech, on: true },
  controls(gui, v) {
    const m = { texelsPerCell: 1, altitudeSlices: 8 };
    gui.add(m, 'texelsPerCell', 1, 8, 1).name('texels per cell').onFinishChange(() => v.update({ march: { macrocells: { texelsPerCell: m.texelsPerCell } } }));
    gui.add(m, 'altitudeSlices', 1, 32, 1).name('altitude slices').onFinishChange(() => v.update({ march: { macrocells: { altitudeSlices: m.altitudeSlices } } }));
  },
  probe: { label: 'macrocells (0 off, 1 on)', low: 0, high: 1, expect: 'fetches-down-same-picture', apply: (v, on) => v.update(tech(on === 1)) },
});
