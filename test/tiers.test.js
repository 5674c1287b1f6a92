// The tier tuple (issue 11 §2): ultra / high / default / reduced spread the reference preset, with
// the specification's caps, and the node's temporal route per tier (TIER_TEMPORAL).
import { describe, it, expect } from 'vitest';
import { QUALITY_PRESETS, TIER_TEMPORAL, TIER_SHADOW, validateCloudParams } from '../examples/webgpu-weather-volume-clouds/config/index.js';

describe('quality tiers', () => {
  it('carry the specification\'s primary and light caps (ultra 160·8, high 96·6, default 64·4, reduced 32·2)', () => {
    const caps = Object.fromEntries(Object.entries(QUALITY_PRESETS).map(([k, v]) => [k, [v.primarySteps, v.lightSteps]]));
    expect(caps).toEqual({ reference: [128, 32], ultra: [160, 8], high: [96, 6], default: [64, 4], reduced: [32, 2] });
    for (const t of ['ultra', 'high', 'default', 'reduced']) {
      expect(QUALITY_PRESETS[t]).toMatchObject({ subpixel: 1, offset: 'blueNoise', adaptive: true, earlyExit: true, thickSteps: 'split' });
      expect(QUALITY_PRESETS[t].lighting.multipleScattering.enabled).toBe(true);
    }
  });
  it('the node runs ½ linear for ultra and high, ¼ for default and reduced ("auto": full for a small box or grid, each at its own limit), full for reference; an app\'s temporal fields win, field by field', () => {
    const scale = (quality, extra = {}) => validateCloudParams({ quality, ...extra }).normalized.temporal;
    expect(scale('ultra')).toMatchObject({ route: 'sparse', scale: 2 });
    expect(scale('high')).toMatchObject({ route: 'sparse', scale: 2 });
    expect(scale('default')).toMatchObject({ route: 'auto', scale: 4 });
    expect(scale('reduced')).toMatchObject({ route: 'auto', scale: 4 });
    expect(scale('reference')).toMatchObject({ route: 'full' });
    // The ½-linear tiers give the count decay's length as an angle of view, 3.7° (2 px at 64×36 with a 60° field of view,
    // growing with the image: bench:tier-motion --floor); default and reduced keep the frame bench's 4 px.
    expect(['ultra', 'high', 'default', 'reduced'].map((q) => [scale(q).motionPixels, scale(q).motionDegrees])).toEqual([[undefined, 3.7], [undefined, 3.7], [4, undefined], [4, undefined]]);
    expect(scale('ultra', { temporal: { route: 'full' } })).toMatchObject({ route: 'full' });
    // One field given keeps the rest of the tier's section (not the config defaults' route "full" in silence).
    expect(scale('ultra', { temporal: { historyFilter: 'catmullRom' } })).toMatchObject({ route: 'sparse', scale: 2, motionDegrees: 3.7, historyFilter: 'catmullRom' });
    expect(scale('ultra', { temporal: { historyFilter: undefined } }).historyFilter).toBe('keys6');   // undefined: not given
    expect(scale('default', { temporal: { scale: 2 } })).toMatchObject({ route: 'auto', scale: 2, motionPixels: 4, historyFilter: 'keys6' });
    // The app's decay length in either unit replaces the tier's in the other; both at once is an error naming the field.
    expect(scale('ultra', { temporal: { motionPixels: 3 } })).toMatchObject({ motionPixels: 3 });
    expect(scale('ultra', { temporal: { motionPixels: 3 } }).motionDegrees).toBeUndefined();
    expect(scale('default', { temporal: { motionDegrees: 2 } })).toMatchObject({ motionDegrees: 2 });
    expect(scale('default', { temporal: { motionDegrees: 2 } }).motionPixels).toBeUndefined();
    const both = validateCloudParams({ quality: 'ultra', temporal: { motionPixels: 3, motionDegrees: 2 } });
    expect(both.ok).toBe(false);
    expect(both.errors.map((e) => e.path)).toEqual(['temporal.motionDegrees']);
    expect(validateCloudParams({ quality: 'ultra', temporal: { motionDegrees: 180 } }).errors.map((e) => e.path)).toEqual(['temporal.motionDegrees']);
    const shadow = (quality, extra = {}) => validateCloudParams({ quality, ...extra });
    expect(shadow('ultra', { shadow: { resolution: 512 } }).normalized.shadow).toMatchObject({ mode: 'auto', cascades: 3, resolution: 512, shortSteps: 8, extents: [3000, 12000, 48000] });
    // Fewer cascades than the tier's extents: a clear error naming the field, not a silent default.
    expect(shadow('ultra', { shadow: { cascades: 2 } }).errors.map((e) => e.path)).toEqual(['shadow.extents']);
    expect(Object.keys(TIER_TEMPORAL).sort()).toEqual(Object.keys(QUALITY_PRESETS).sort());
  });
  it('the count decay\'s length in pixels: motionPixels as given, motionDegrees through the focal length (2 px at 64×36, 4 at 128×72, 8.05 at 256×144 for 3.7° at 60°)', async () => {
    const { countDecayPixels } = await import('../examples/webgpu-weather-volume-clouds/temporal/CloudHistory.js');
    const p11 = 1 / Math.tan(Math.PI / 6);
    expect(countDecayPixels({ motionPixels: 4 }, p11, 144)).toBe(4);
    const px = [36, 72, 144].map((H) => countDecayPixels({ motionDegrees: 3.7 }, p11, H));
    expect(px.map((x) => +x.toFixed(2))).toEqual([2.01, 4.03, 8.05]);
    // A wrong variant: the half height taken as the focal length (no 1/tan) would give 1.16 px at 64×36.
    expect(Math.abs(px[0] - 3.7 * Math.PI / 180 * 18)).toBeGreaterThan(0.5);
    expect(() => countDecayPixels({ motionPixels: 2, motionDegrees: 3.7 }, p11, 36)).toThrow(/exactly one of motionPixels/);
    expect(() => countDecayPixels({}, p11, 36)).toThrow(/exactly one of motionPixels/);
    expect(() => countDecayPixels({ motionDegrees: 3.7 }, -p11, 36)).toThrow(/must be a finite length > 0/);
  });
  it('column samples per band (lesson 10): ultra 6, high 4, default 3, reduced 2', () => {
    expect(Object.fromEntries(['ultra', 'high', 'default', 'reduced'].map((t) => [t, QUALITY_PRESETS[t].lighting.columnSteps]))).toEqual({ ultra: 6, high: 4, default: 3, reduced: 2 });
  });
  it('the node\'s real-time tiers take the shadow product where it can be built ("auto"); configs and reference keep the marched sun; an app\'s shadow fields win', () => {
    const shadow = (quality, extra = {}) => validateCloudParams({ quality, ...extra }).normalized.shadow;
    for (const t of ['ultra', 'high', 'default', 'reduced']) expect(shadow(t).mode).toBe('auto');
    expect(shadow('ultra')).toMatchObject({ cascades: 3, extents: [3000, 12000, 48000], shortSteps: 8 });
    expect(shadow('high')).toMatchObject({ cascades: 3, extents: [3000, 12000, 48000], shortSteps: 4 });
    expect(shadow('default')).toMatchObject({ cascades: 2, resolution: 128, slices: 32 });
    expect(shadow('reference').mode).toBe('march');
    expect(shadow('default', { shadow: { mode: 'march' } }).mode).toBe('march');
    expect(Object.keys(TIER_SHADOW).sort()).toEqual(Object.keys(QUALITY_PRESETS).sort());
  });
});

describe('production kernels', () => {
  it('compile no debug counters unless asked: no cloudCounters target in any tier', async () => {
    const { clouds } = await import('../examples/webgpu-weather-volume-clouds/index.js');
    const { PerspectiveCamera } = await import('three/webgpu');
    for (const quality of ['ultra', 'high', 'default', 'reduced']) {
      const sky = clouds(null, new PerspectiveCamera(), { quality });
      expect(sky.counterTarget, quality).toBe(null);
      expect(sky.resources().some((r) => r.name === 'cloudCounters'), quality).toBe(false);
      sky.dispose();
    }
    const debug = clouds(null, new PerspectiveCamera(), { debug: { counters: true } });
    expect(debug.resources().some((r) => r.name === 'cloudCounters')).toBe(true);
    debug.dispose();
  });
});

describe('tier measurement (validation/tier-measure.js)', () => {
  it('refuses a reference whose two halves cannot hold whole 4×4 sub-pixel cycles (its noise estimate would take sub-pixel detail for noise)', async () => {
    const { measureTiers } = await import('../validation/tier-measure.js');
    for (const offsets of [16, 48, 8.5]) await expect(measureTiers(null, { width: 64, height: 36, offsets })).rejects.toThrow(/offsets must be a multiple of 32/);
  });
  it('npm test gates exactly the still checks the committed bench:tiers run meets (validation/gates/tier-still-budgets.js), and its wrong variants are the earlier column counts', async () => {
    const { readFileSync } = await import('node:fs');
    const { GATED, EARLIER_COLUMNS } = await import('../validation/gates/tier-still-budgets.js');
    const bench = JSON.parse(readFileSync(new URL('../validation/evidence/tiers.json', import.meta.url), 'utf8'));
    const met = bench.tiers.flatMap((t) => t.fixtures.filter((f) => f.static.relRmse <= t.budget).map((f) => `${t.name}/${f.fixture}`)).sort();
    expect(GATED.map(([t, f]) => `${t}/${f}`).sort()).toEqual(met);
    for (const [tier, n] of Object.entries(EARLIER_COLUMNS)) {
      expect(n).toBeLessThan(QUALITY_PRESETS[tier].lighting.columnSteps);
      expect(bench.variants.some((v) => v.name === `${tier}, ${n} column samples per band (earlier default)` && v.fixture === 'thick-above' && v.static.relRmse > bench.tiers.find((t) => t.name === tier).budget)).toBe(true);
    }
  });
});
