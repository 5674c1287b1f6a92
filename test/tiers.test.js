// The tier tuple (issue 11 §2): ultra / high / default / reduced spread the reference preset, with
// the specification's caps, and the node's temporal route per tier (TIER_TEMPORAL).
import { describe, it, expect } from 'vitest';
import { QUALITY_PRESETS, TIER_TEMPORAL, validateCloudParams } from '../examples/webgpu-weather-volume-clouds/config/index.js';

describe('quality tiers', () => {
  it('carry the specification\'s primary and light caps (ultra 160·8, high 96·6, default 64·4, reduced 32·2)', () => {
    const caps = Object.fromEntries(Object.entries(QUALITY_PRESETS).map(([k, v]) => [k, [v.primarySteps, v.lightSteps]]));
    expect(caps).toEqual({ reference: [128, 32], ultra: [160, 8], high: [96, 6], default: [64, 4], reduced: [32, 2] });
    for (const t of ['ultra', 'high', 'default', 'reduced']) {
      expect(QUALITY_PRESETS[t]).toMatchObject({ subpixel: 1, offset: 'blueNoise', adaptive: true, earlyExit: true, thickSteps: 'split' });
      expect(QUALITY_PRESETS[t].lighting.multipleScattering.enabled).toBe(true);
    }
  });
  it('the node runs ½ linear for ultra and high, ¼ for default and reduced, full for reference; an app\'s temporal section wins', () => {
    const scale = (quality, extra = {}) => validateCloudParams({ quality, ...extra }).normalized.temporal;
    expect(scale('ultra')).toMatchObject({ route: 'sparse', scale: 2 });
    expect(scale('high')).toMatchObject({ route: 'sparse', scale: 2 });
    expect(scale('default')).toMatchObject({ route: 'sparse', scale: 4 });
    expect(scale('reduced')).toMatchObject({ route: 'sparse', scale: 4 });
    expect(scale('reference')).toMatchObject({ route: 'full' });
    expect(scale('ultra', { temporal: { route: 'full' } })).toMatchObject({ route: 'full' });
    expect(Object.keys(TIER_TEMPORAL).sort()).toEqual(Object.keys(QUALITY_PRESETS).sort());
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
