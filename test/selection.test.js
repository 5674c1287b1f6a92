// The macrocell rule is re-derived from the committed paired A/B evidence, and "auto" is decided
// from the occupied-cell fraction with a logged reason.
import { describe, it, expect } from 'vitest';
import { readFileSync } from 'node:fs';
import { MACROCELL_AB_EVIDENCE, MACROCELL_OCCUPANCY_LIMIT, crossoverOccupancy, decideAutoRoutes, decideEmptySpaceSkipping } from '../examples/webgpu-weather-volume-clouds/majorant/selection.js';
import { validateCloudParams } from '../examples/webgpu-weather-volume-clouds/config/index.js';

describe('macrocell selection rule', () => {
  it('the limit is the crossover of the recorded A/B ratios (to 0.01)', () => {
    expect(Math.abs(crossoverOccupancy(MACROCELL_AB_EVIDENCE) - MACROCELL_OCCUPANCY_LIMIT)).toBeLessThan(0.01);
  });
  it('the committed lesson-05 run still crosses over within 0.05 of the limit (same fixtures, same occupancies)', () => {
    const ev = JSON.parse(readFileSync(new URL('../validation/evidence/05-macrocells.json', import.meta.url), 'utf8'));
    const ab = ev.tables.find((t) => t.title.startsWith('Paired A/B'));
    const rows = ab.rows.map((r) => [r[1], r[4] / r[2]]);   // occupancy, macrocells p50 ÷ intervals p50
    for (const [f] of MACROCELL_AB_EVIDENCE) expect(rows.some(([g]) => Math.abs(g - f) < 0.01), `occupancy ${f}`).toBe(true);
    expect(Math.abs(crossoverOccupancy(rows) - MACROCELL_OCCUPANCY_LIMIT)).toBeLessThan(0.05);
  });
  it('crossover interpolates, and is 0 / 1 when the ratio never changes side', () => {
    expect(crossoverOccupancy([[0, 0.5], [1, 1.5]])).toBeCloseTo(0.5, 12);
    expect(crossoverOccupancy([[0, 1.2], [1, 2]])).toBe(0);
    expect(crossoverOccupancy([[0, 0.2], [1, 0.9]])).toBe(1);
  });
  it('"auto" decides from the CPU-built grid and says why; no evidence falls back to altitude intervals', () => {
    const r = validateCloudParams({ quality: 'high', march: { emptySpaceSkipping: 'auto' } });
    expect(r.ok).toBe(true);
    const { params, decisions } = decideAutoRoutes(r.normalized);
    expect(['macrocells', 'altitudeIntervals']).toContain(params.march.emptySpaceSkipping);
    const d = decisions.emptySpaceSkipping;
    expect(d.evidence.occupiedCellFraction).toBeGreaterThan(0);
    expect(d.choice).toBe(d.evidence.occupiedCellFraction < MACROCELL_OCCUPANCY_LIMIT ? 'macrocells' : 'altitudeIntervals');
    expect(d.reason).toMatch(/occupied-cell fraction/);
    expect(decideEmptySpaceSkipping(null, 'no map').choice).toBe('altitudeIntervals');
    expect(Object.isFrozen(decisions)).toBe(true);
    const fixed = decideAutoRoutes(validateCloudParams({ quality: 'high', shadow: { mode: 'march' } }).normalized);
    expect(fixed.decisions).toEqual({});
  });
});

describe('shadow selection ("auto", the real-time tiers\' node default)', () => {
  const decide = (params, opts) => decideAutoRoutes(validateCloudParams(params).normalized, opts);
  it('every real-time tier asks for it; reference and an app\'s own shadow section do not', () => {
    for (const q of ['ultra', 'high', 'default', 'reduced']) expect(validateCloudParams({ quality: q }).normalized.shadow.mode).toBe('auto');
    expect(validateCloudParams({ quality: 'reference' }).normalized.shadow.mode).toBe('march');
    expect(validateCloudParams({ quality: 'high', shadow: { mode: 'march' } }).normalized.shadow.mode).toBe('march');
    expect(validateCloudParams({ quality: 'reference', shadow: { mode: 'auto' } }).errors[0]).toMatchObject({ path: 'shadow.mode', code: 'approximation-in-reference' });
  });
  it('slab weather and a sun above 0.05: the product, with the evidence and the reason', () => {
    const { params, decisions } = decide({ quality: 'default' });
    expect(params.shadow.mode).toBe('map');
    expect(decisions.shadow).toMatchObject({ choice: 'map', evidence: { limit: 0.05 } });
    expect(decisions.shadow.evidence.sunUp).toBeGreaterThan(0.05);
    expect(decisions.shadow.reason).toMatch(/shadow product/);
  });
  it('a sun below 0.05 of the slab\'s horizon, or a sphere shell: the march, and why', () => {
    const low = decide({ quality: 'default', sun: { directionToSun: [1, 0.02, 0], irradiance: 3 } });
    expect(low.params.shadow.mode).toBe('march');
    expect(low.decisions.shadow.reason).toMatch(/< 0.05/);
    const sphere = decide({ quality: 'high', medium: { density: { kind: 'weather', shell: { kind: 'sphere', planetRadius: 6.36e6 }, weatherMap: { procedural: {}, size: [64, 64], extent: [24000, 24000] }, layers: [{ preset: 'cumulus' }] }, betaS: 0.04, betaA: 0 } });
    expect(sphere.params.shadow.mode).toBe('march');
    expect(sphere.decisions.shadow.reason).toMatch(/slab/);
  });
});
