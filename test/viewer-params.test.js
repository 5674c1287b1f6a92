// The viewers' params patches: objects merge, values replace, UNSET removes a key so the node's own
// default (the tier's shadow) applies again — lesson 10's product switch relies on it.
import { describe, it, expect } from 'vitest';
import { mergeParams, UNSET } from '../examples/viewer/viewer.js';
import { TIER_SHADOW } from '../examples/webgpu-weather-volume-clouds/config/index.js';
import { withNodeDefaults } from '../examples/webgpu-weather-volume-clouds/config/rules.js';
import { validateCloudParams } from '../examples/webgpu-weather-volume-clouds/config/index.js';
import { sunRoute, lightSamples, columnSamples, historyFilter, showScene, cumulusDensity, CUMULUS } from '../lessons/10-error-bounded-tiers/viewer.js';
import { NODE_DEFAULTS } from '../examples/webgpu-weather-volume-clouds/config/index.js';

/** The light-sample placement clouds() runs for these params (validated and normalized as the node does). */
const lightOffsetOf = (p) => { const r = validateCloudParams(p); if (!r.ok) throw new Error(r.errors.map((e) => e.message).join('; ')); return r.normalized.march.lightOffset; };

describe('mergeParams', () => {
  it('merges objects, replaces arrays and values, keeps what the patch leaves undefined', () => {
    expect(mergeParams({ a: { b: 1, c: [1, 2] }, d: 2 }, { a: { c: [3] }, d: undefined })).toEqual({ a: { b: 1, c: [3] }, d: 2 });
  });
  it('UNSET removes the key', () => {
    const p = mergeParams({ quality: 'ultra', shadow: { mode: 'march' } }, { shadow: UNSET });
    expect('shadow' in p).toBe(false);
  });
  it('UNSET inside a patch over a missing section removes nothing and is never passed on', () => {
    const p = mergeParams({ quality: 'ultra' }, { march: { lightOffset: UNSET } });
    expect(p).toEqual({ quality: 'ultra', march: {} });
    expect(Object.getOwnPropertySymbols(p.march)).toEqual([]);
  });
  it('lesson 10: the product switch turned back on gives ultra its own three-cascade shadow', () => {
    let p = mergeParams({ quality: 'ultra' }, sunRoute(false));
    expect(withNodeDefaults(p).shadow).toEqual({ ...TIER_SHADOW.ultra, mode: 'march' });   // the app's mode over the tier's section
    p = mergeParams(p, sunRoute(true));
    expect(withNodeDefaults(p).shadow).toEqual(TIER_SHADOW.ultra);
    expect(withNodeDefaults(mergeParams(p, { quality: 'reduced' })).shadow).toEqual(TIER_SHADOW.reduced);
  });
  it('lesson 10: the light-sample choice pins march.lightOffset for any tier, and "the tier\'s own" gives it back', () => {
    let p = mergeParams({ quality: 'default' }, lightSamples("the tier's own"));
    expect(lightOffsetOf(p)).toBe('fixed');
    p = mergeParams(p, lightSamples('jittered (blueNoise)'));
    expect(lightOffsetOf(p)).toBe('blueNoise');
    expect(lightOffsetOf(mergeParams(p, { quality: 'ultra' }))).toBe('blueNoise');
    p = mergeParams(mergeParams(p, lightSamples('midpoints (fixed)')), { quality: 'ultra' });
    expect(lightOffsetOf(p)).toBe('fixed');
    expect(lightOffsetOf(mergeParams(p, lightSamples("the tier's own")))).toBe('blueNoise');
    expect(() => lightSamples('jittered')).toThrow(/light samples: must be one of/);
  });
  it('lesson 10: the column-sample choice pins lighting.columnSteps for any tier, and "the tier\'s own" gives each tier its count back', () => {
    const columnsOf = (p) => { const r = validateCloudParams(p); if (!r.ok) throw new Error(r.errors.map((e) => e.message).join('; ')); return r.normalized.lighting.columnSteps; };
    let p = mergeParams({ quality: 'ultra' }, columnSamples("the tier's own"));
    expect(columnsOf(p)).toBe(6);
    p = mergeParams(p, columnSamples('3'));
    expect(columnsOf(p)).toBe(3);
    expect(columnsOf(mergeParams(p, { quality: 'reduced' }))).toBe(3);
    p = mergeParams(mergeParams(p, columnSamples("the tier's own")), { quality: 'high' });
    expect(columnsOf(p)).toBe(4);
    expect(columnsOf(mergeParams(p, { quality: 'reduced' }))).toBe(2);
    expect(columnsOf(mergeParams(p, columnSamples("16 (the reference's)")))).toBe(16);
    expect(() => columnSamples('5')).toThrow(/column samples: must be one of/);
  });
  it('lesson 10: the history-filter choice pins temporal.historyFilter for any tier, and "the tier\'s own" gives each tier its filter back', () => {
    const filterOf = (p) => { const r = validateCloudParams(p); if (!r.ok) throw new Error(r.errors.map((e) => e.message).join('; ')); return r.normalized.temporal.historyFilter; };
    let p = mergeParams({ quality: 'ultra' }, historyFilter("the tier's own"));
    expect(filterOf(p)).toBe('keys6');
    expect(filterOf(mergeParams(p, { quality: 'default' }))).toBe('keys6');
    p = mergeParams(p, historyFilter('Lanczos-3 (6×6)'));
    expect(filterOf(p)).toBe('lanczos3');
    expect(filterOf(mergeParams(p, { quality: 'reduced' }))).toBe('lanczos3');
    p = mergeParams(mergeParams(p, historyFilter("the tier's own")), { quality: 'high' });
    expect(filterOf(p)).toBe('keys6');
    expect(filterOf(mergeParams(p, historyFilter('Catmull–Rom (4×4)')))).toBe('catmullRom');
    expect(() => historyFilter('keys6')).toThrow(/history filter: must be one of/);
  });
});

describe('lesson 10: the scene switch (the sky, or one cumulus for the auto route)', () => {
  /** A stand-in for the viewer: update() merges and validates as viewer.update does (clouds() rejects what the schema does). */
  const fakeViewer = () => {
    const v = { params: mergeParams({ quality: 'default' }, { medium: { density: { ...structuredClone(NODE_DEFAULTS.medium.density), advection: [10, 0, 0] } } }), errors: [],
      controls: { target: { fromArray: (a) => { v.target = a; } }, update() {}, reset() { v.target = 'lesson view'; } },
      windPatch: () => ({ medium: { density: { advection: [3, 0, 4] } } }) };
    v.update = (patch) => { const next = mergeParams(v.params, patch), r = validateCloudParams(next); if (!r.ok) { v.errors.push(...r.errors); return false; } v.params = next; return true; };
    return v;
  };
  it('the cumulus replaces the weather density whole (no weather key left), turns the view to it, and the sky comes back under the current wind', () => {
    const v = fakeViewer(), weather = v.params.medium.density;
    expect(showScene(v, 'one cumulus (a 32³ grid, 1.6 km)')).toBe(true);
    expect(v.errors).toEqual([]);
    expect(Object.keys(v.params.medium.density).sort()).toEqual(['boundsMax', 'boundsMin', 'data', 'dims', 'kind']);
    expect(v.target).toEqual(CUMULUS.centre);
    expect(showScene(v, 'the sky (weather layers)')).toBe(true);
    expect(v.errors).toEqual([]);
    expect(v.params.medium.density).toEqual({ ...weather, advection: [3, 0, 4] });
    expect(v.target).toBe('lesson view');
  });
  it('an unknown scene is refused by name', () => {
    expect(() => showScene(fakeViewer(), 'two cumuli')).toThrow(/scene: must be one of/);
  });
  it('the cumulus density lies in [0, 1], is empty on every face of its box (the field ends inside) and fills 5–30 % of it', () => {
    const g = cumulusDensity(), n = g.dims[0];
    let filled = 0, onFace = 0;
    for (let k = 0; k < n; k++) for (let j = 0; j < n; j++) for (let i = 0; i < n; i++) {
      const x = g.data[i + n * (j + n * k)];
      expect(x >= 0 && x <= 1).toBe(true);
      if (x > 0) filled++;
      if (x > 0 && [i, j, k].some((c) => c === 0 || c === n - 1)) onFace++;
    }
    expect(onFace).toBe(0);
    expect(filled / n ** 3).toBeGreaterThan(0.05);
    expect(filled / n ** 3).toBeLessThan(0.3);
  });
});
