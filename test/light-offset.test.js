// march.lightOffset (lesson 10, "The still floor"): where the sun and column samples sit in their
// intervals. Config semantics, and the offsets the light-jitter gate mirrors on the CPU.
import { describe, it, expect } from 'vitest';
import { validateCloudConfig, QUALITY_PRESETS } from '../examples/webgpu-weather-volume-clouds/config/index.js';
import { loadConfigFile } from '../validation/fixtures.js';
import { frameOffsets } from '../validation/gates/light-jitter.js';

const base = () => structuredClone(loadConfigFile('validation/fixtures/weather-above.json').config);
const march = (patch, quality) => { const c = base(); if (quality) c.quality = quality; c.march = patch; const r = validateCloudConfig(c); if (!r.ok) throw new Error(r.errors.map((e) => e.message).join('; ')); return r.normalized.march; };

describe('march.lightOffset', () => {
  it('follows march.offset unless the config or the tier sets it', () => {
    expect(march({ offset: 'blueNoise' }).lightOffset).toBe('blueNoise');
    expect(march({ offset: 'fixed' }).lightOffset).toBe('fixed');
    expect(march({ offset: 'blueNoise', lightOffset: 'fixed' }).lightOffset).toBe('fixed');
    expect(march({}, 'high').lightOffset).toBe('blueNoise');
    expect(march({}, 'ultra').lightOffset).toBe('blueNoise');
    // A gate that fixes the first sample of a high-quality march fixes its light samples too.
    expect(march({ offset: 'fixed' }, 'high').lightOffset).toBe('fixed');
  });
  it('the default and reduced tiers keep midpoint light samples (the frame bench measured them so)', () => {
    expect(QUALITY_PRESETS.default.lightOffset).toBe('fixed');
    expect(QUALITY_PRESETS.reduced.lightOffset).toBe('fixed');
    expect(march({}, 'default').lightOffset).toBe('fixed');
  });
  it('refuses an unknown value naming the field', () => {
    const c = base(); c.march = { lightOffset: 'random' };
    const r = validateCloudConfig(c);
    expect(r.ok).toBe(false);
    expect(r.errors.map((e) => e.message).join(' ')).toMatch(/^march\.lightOffset: /);
  });
});

describe('the light-jitter gate\'s CPU offsets', () => {
  it('ξ and ξ☉ lie in [0, 1), differ per pixel, and are nearly uncorrelated over the image', () => {
    const { first, light } = frameOffsets(5, 40, 24);
    let same = 0, sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
    for (let i = 0; i < first.length; i++) {
      const x = first[i], y = light[i];
      expect(x >= 0 && x < 1 && y >= 0 && y < 1).toBe(true);
      if (Math.abs(x - y) < 1e-9) same++;
      sx += x; sy += y; sxx += x * x; syy += y * y; sxy += x * y;
    }
    const n = first.length, r = (sxy / n - (sx / n) * (sy / n)) / Math.sqrt((sxx / n - (sx / n) ** 2) * (syy / n - (sy / n) ** 2));
    expect(same).toBe(0);
    expect(Math.abs(r)).toBeLessThan(0.1);
  });
  it('ξ☉ advances by its own sequence: over 64 frames a pixel\'s (ξ, ξ☉) pairs fill the unit square', () => {
    const cells = new Set();
    for (let k = 0; k < 64; k++) { const o = frameOffsets(k, 1, 1); cells.add(`${Math.floor(o.first[0] * 4)},${Math.floor(o.light[0] * 4)}`); }
    expect(cells.size).toBe(16);   // every 4×4 cell visited (one shared sequence would visit a diagonal band only)
  });
});
