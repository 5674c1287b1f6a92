// Lesson 02 gates: phase functions on the GPU against the CPU reference, and the declared
// approximations (multiple-scattering octaves, powder) implemented exactly as declared and off by default.
import { loadConfigFile } from '../fixtures.js';
import { gate, compareWithReference, referenceGates, meanCounter, sig } from './common.js';
import { fluxBias, splitRadianceT } from '../metrics.js';
import { sha256 } from '../bundle.js';
import { validateCloudConfig } from '../../examples/webgpu-weather-volume-clouds/config/index.js';

export const LESSON = '02-phase-functions';
const CPU_STEPS = { primarySteps: 256, lightSteps: 64, subpixel: 4 };

function variant(base, patch) {
  const c = structuredClone(base);
  patch(c);
  const r = validateCloudConfig(c);
  if (!r.ok) throw new Error(r.errors.map((e) => e.message).join('; '));
  return r.normalized;
}

export async function runGates({ lab, log }) {
  const gates = [], tables = [];
  const blob = loadConfigFile('validation/fixtures/blob.json');
  const phases = [
    ['hg-g-0.5neg', { kind: 'hg', g: -0.5 }], ['hg-g0', { kind: 'hg', g: 0 }], ['hg-g0.8', { kind: 'hg', g: 0.8 }], ['hg-g0.95', { kind: 'hg', g: 0.95 }],
    ['dual-lobe', { kind: 'dualLobe', g1: 0.85, g2: -0.3, w1: 0.75, w2: 0.25 }], ['cornette-shanks', { kind: 'cornetteShanks', g: 0.8 }],
  ];
  const rows = [];
  for (const [id, phase] of phases) {
    log(`  blob, phase ${id}`);
    const config = variant(blob.config, (c) => { c.medium.phase = phase; });
    const c = await compareWithReference(lab, blob, config, CPU_STEPS);
    gates.push(...referenceGates(`blob-${id}`, c));
    let flux = 0; for (const v of c.ref.radiance) flux += v;
    rows.push([id, JSON.stringify(phase), sig(flux / c.ref.radiance.length), sig(c.rmse), sig(c.bias)]);
  }
  tables.push({ title: 'Phase functions on the voxel blob (reference quality; GPU vs CPU float64, 2× steps)',
    columns: ['case', 'phase', 'mean L (CPU)', 'relative RMSE', 'flux bias'], rows });

  // Declared approximations. 'high' tier with fixed offsets and no adaptivity so the comparison is like for like.
  log('  approximations');
  const OFF = { multipleScattering: { enabled: false }, skyLight: { enabled: false } };   // the high tier turns the fitted ones on
  const tier = (c) => { c.lighting = OFF; c.quality = 'high'; c.march = { primarySteps: 128, lightSteps: 32, subpixel: 2, offset: 'fixed', adaptive: false, earlyExit: false }; };
  const plain = variant(blob.config, tier);
  const ms = variant(blob.config, (c) => { tier(c); c.lighting = { ...OFF, multipleScattering: { enabled: true } }; });   // the fitted octaves (lesson 07)
  const pw = variant(blob.config, (c) => { tier(c); c.lighting = { ...OFF, powder: { enabled: true, strength: 1 } }; });
  const off = variant(blob.config, (c) => { tier(c); c.lighting = { multipleScattering: { enabled: false, octaves: 6, a: 0.3, b: 0.9, c: 0.2 }, powder: { enabled: false, strength: 0.5 }, skyLight: { enabled: false, diffusion: 2, anisotropy: 0.1 } }; });
  const cpu = { primarySteps: 128, lightSteps: 32, subpixel: 2 };
  const cPlain = await compareWithReference(lab, blob, plain, cpu);
  const cMs = await compareWithReference(lab, blob, ms, cpu);
  const cPw = await compareWithReference(lab, blob, pw, cpu);
  gates.push(...referenceGates('blob-multiple-scattering-octaves', cMs, { label: 'CPU with the same octaves' }));
  gates.push(...referenceGates('blob-powder', cPw, { label: 'CPU with the same powder term' }));
  const gOff = await lab.render(off, blob.grid);
  const same = sha256(new Uint8Array(gOff.radiance.buffer)) === sha256(new Uint8Array(cPlain.gpu.radiance.buffer));
  gates.push(gate('approximations-off-are-off', 'disabled approximations (with other parameters set) change the readback (0 = bit-identical)', same ? 0 : 1, 0, same));
  const effect = (c) => sig(fluxBias(splitRadianceT(c.gpu.radiance).L, cPlain.ref.radiance));
  tables.push({ title: 'Declared approximations against single scattering (blob, 128/32 steps, 2×2 sub-pixel rays): these are not errors of the march but departures from the physical single-scattering model',
    columns: ['variant', 'flux change vs single scattering', 'GPU vs CPU (same approximation) rel. RMSE', 'density fetches / pixel'],
    rows: [['single scattering', 0, sig(cPlain.rmse), Math.round(meanCounter(cPlain.gpu.counters))],
      [`+ multiple-scattering octaves (fitted: ${ms.lighting.multipleScattering.octaves}; a ${ms.lighting.multipleScattering.a}, b ${ms.lighting.multipleScattering.b}, c ${ms.lighting.multipleScattering.c}, κ ${ms.lighting.multipleScattering.escapeWeighted ? ms.lighting.multipleScattering.kappa : '∞'})`, effect(cMs), sig(cMs.rmse), Math.round(meanCounter(cMs.gpu.counters))],
      ['+ powder (strength 1)', effect(cPw), sig(cPw.rmse), Math.round(meanCounter(cPw.gpu.counters))]] });
  return { gates, tables, bundles: [], images: [] };
}
