// Lesson 02 viewer: the default cumulus sky seen toward the sun, with the phase function in the
// panel (HG g, a dual lobe, Cornette–Shanks) and the declared approximations (multiple-scattering
// octaves, powder) as switches. The view centre is the sun: a larger g sends more light forward
// there (a brighter silver lining) and less to the sides; the probe checks the centre.
import { createViewer } from '../../examples/viewer/viewer.js';

const lobes = { kind: 'hg', g: 0.6, g1: 0.8, g2: -0.3, w1: 0.7 };
const phase = () => (lobes.kind === 'dualLobe' ? { kind: 'dualLobe', g1: lobes.g1, g2: lobes.g2, w1: lobes.w1, w2: 1 - lobes.w1 } : { kind: lobes.kind, g: lobes.g });

// A thin sheet seen toward the sun, so single scattering is not swamped by self-shadowing.
const SUN = { elevation: 16, azimuth: 230 };
const toward = (dist) => { const e = SUN.elevation * Math.PI / 180, a = SUN.azimuth * Math.PI / 180; return [Math.cos(e) * Math.sin(a) * dist, 80 + Math.sin(e) * dist, Math.cos(e) * Math.cos(a) * dist]; };

export default (container) => createViewer(container, {
  title: '02 — Phase functions',
  params: { temporal: { route: 'full' }, // every pixel every frame: the temporal route is lesson 08's
    quality: 'high', medium: { betaS: 0.006, phase: phase(), density: { kind: 'weather', weatherMap: { procedural: { seed: 5, coverage: [0.6, 0, 0, 0] }, size: [128, 128], extent: [24000, 24000] },
    layers: [{ preset: 'stratocumulus', channel: 'r', base: 1800, top: 2300 }] } } },
  view: { position: [0, 80, 0], target: toward(6000), fov: 70 },
  sun: SUN,
  controls(gui, v) {
    const apply = () => v.update({ medium: { phase: phase() } });
    gui.add(lobes, 'kind', ['hg', 'dualLobe', 'cornetteShanks']).name('phase').onChange(apply);
    gui.add(lobes, 'g', -0.9, 0.95, 0.01).name('g (hg, Cornette–Shanks)').onChange(apply);
    gui.add(lobes, 'g1', 0.01, 0.95, 0.01).name('g₁ forward (dual lobe)').onChange(apply);
    gui.add(lobes, 'g2', -0.9, -0.01, 0.01).name('g₂ backward (dual lobe)').onChange(apply);
    gui.add(lobes, 'w1', 0, 1, 0.01).name('w₁ (dual lobe)').onChange(apply);
    const approx = { octaves: false, powder: false };
    gui.add(approx, 'octaves').name('multiple-scattering octaves (approximation)').onChange((on) => v.update({ lighting: { multipleScattering: { enabled: on } } }));
    gui.add(approx, 'powder').name('powder (approximation)').onChange((on) => v.update({ lighting: { powder: { enabled: on } } }));
  },
  probe: { label: 'HG g', low: 0, high: 0.9, expect: 'centre-radiance-up', apply: (v, g) => { lobes.kind = 'hg'; lobes.g = g; v.update({ medium: { phase: phase() } }); } },
});
