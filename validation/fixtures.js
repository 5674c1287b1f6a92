// Loading shipped render-CLI configs: validate, resolve the grid file, read it.
import { readFileSync } from 'node:fs';
import { dirname, resolve, basename } from 'node:path';
import { validateCloudConfig } from '../examples/webgpu-weather-volume-clouds/config/index.js';
import { REPO_ROOT } from './harness.js';
import { proceduralWeatherMap } from '../examples/webgpu-weather-volume-clouds/noise/weatherMap.js';
import { firstBadValue, isDensity, isCoverage } from '../examples/webgpu-weather-volume-clouds/config/dataValues.js';

export class ConfigError extends Error {
  constructor(errors) { super(errors.map((e) => e.message).join('\n')); this.errors = errors; }
}

/**
 * @param {string} file path of a render-CLI config (relative to the repo root or absolute)
 * @returns {{ id: string, raw: object, config: object, grid: Float32Array|null, gridBytes: Uint8Array|null, weatherMap: Float32Array|null, warnings: object[] }}
 *   gridBytes holds the bytes of whichever data file the config names (grid or weather map), for hashing
 */
export function loadConfigFile(file) {
  const path = resolve(REPO_ROOT, file);
  let raw;
  try { raw = JSON.parse(readFileSync(path, 'utf8')); } catch (e) {
    throw new ConfigError([{ path: '(file)', code: 'unreadable', message: `(file): cannot read ${file} as JSON: ${e.message}` }]);
  }
  return loadConfigObject(raw, dirname(path), basename(path).replace(/\.json$/, ''));
}

export function loadConfigObject(raw, baseDir, id) {
  const r = validateCloudConfig(raw, { baseDir });
  if (!r.ok) throw new ConfigError(r.errors);
  const config = r.normalized;
  let grid = null, gridBytes = null;
  if (config.medium.density.kind === 'grid') {
    const { file, dims } = config.medium.density;
    try { gridBytes = new Uint8Array(readFileSync(file)); } catch {
      throw new ConfigError([{ path: 'medium.density.file', code: 'missing-file', message: `medium.density.file: cannot read ${file}` }]);
    }
    const expected = 4 * dims[0] * dims[1] * dims[2];
    if (gridBytes.byteLength !== expected) {
      throw new ConfigError([{ path: 'medium.density.file', code: 'bad-size',
        message: `medium.density.file: ${file} has ${gridBytes.byteLength} bytes; dims ${dims.join('×')} of float32 need ${expected}` }]);
    }
    grid = new Float32Array(gridBytes.slice().buffer);
    // The same test clouds() applies to an app's array (config/dataValues.js).
    const i = firstBadValue(grid, 'density', isDensity);
    if (i >= 0) {
      throw new ConfigError([{ path: 'medium.density.file', code: 'bad-value',
        message: `medium.density.file: value ${grid[i]} at index ${i} is not a finite non-negative density` }]);
    }
  }
  let weatherMap = null;
  if (config.medium.density.kind === 'weather' && config.medium.density.weatherMap.procedural) {
    // A procedural map is generated here exactly as clouds() generates it (noise/weatherMap.js).
    const { procedural, size } = config.medium.density.weatherMap;
    weatherMap = proceduralWeatherMap(procedural, size);
    gridBytes = new Uint8Array(weatherMap.buffer.slice(0));
  } else if (config.medium.density.kind === 'weather') {
    const { file, size } = config.medium.density.weatherMap;
    let bytes;
    try { bytes = new Uint8Array(readFileSync(file)); } catch {
      throw new ConfigError([{ path: 'medium.density.weatherMap.file', code: 'missing-file', message: `medium.density.weatherMap.file: cannot read ${file}` }]);
    }
    const expected = 16 * size[0] * size[1];
    if (bytes.byteLength !== expected) {
      throw new ConfigError([{ path: 'medium.density.weatherMap.file', code: 'bad-size',
        message: `medium.density.weatherMap.file: ${file} has ${bytes.byteLength} bytes; an rgba32float map of ${size.join('×')} needs ${expected}` }]);
    }
    weatherMap = new Float32Array(bytes.slice().buffer);
    const i = firstBadValue(weatherMap, 'coverage', isCoverage);
    if (i >= 0) {
      throw new ConfigError([{ path: 'medium.density.weatherMap.file', code: 'bad-value',
        message: `medium.density.weatherMap.file: value ${weatherMap[i]} at texel ${i >> 2} channel ${'rgba'[i & 3]} is not a coverage in [0, 1]` }]);
    }
    gridBytes = bytes;
  }
  return { id, raw, config, grid, gridBytes, weatherMap, warnings: r.warnings };
}
