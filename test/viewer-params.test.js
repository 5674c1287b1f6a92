// The viewers' params patches: objects merge, values replace, UNSET removes a key so the node's own
// default (the tier's shadow) applies again — lesson 10's product switch relies on it.
import { describe, it, expect } from 'vitest';
import { mergeParams, UNSET } from '../examples/viewer/viewer.js';
import { TIER_SHADOW } from '../examples/webgpu-weather-volume-clouds/config/index.js';
import { withNodeDefaults } from '../examples/webgpu-weather-volume-clouds/config/rules.js';
import { sunRoute } from '../lessons/10-error-bounded-tiers/viewer.js';

describe('mergeParams', () => {
  it('merges objects, replaces arrays and values, keeps what the patch leaves undefined', () => {
    expect(mergeParams({ a: { b: 1, c: [1, 2] }, d: 2 }, { a: { c: [3] }, d: undefined })).toEqual({ a: { b: 1, c: [3] }, d: 2 });
  });
  it('UNSET removes the key', () => {
    const p = mergeParams({ quality: 'ultra', shadow: { mode: 'march' } }, { shadow: UNSET });
    expect('shadow' in p).toBe(false);
  });
  it('lesson 10: the product switch turned back on gives ultra its own three-cascade shadow', () => {
    let p = mergeParams({ quality: 'ultra' }, sunRoute(false));
    expect(withNodeDefaults(p).shadow).toEqual({ mode: 'march' });
    p = mergeParams(p, sunRoute(true));
    expect(withNodeDefaults(p).shadow).toEqual(TIER_SHADOW.ultra);
    expect(withNodeDefaults(mergeParams(p, { quality: 'reduced' })).shadow).toEqual(TIER_SHADOW.reduced);
  });
});
