// The macrocell rule is re-derived from the committed paired A/B evidence, and "auto" is decided
// from the occupied-cell fraction with a logged reason.
import { describe, it, expect } from 'vitest';
import { readFileSync } from 'node:fs';
import { MACROCELL_AB_EVIDENCE, MACROCELL_OCCUPANCY_LIMIT, crossoverOccupancy, decideAutoRoutes, decideEmptySpaceSkipping } from '../examples/webgpu-weather-volume-clouds/majorant/selection.js';
import { validateCloudParams } from '../examples/webgpu-weather-volume-clouds/config/index.js';
import { PAIRS, SIGN_LIMIT } from '../validation/gates/lesson-05.js';

describe('macrocell selection rule', () => {
  it('the limit is the crossover of the recorded A/B ratios (to 0.01)', () => {
    expect(Math.abs(crossoverOccupancy(MACROCELL_AB_EVIDENCE) - MACROCELL_OCCUPANCY_LIMIT)).toBeLessThan(0.01);
  });
  // One run's crossover is a noisy estimate near a tie: the 60 % fixture (occupancy 0.728) ties within
  // a few per cent, so the p50 ratio there lands either side of 1 and the interpolated crossover jumps
  // between brackets (0.64, 0.72 and 0.74 in the last three runs on one machine; 0.77 in the run the
  // constant came from). What a run can say is which limits its own paired frames refute: the same sign
  // test as the gate (a pick that loses ≥ SIGN_LIMIT of PAIRS pairs is wrong).
  const committedAB = () => {
    const ev = JSON.parse(readFileSync(new URL('../validation/evidence/05-macrocells.json', import.meta.url), 'utf8'));
    const ab = ev.tables.find((t) => t.title.startsWith('Paired A/B'));
    const col = (name) => ab.columns.indexOf(name);
    return ab.rows.map((r) => {
      const [lost, pairs] = String(r[col('pairs the pick lost')]).split('/').map(Number);
      return { occupancy: r[col('occupied cells')], chosen: r[col('rule chooses')], lost, pairs };
    });
  };
  /** Pairs the route picked under `limit` would have lost in that run (the other route loses the rest). */
  const lostUnder = (limit, row) => ((row.occupancy < limit ? 'macrocells' : 'altitudeIntervals') === row.chosen ? row.lost : row.pairs - row.lost);
  const refuted = (limit, rows) => rows.filter((row) => lostUnder(limit, row) >= SIGN_LIMIT).map((row) => row.occupancy);
  it('the committed lesson-05 run does not refute the limit (sign test per fixture, as the gate)', () => {
    const rows = committedAB();
    for (const [f] of MACROCELL_AB_EVIDENCE) expect(rows.some((r) => Math.abs(r.occupancy - f) < 0.01), `occupancy ${f}`).toBe(true);
    for (const r of rows) expect(r.pairs).toBe(PAIRS);
    expect(refuted(MACROCELL_OCCUPANCY_LIMIT, rows)).toEqual([]);
  });
  it('the same test refutes a limit on the wrong side of a clear win (0.3 or 0.99)', () => {
    const rows = committedAB();
    expect(refuted(0.3, rows)).toContain(0.431);    // picks intervals where macrocells win every pair
    expect(refuted(0.99, rows)).toContain(0.953);   // picks macrocells where intervals win every pair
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
  it('every real-time tier asks for it; reference and an app\'s own shadow fields do not', () => {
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
