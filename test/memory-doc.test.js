// references/memory-and-bandwidth.md is generated (npm run memory); this fails when it is stale.
import { describe, it, expect } from 'vitest';
import { readFileSync } from 'node:fs';
import { memoryDocument, memoryRows } from '../validation/memory.js';
import { loadConfigFile } from '../validation/fixtures.js';
import { validateCloudConfig } from '../examples/webgpu-weather-volume-clouds/config/index.js';

describe('memory and bandwidth table', () => {
  it('the committed document is what `npm run memory` generates', () => {
    const committed = readFileSync(new URL('../references/memory-and-bandwidth.md', import.meta.url), 'utf8');
    expect(committed).toBe(memoryDocument().md);
  });
  it('reference radiance is float32, real-time radiance half float; the host depth is depth32float', () => {
    const { config } = loadConfigFile('validation/fixtures/weather-below.json');
    const m = memoryRows(config, 480, 270, 1920, 1080);
    expect(config.quality).toBe('reference');
    expect(m.rows.find((r) => r.name.startsWith('cloudRadiance'))).toMatchObject({ name: 'cloudRadianceReference', format: 'rgba32float', bytes: 480 * 270 * 16 });
    expect(m.rows.find((r) => r.name === 'scene pass depth').bytes).toBe(1920 * 1080 * 4);
    const rt = memoryRows(validateCloudConfig({ ...structuredClone(config), quality: 'default', march: {}, lighting: {} }).normalized, 480, 270);
    expect(rt.rows.find((r) => r.name.startsWith('cloudRadiance'))).toMatchObject({ name: 'cloudRadiance', format: 'rgba16float', bytes: 480 * 270 * 8 });
    // the rows are what the node allocates: a route with macrocells lists the grid, one without does not
    expect(m.rows.some((r) => r.name === 'macrocells')).toBe(false);
  });
});

describe('what clouds() allocates per tier (memory-and-bandwidth.md, its per-tier sections)', () => {
  it('follows TIER_TEMPORAL and TIER_SHADOW: ultra ½ and three 256² cascades, default ¼ with two 128², both with Keys\' cubic', async () => {
    const { nodeTierRows } = await import('../validation/memory.js');
    const { TIER_SHADOW } = await import('../examples/webgpu-weather-volume-clouds/config/index.js');
    const ultra = nodeTierRows('ultra', 1920, 1080), dflt = nodeTierRows('default', 1920, 1080);
    const cascades = (m) => m.rows.filter((r) => r.name.startsWith('cloudShadowCascade'));
    expect(cascades(ultra).map((r) => r.size)).toEqual(Array(TIER_SHADOW.ultra.cascades).fill('256×256×32'));
    expect(cascades(dflt).map((r) => r.size)).toEqual(['128×128×32', '128×128×32']);
    expect(ultra.rows.find((r) => r.name === 'cloudRadiance').size).toBe('960×540');
    expect(dflt.rows.find((r) => r.name === 'cloudRadiance').size).toBe('480×270');
    // Keys' cubic (every tier) reads 6×6 history taps (796 B per pixel); Catmull–Rom's 4×4 read 476 B
    expect(ultra.perDispatch.find((p) => p.pass.startsWith('resolve: reads')).pass).toContain('796 B');
    expect(dflt.perDispatch.find((p) => p.pass.startsWith('resolve: reads')).pass).toContain('796 B');
    const catmullRom = nodeTierRows('default', 1920, 1080, { temporal: { historyFilter: 'catmullRom' } });
    expect(catmullRom.perDispatch.find((p) => p.pass.startsWith('resolve: reads')).pass).toContain('476 B');
    // the default node skips by altitude intervals: no macrocell grid
    expect(dflt.rows.some((r) => r.name === 'macrocellGrid')).toBe(false);
  });
});
