// references/memory-and-bandwidth.md is generated (npm run memory); this fails when it is stale.
import { describe, it, expect } from 'vitest';
import { readFileSync } from 'node:fs';
import { memoryDocument, memoryRows } from '../validation/memory.js';
import { loadConfigFile } from '../validation/fixtures.js';

describe('memory and bandwidth table', () => {
  it('the committed document is what `npm run memory` generates', () => {
    const committed = readFileSync(new URL('../references/memory-and-bandwidth.md', import.meta.url), 'utf8');
    expect(committed).toBe(memoryDocument().md);
  });
  it('bytes follow from formats and sizes (quarter-linear 1920×1080 rgba16float = 480·270·8)', () => {
    const { config } = loadConfigFile('validation/fixtures/weather-below.json');
    const m = memoryRows(config, 480, 270, 1920, 1080);
    expect(m.rows.find((r) => r.name.startsWith('cloudRadiance')).bytes).toBe(480 * 270 * 8);
    expect(m.rows.find((r) => r.name === 'scene pass depth').bytes).toBe(1920 * 1080 * 4);
    // the rows are what the node allocates: a route with macrocells lists the grid, one without does not
    expect(m.rows.some((r) => r.name === 'macrocells')).toBe(false);
  });
});
