// The shipped weather fixtures: the .f32 maps are regenerable from their recipe, the coverage
// series has the stated coverage, every weather-*.json loads cleanly, and the render CLI rejects bad
// weather input with exit 2, the offending field path, and nothing written.
import { describe, it, expect } from 'vitest';
import { spawnSync } from 'node:child_process';
import { mkdtempSync, writeFileSync, existsSync, readFileSync, readdirSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { WEATHER_MAPS, makeWeatherMap } from '../validation/fixtures/weather-maps.js';
import { loadConfigFile } from '../validation/fixtures.js';

const FIXTURES = fileURLToPath(new URL('../validation/fixtures/', import.meta.url));
const CLI = fileURLToPath(new URL('../validation/render-cli.js', import.meta.url));
const run = (...args) => spawnSync(process.execPath, [CLI, ...args], { encoding: 'utf8' });

describe('weather map fixtures', () => {
  it('every weather-*.f32 on disk has a recipe in WEATHER_MAPS', () => {
    const onDisk = readdirSync(FIXTURES).filter((f) => /^weather-.*\.f32$/.test(f)).sort();
    expect(onDisk).toEqual(Object.keys(WEATHER_MAPS).sort());
  });

  for (const [name, r] of Object.entries(WEATHER_MAPS)) {
    it(`${name} is byte-identical to makeWeatherMap(${r.size}, …)`, () => {
      const disk = readFileSync(join(FIXTURES, name));
      const regen = Buffer.from(makeWeatherMap(r.size, r.channels, r.algorithm).buffer);
      expect(disk.byteLength).toBe(16 * r.size * r.size);
      expect(Buffer.compare(disk, regen)).toBe(0);
    });
  }

  for (const pct of [10, 30, 60, 90]) {
    it(`weather-coverage-${pct}.f32 has ${pct}% ± 2% of texels with r > 0 (and the other channels empty)`, () => {
      const b = readFileSync(join(FIXTURES, `weather-coverage-${pct}.f32`));
      const m = new Float32Array(b.buffer, b.byteOffset, b.byteLength / 4);
      let covered = 0, others = 0;
      for (let i = 0; i < m.length; i += 4) {
        if (m[i] > 0) covered++;
        if (m[i + 1] !== 0 || m[i + 2] !== 0 || m[i + 3] !== 0) others++;
        expect(m[i] >= 0 && m[i] <= 1).toBe(true);
      }
      expect(Math.abs(covered / (m.length / 4) - pct / 100)).toBeLessThanOrEqual(0.02);
      expect(others).toBe(0);
    });
  }
});

describe('weather config fixtures', () => {
  const jsons = readdirSync(FIXTURES).filter((f) => /^weather-.*\.json$/.test(f)).sort();

  it('there are weather config fixtures, including the coverage series', () => {
    for (const pct of [10, 30, 60, 90]) expect(jsons).toContain(`weather-coverage-${pct}.json`);
  });

  for (const f of jsons) {
    it(`${f} loads (path relative to the repo root) with no warnings`, () => {
      const fx = loadConfigFile(`validation/fixtures/${f}`);
      expect(fx.warnings).toEqual([]);
      expect(fx.id).toBe(f.replace(/\.json$/, ''));
      expect(fx.config.medium.density.kind).toBe('weather');
      const [nx, ny] = fx.config.medium.density.weatherMap.size;
      expect(fx.weatherMap).toBeInstanceOf(Float32Array);
      expect(fx.weatherMap.length).toBe(4 * nx * ny);
    });
  }

  it('the coverage fixtures differ only in their weather-map file', () => {
    const strip = (f) => {
      const raw = JSON.parse(readFileSync(join(FIXTURES, f), 'utf8'));
      expect(raw.medium.density.weatherMap.file).toBe(f.replace(/\.json$/, '.f32'));
      delete raw.medium.density.weatherMap.file;
      return raw;
    };
    const ref = strip('weather-coverage-10.json');
    for (const pct of [30, 60, 90]) expect(strip(`weather-coverage-${pct}.json`)).toEqual(ref);
    // and the normalized configs likewise
    const norm = (pct) => {
      const c = structuredClone(loadConfigFile(`validation/fixtures/weather-coverage-${pct}.json`).config);
      expect(c.medium.density.weatherMap.file.endsWith(`weather-coverage-${pct}.f32`)).toBe(true);
      delete c.medium.density.weatherMap.file;
      return c;
    };
    const n10 = norm(10);
    for (const pct of [30, 60, 90]) expect(norm(pct)).toEqual(n10);
  });
});

describe('render CLI: bad weather input exits 2, names the field, writes nothing', () => {
  const dir = mkdtempSync(join(tmpdir(), 'cli-weather-'));
  const good = JSON.parse(readFileSync(join(FIXTURES, 'weather-below.json'), 'utf8'));
  const mapBytes = readFileSync(join(FIXTURES, good.medium.density.weatherMap.file));
  writeFileSync(join(dir, 'good.f32'), mapBytes);

  /** Writes a modified config next to its map files in `dir`, runs the CLI, returns the result. */
  function runBad(name, edit) {
    const c = structuredClone(good);
    c.medium.density.weatherMap.file = 'good.f32';
    edit(c);
    const file = join(dir, `${name}.json`);
    writeFileSync(file, JSON.stringify(c));
    const out = join(dir, `out-${name}`);
    const r = run(file, '--out', out);
    return { ...r, wrote: existsSync(out) };
  }

  it('control: the unmodified config copied next to its map loads cleanly (so each failure below is the edit)', () => {
    const c = structuredClone(good);
    c.medium.density.weatherMap.file = 'good.f32';
    const file = join(dir, 'control.json');
    writeFileSync(file, JSON.stringify(c));
    const fx = loadConfigFile(file);
    expect(fx.warnings).toEqual([]);
    expect(Buffer.compare(Buffer.from(fx.gridBytes), mapBytes)).toBe(0);
  });

  it('(a) a weather map file of the wrong byte size', () => {
    writeFileSync(join(dir, 'truncated.f32'), mapBytes.subarray(0, mapBytes.byteLength - 16));
    const r = runBad('truncated', (c) => { c.medium.density.weatherMap.file = 'truncated.f32'; });
    expect(r.status).toBe(2);
    expect(r.stderr).toContain('medium.density.weatherMap.file:');
    expect(r.wrote).toBe(false);
  });

  it('(b) a weather-map value outside [0, 1]', () => {
    const bad = new Float32Array(mapBytes.buffer.slice(mapBytes.byteOffset, mapBytes.byteOffset + mapBytes.byteLength));
    bad[4 * 100 + 1] = 1.5;
    writeFileSync(join(dir, 'outofrange.f32'), Buffer.from(bad.buffer));
    const r = runBad('outofrange', (c) => { c.medium.density.weatherMap.file = 'outofrange.f32'; });
    expect(r.status).toBe(2);
    expect(r.stderr).toContain('medium.density.weatherMap.file:');
    expect(r.wrote).toBe(false);
  });

  it('(b′) a negative weather-map value', () => {
    const bad = new Float32Array(mapBytes.buffer.slice(mapBytes.byteOffset, mapBytes.byteOffset + mapBytes.byteLength));
    bad[0] = -0.25;
    writeFileSync(join(dir, 'negative.f32'), Buffer.from(bad.buffer));
    const r = runBad('negative', (c) => { c.medium.density.weatherMap.file = 'negative.f32'; });
    expect(r.status).toBe(2);
    expect(r.stderr).toContain('medium.density.weatherMap.file:');
    expect(r.wrote).toBe(false);
  });

  it('(c) format "rgba8unorm"', () => {
    const r = runBad('format', (c) => { c.medium.density.weatherMap.format = 'rgba8unorm'; });
    expect(r.status).toBe(2);
    expect(r.stderr).toContain('medium.density.weatherMap.format:');
    expect(r.wrote).toBe(false);
  });

  it('(d) overlapping layers', () => {
    const r = runBad('overlap', (c) => {
      c.medium.density.layers.push({ ...structuredClone(c.medium.density.layers[0]), channel: 'g', base: 2000, top: 2600 });
    });
    expect(r.status).toBe(2);
    expect(r.stderr).toContain('medium.density.layers[1].base:');
    expect(r.wrote).toBe(false);
  });

  it('(e) a negative shapeScale', () => {
    const r = runBad('shapescale', (c) => { c.medium.density.layers[0].shapeScale = -3000; });
    expect(r.status).toBe(2);
    expect(r.stderr).toContain('medium.density.layers[0].shapeScale:');
    expect(r.wrote).toBe(false);
  });

  it('a missing weather map file is a field error too', () => {
    const r = runBad('missing', (c) => { c.medium.density.weatherMap.file = 'does-not-exist.f32'; });
    expect(r.status).toBe(2);
    expect(r.stderr).toContain('medium.density.weatherMap.file:');
    expect(r.wrote).toBe(false);
  });
});
