// The render CLI's data files are refused with the same value test clouds() applies to an app's arrays
// (config/dataValues.js): a density that is NaN, ±Inf or negative, a coverage outside [0, 1].
import { describe, it, expect } from 'vitest';
import { mkdtempSync, writeFileSync, readFileSync, copyFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { loadConfigObject, ConfigError } from '../validation/fixtures.js';

const FIXTURES = new URL('../validation/fixtures/', import.meta.url).pathname;
const fixture = (name) => JSON.parse(readFileSync(join(FIXTURES, name), 'utf8'));

/** Load `raw` from a temp folder holding its data file with one value changed (null: unchanged). */
function loadWith(raw, file, index, value) {
  const dir = mkdtempSync(join(tmpdir(), 'fixture-data-'));
  copyFileSync(join(FIXTURES, file), join(dir, file));
  if (index !== null) {
    const f = new Float32Array(readFileSync(join(dir, file)).buffer.slice(0));
    f[index] = value;
    writeFileSync(join(dir, file), Buffer.from(f.buffer));
  }
  try { return { ok: loadConfigObject(raw, dir, 'probe') }; } catch (e) { return { error: e }; }
}

describe('render CLI data files', () => {
  it('a grid: NaN, +Inf and a negative density refused at medium.density.file with the index; the shipped file and ρ = 100 accepted', () => {
    const blob = fixture('blob.json'), file = blob.medium.density.file;
    expect(loadWith(blob, file, null).ok.grid.length).toBe(32 ** 3);
    expect(loadWith(blob, file, 7, 100).ok).toBeTruthy();
    for (const v of [NaN, Infinity, -1e-3]) {
      const { error } = loadWith(blob, file, 4097, v);
      expect(error).toBeInstanceOf(ConfigError);
      expect(error.errors[0]).toMatchObject({ path: 'medium.density.file', code: 'bad-value' });
      expect(error.errors[0].message).toContain('index 4097');
    }
  });

  it('a weather map: NaN, 1.5 and −0.1 refused at medium.density.weatherMap.file with the texel and channel; 1 accepted', () => {
    const below = fixture('weather-below.json'), file = below.medium.density.weatherMap.file;
    expect(loadWith(below, file, 9, 1).ok).toBeTruthy();
    for (const v of [NaN, 1.5, -0.1]) {
      const { error } = loadWith(below, file, 4 * 10 + 2, v);
      expect(error).toBeInstanceOf(ConfigError);
      expect(error.errors[0]).toMatchObject({ path: 'medium.density.weatherMap.file', code: 'bad-value' });
      expect(error.errors[0].message).toContain('texel 10 channel b');
    }
  });
});
