// Cloud shapes by type: every layer preset integrates to its declared column optical depth (through
// the CPU density itself, not the formula that set densityScale); the procedural weather generator is
// deterministic and tileable, and its cloud-type field is uniform; a layer reading its type from the
// map gets it per texel; the sky presets validate; bad input names its field.
import { describe, it, expect } from 'vitest';
import { readFileSync } from 'node:fs';
import { createHash } from 'node:crypto';
import { fileURLToPath } from 'node:url';
import { validateCloudParams, LAYER_PRESETS, CLOUD_PRESETS } from '../examples/webgpu-weather-volume-clouds/config/index.js';
import { LAYER_PRESET_OPTICAL_DEPTH, PRESET_EXTINCTION } from '../examples/webgpu-weather-volume-clouds/config/presets.js';
import { makeWeatherMap, cloudTypeChannel, coverageChannel, perlinWorleyField } from '../examples/webgpu-weather-volume-clouds/noise/weatherMap.js';
import { weatherDensitySampler } from '../validation/reference/weather.js';
import { makeMsSlab } from '../validation/fixtures/make-ms-slab.js';

const flat = (n, v) => new Float32Array(n).fill(v);

/** A one-layer density with a constant, fully covered map and shape 1, detail 0: ρ is the layer's majorant column. */
function columnDensity(layer, betaS = PRESET_EXTINCTION) {
  const r = validateCloudParams({ medium: { betaS, betaA: 0, density: { kind: 'weather', shell: { kind: 'slab', up: 'z' },
    weatherMap: { data: flat(4 * 4 * 4, 1), size: [4, 4], extent: [1000, 1000] }, layers: [layer],
    noise: { shape: { size: 8 }, detail: { size: 8 } } } } });
  if (!r.ok) throw new Error(r.errors.map((e) => e.message).join('; '));
  const d = r.normalized.medium.density;
  return { L: d.layers[0], rho: weatherDensitySampler(d, { weatherMap: flat(4 * 4 * 4, 1), shape: flat(8 ** 3, 1), detail: flat(8 ** 3, 0) }) };
}

describe('layer presets: declared column optical depth', () => {
  for (const [name, tau] of Object.entries(LAYER_PRESET_OPTICAL_DEPTH)) {
    it(`${name}: βt·∫ρ dz over a fully covered column = ${tau}`, () => {
      const { L, rho } = columnDensity({ preset: name, channel: 'r' });
      const n = 20000, dz = (L.top - L.base) / n;
      let s = 0;
      for (let i = 0; i < n; i++) s += rho([0, 0, L.base + (i + 0.5) * dz]) * dz;
      expect(Math.abs(PRESET_EXTINCTION * s - tau) / tau).toBeLessThan(1e-4);
    });
  }

  it('a denser medium scales the optical depth in proportion (the preset fixes ρ, not τ)', () => {
    const { L, rho } = columnDensity({ preset: 'cumulus' }, 2 * PRESET_EXTINCTION);
    const n = 4000, dz = (L.top - L.base) / n;
    let s = 0;
    for (let i = 0; i < n; i++) s += rho([0, 0, L.base + (i + 0.5) * dz]) * dz;
    expect(2 * PRESET_EXTINCTION * s).toBeCloseTo(2 * LAYER_PRESET_OPTICAL_DEPTH.cumulus, 2);
  });

  it('a layer\'s own opticalDepth derives densityScale from the medium; giving both is an error naming the field', () => {
    const { L } = columnDensity({ preset: 'cumulus', opticalDepth: 20 }, 0.02);
    expect(L.densityScale).toBeCloseTo(LAYER_PRESETS.cumulus.densityScale, 6);   // half τ at half βt: the same ρ
    const bad = validateCloudParams({ medium: { density: { kind: 'weather', weatherMap: { procedural: {}, size: [16, 16], extent: [1e4, 1e4] },
      layers: [{ preset: 'cumulus', opticalDepth: 20, densityScale: 2 }] } } });
    expect(bad.ok).toBe(false);
    expect(bad.errors.map((e) => e.path)).toContain('medium.density.layers[0].opticalDepth');
  });
});

describe('procedural weather map (Perlin–Worley coverage, cloud-type channel)', () => {
  const hash = (a) => createHash('sha256').update(Buffer.from(a.buffer)).digest('hex');

  it('is deterministic from its seed, and another seed gives another map', () => {
    const a = makeWeatherMap(64, [{ seed: 5, coverage: 0.4 }, { seed: 6, type: true }, null, null]);
    expect(hash(a)).toBe(hash(makeWeatherMap(64, [{ seed: 5, coverage: 0.4 }, { seed: 6, type: true }, null, null])));
    expect(hash(a)).not.toBe(hash(makeWeatherMap(64, [{ seed: 7, coverage: 0.4 }, { seed: 6, type: true }, null, null])));
  });

  it('covers the requested fraction and stays in [0, 1]', () => {
    for (const q of [0.1, 0.4, 0.8]) {
      const c = coverageChannel(128, 3, q);
      const covered = c.filter((v) => v > 0).length / c.length;
      expect(Math.abs(covered - q)).toBeLessThan(0.01);
      expect(Math.min(...c)).toBeGreaterThanOrEqual(0); expect(Math.max(...c)).toBeLessThanOrEqual(1);
    }
  });

  /** Mean |Δ| across the wrap seam (last column → first, last row → first) over the mean |Δ| between inner neighbours. */
  const seamRatio = (f, n) => {
    let seam = 0, inner = 0;
    for (let j = 0; j < n; j++) { seam += Math.abs(f[n - 1 + n * j] - f[n * j]) + Math.abs(f[j + n * (n - 1)] - f[j]); for (let i = 0; i < n - 1; i++) inner += Math.abs(f[i + 1 + n * j] - f[i + n * j]) + Math.abs(f[j + n * (i + 1)] - f[j + n * i]); }
    return (seam / (2 * n)) / (inner / (2 * n * (n - 1)));
  };
  it('tiles: the step across the seam is like any step between neighbours; a crop of a larger map is caught', () => {
    const n = 64;
    for (const seed of [1, 2, 3]) {
      expect(seamRatio(perlinWorleyField(n, seed, 4, 4), n)).toBeLessThan(1.6);
      expect(seamRatio(cloudTypeChannel(n, seed), n)).toBeLessThan(1.6);
    }
    // Wrong variant: the top-left quarter of a 2n map with twice the cells is not periodic over n.
    const big = perlinWorleyField(2 * n, 1, 4, 8), crop = new Float64Array(n * n);
    for (let j = 0; j < n; j++) for (let i = 0; i < n; i++) crop[i + n * j] = big[i + 2 * n * j];
    expect(seamRatio(crop, n)).toBeGreaterThan(3);
  });

  it('the cloud-type channel is uniform on [0, 1] (its own ranks)', () => {
    const t = Float64Array.from(cloudTypeChannel(64, 9)).sort();
    for (const q of [0.1, 0.5, 0.9]) expect(t[Math.floor(q * t.length)]).toBeCloseTo(q, 1);
  });

  it('a layer with typeChannel takes its cloud type from that channel, per texel', () => {
    const n = 8, map = new Float32Array(n * n * 4);
    for (let i = 0; i < n * n; i++) { map[4 * i] = 0.6; map[4 * i + 3] = (i % n) < n / 2 ? 0 : 1; }
    const shape = new Float32Array(8 ** 3).map((_, i) => 0.3 + 0.6 * ((i * 7919) % 97) / 97);
    const density = (typeChannel, cloudType) => validateCloudParams({ medium: { density: { kind: 'weather', shell: { kind: 'slab', up: 'z' },
      weatherMap: { data: map, size: [n, n], extent: [800, 800] }, noise: { shape: { size: 8 }, detail: { size: 8 } },
      layers: [{ channel: 'r', base: 0, top: 100, shapeScale: 400, detailScale: 400, erosion: 0, ...(typeChannel ? { typeChannel } : { cloudType }) }] } } }).normalized.medium.density;
    const data = { weatherMap: map, shape, detail: flat(8 ** 3, 0) };
    const byMap = weatherDensitySampler(density('a'), data), strat = weatherDensitySampler(density(null, 0), data), cumu = weatherDensitySampler(density(null, 1), data);
    for (const [x, want] of [[150, strat], [650, cumu]]) for (const z of [30, 50, 70]) for (const y of [120, 430]) expect(byMap([x, y, z])).toBeCloseTo(want([x, y, z]), 12);
  });
});

describe('sky presets', () => {
  for (const [name, density] of Object.entries(CLOUD_PRESETS)) {
    it(`${name} validates as clouds() params`, () => {
      const r = validateCloudParams({ medium: { density: structuredClone(density) } });
      expect(r.errors).toEqual([]);
    });
  }
  it('a typeChannel the map does not generate is an error naming the field', () => {
    const d = structuredClone(CLOUD_PRESETS.cumulus);
    delete d.weatherMap.procedural.typeChannel;
    const r = validateCloudParams({ medium: { density: d } });
    expect(r.ok).toBe(false);
    expect(r.errors[0].path).toBe('medium.density.layers[0].typeChannel');
  });
});

describe('the multiple-scattering slab fixture', () => {
  it('is what make-ms-slab.js generates (the committed Mitsuba references were rendered from it)', () => {
    const disk = readFileSync(fileURLToPath(new URL('../validation/fixtures/ms-slab.f32', import.meta.url)));
    expect(Buffer.compare(disk, Buffer.from(makeMsSlab().buffer))).toBe(0);
  });
});

describe('normalized layers with a type channel or an optical depth re-validate', () => {
  it('the storm fixture normalizes idempotently (typeChannel, opticalDepth-derived densityScale)', async () => {
    const { validateCloudConfig, canonicalJSON } = await import('../examples/webgpu-weather-volume-clouds/config/index.js');
    const { readFileSync } = await import('node:fs');
    const raw = JSON.parse(readFileSync(new URL('../validation/fixtures/weather-storm.json', import.meta.url), 'utf8'));
    raw.medium.density.layers[1].opticalDepth = 8;
    delete raw.medium.density.layers[1].preset; Object.assign(raw.medium.density.layers[1], { shapeScale: 4000, detailScale: 600 });
    const opts = { baseDir: new URL('../validation/fixtures/', import.meta.url).pathname };
    const a = validateCloudConfig(raw, opts);
    expect(a.errors).toEqual([]);
    const b = validateCloudConfig(a.normalized, opts);
    expect(b.errors).toEqual([]);
    expect(canonicalJSON(b.normalized)).toBe(canonicalJSON(a.normalized));
    const wrong = structuredClone(a.normalized); wrong.medium.density.layers.find((l) => l.opticalDepth).densityScale *= 2;
    expect(validateCloudConfig(wrong, opts).errors.map((e) => e.code)).toContain('conflict');
  });
});
