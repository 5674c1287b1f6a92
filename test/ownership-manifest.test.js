import { describe, it, expect } from 'vitest';
import { mkdtempSync, mkdirSync, writeFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { createHash } from 'node:crypto';
import { PerspectiveCamera } from 'three/webgpu';
import { OWNERSHIP, checkOwnership, checkLiveResources, REQUIRED_RESOURCES } from '../examples/webgpu-weather-volume-clouds/ownership.js';
import { RESOURCES } from '../examples/webgpu-weather-volume-clouds/resources.js';
import { clouds } from '../examples/webgpu-weather-volume-clouds/CloudsNode.js';
import { checkAssetManifest } from '../examples/webgpu-weather-volume-clouds/manifest.js';
import { runValidation } from '../examples/webgpu-weather-volume-clouds/validation.js';

const sha = (bytes) => createHash('sha256').update(bytes).digest('hex');

describe('ownership', () => {
  it('OWNERSHIP is the resource registry and covers every required resource once', () => {
    const r = checkOwnership(OWNERSHIP);
    expect(r.errors).toEqual([]);
    expect(r.ok).toBe(true);
    expect(OWNERSHIP.map((d) => d.resource).sort()).toEqual([...REQUIRED_RESOURCES].sort());
    const byRes = Object.fromEntries(OWNERSHIP.map((d) => [d.resource, d]));
    for (const [name, d] of Object.entries(RESOURCES)) expect(byRes[name]).toEqual({ resource: name, owner: d.owner, module: d.module, note: d.note });
    expect(byRes.toneMapping.owner).toMatch(/the app/);
    expect(byRes.cloudRadiance).toMatchObject({ owner: 'CloudsNode', module: 'CloudsNode.js' });
    expect(byRes.history.owner).toBe('CloudHistory');
    expect(byRes.historyAux.owner).toBe('CloudHistory');
    expect(byRes.shadowCascade.owner).toBe('CloudShadowMap');
    expect(byRes.macrocellGrid.owner).toBe('MacrocellGrid');
  });

  it('a built node allocates only registered textures, by their declared owners, in their declared formats', () => {
    const camera = new PerspectiveCamera(60, 2, 1, 1e4);
    const full = clouds(null, camera, { quality: 'high', shadow: { mode: 'map' }, march: { emptySpaceSkipping: 'macrocells' }, debug: { counters: true } });
    full.setSize(64, 32);
    const live = full.resources();
    // clouds() runs the high tier's sparse route at ½ (TIER_TEMPORAL): a 32×16 march lattice, full-resolution history (two of each);
    // shadow.mode "map" over the high tier's shadow section (TIER_SHADOW): three cascades.
    expect(live.map((r) => r.name).sort()).toEqual(['blueNoise', 'cloudCounters', 'cloudRadiance', 'cloudSampleDepth', 'detailNoise', 'history', 'history', 'historyAux', 'historyAux',
      'macrocellGrid', 'shadowCascade', 'shadowCascade', 'shadowCascade', 'shapeNoise', 'weatherMap']);
    expect(checkLiveResources(live)).toEqual({ ok: true, errors: [] });
    expect(live.find((r) => r.name === 'cloudRadiance')).toMatchObject({ size: [32, 16], bytes: 32 * 16 * 8, format: 'rgba16float' });
    expect(live.find((r) => r.name === 'history')).toMatchObject({ size: [64, 32], bytes: 64 * 32 * 8, format: 'rgba16float' });
    // a texture the registry does not know, one made in the wrong format, or bytes that do not follow from the size, fail
    const bad = checkLiveResources([...live, { ...live[0], name: 'mystery' }, { ...live[0], format: 'rgba32float' }, { ...live[0], bytes: 1 }]);
    expect(bad.errors.map((e) => e.code)).toEqual(['unregistered', 'wrong-format', 'size-mismatch']);
    full.dispose();
  });

  it('a resource with two owners fails with duplicate-owner', () => {
    const r = checkOwnership([...OWNERSHIP, { resource: 'toneMapping', owner: 'CloudsNode', module: 'x.js', note: '' }]);
    expect(r.ok).toBe(false);
    expect(r.errors).toEqual([expect.objectContaining({ path: `[${OWNERSHIP.length}].resource`, code: 'duplicate-owner' })]);
  });

  it('missing resource, empty owner, non-array fail', () => {
    const missing = checkOwnership(OWNERSHIP.filter((d) => d.resource !== 'history'));
    expect(missing.errors).toEqual([expect.objectContaining({ path: 'history', code: 'missing' })]);
    const empty = checkOwnership(OWNERSHIP.map((d, i) => (i === 0 ? { ...d, owner: ' ' } : d)));
    expect(empty.errors).toEqual([expect.objectContaining({ path: '[0].owner', code: 'required' })]);
    expect(checkOwnership(null).ok).toBe(false);
    for (const e of [...missing.errors, ...empty.errors]) expect(e.message.startsWith(e.path)).toBe(true);
  });
});

describe('asset manifest', () => {
  const bytes = new Uint8Array(4 * 2 * 3 * 4).map((_, i) => i & 255);
  const good = () => ({
    schemaVersion: 1,
    assets: [
      {
        id: 'tiny',
        file: 'validation/fixtures/tiny.f32',
        recipe: 'gaussian-blob-v1 sigma=0.25',
        seed: 1,
        dims: [2, 3, 4],
        format: 'r32float',
        type: 'float32-le',
        channels: { r: 'density rho (dimensionless)' },
        layout: 'x fastest, then y, then z',
        wrap: 'clamp-to-edge',
        filter: 'linear',
        mipmaps: 'none',
        bytes: 96,
        sha256: sha(bytes),
      },
    ],
  });
  const io = { readFile: (f) => (f === 'validation/fixtures/tiny.f32' ? bytes : null), sha256: sha };

  const expectFail = (r, path, code) => {
    expect(r.ok).toBe(false);
    expect(r.errors.map((e) => [e.path, e.code])).toContainEqual([path, code]);
    for (const e of r.errors) expect(e.message.startsWith(e.path)).toBe(true);
  };

  it('a good manifest passes, with and without file checks', () => {
    expect(checkAssetManifest(good())).toEqual({ ok: true, errors: [], warnings: [] });
    expect(checkAssetManifest(good(), io).errors).toEqual([]);
  });

  it('wrong bytes fails', () => {
    const m = good();
    m.assets[0].bytes = 95;
    expectFail(checkAssetManifest(m), 'assets[0].bytes', 'bytes-mismatch');
    const m2 = good();
    m2.assets[0].format = 'rgba16float';
    m2.assets[0].type = 'float16-le';
    m2.assets[0].channels = { r: 'a', g: 'b' };
    expectFail(checkAssetManifest(m2), 'assets[0].bytes', 'bytes-mismatch');
  });

  it('bad sha fails (format and content)', () => {
    const m = good();
    m.assets[0].sha256 = 'abc';
    expectFail(checkAssetManifest(m), 'assets[0].sha256', 'bad-sha256');
    const m2 = good();
    m2.assets[0].sha256 = '0'.repeat(64);
    expect(checkAssetManifest(m2).ok).toBe(true);
    expectFail(checkAssetManifest(m2, io), 'assets[0].sha256', 'sha256-mismatch');
  });

  it("mipmaps 'auto' fails", () => {
    const m = good();
    m.assets[0].mipmaps = 'auto';
    expectFail(checkAssetManifest(m), 'assets[0].mipmaps', 'bad-enum');
  });

  it('missing fields, duplicate ids, missing files, bad version fail', () => {
    const m = good();
    delete m.assets[0].recipe;
    m.assets.push({ ...good().assets[0], file: 'nope.f32' });
    m.schemaVersion = 2;
    const r = checkAssetManifest(m, io);
    expectFail(r, 'assets[0].recipe', 'required');
    expectFail(r, 'assets[1].id', 'duplicate-id');
    expectFail(r, 'assets[1].file', 'missing-file');
    expectFail(r, 'schemaVersion', 'bad-version');
    expect(checkAssetManifest('x').ok).toBe(false);
    expect(checkAssetManifest({ schemaVersion: 1 }).errors[0]).toMatchObject({ path: 'assets', code: 'required' });
  });

  it('size on disk must match bytes', () => {
    const r = checkAssetManifest(good(), { readFile: () => bytes.subarray(0, 8), sha256: sha });
    expectFail(r, 'assets[0].bytes', 'size-mismatch');
  });
});

describe('validation CLI (runValidation)', () => {
  it('checks configs, grid files, manifest and ownership under a root', () => {
    const root = mkdtempSync(join(tmpdir(), 'clouds-validation-'));
    try {
      const ex = join(root, 'examples', 'webgpu-weather-volume-clouds');
      const fx = join(root, 'validation', 'fixtures');
      mkdirSync(ex, { recursive: true });
      mkdirSync(fx, { recursive: true });
      mkdirSync(join(root, 'lessons', '01-beer-lambert'), { recursive: true });
      const grid = new Uint8Array(4 * 2 * 2 * 2);
      writeFileSync(join(fx, 'blob.f32'), grid);
      const cfg = (density) => ({
        camera: { position: [0, -10, 0], target: [0, 0, 0], fovYDeg: 30, width: 8, height: 8, near: 0.1, far: 100 },
        sun: { directionToSun: [0, 0, 1], irradiance: 1 },
        medium: { density, betaS: 0.01, betaA: 0 },
      });
      const box = [-1, -1, -1];
      writeFileSync(join(fx, 'good.json'), JSON.stringify(cfg({ kind: 'grid', file: 'blob.f32', dims: [2, 2, 2], boundsMin: box, boundsMax: [1, 1, 1] })));
      writeFileSync(join(fx, 'wrongsize.json'), JSON.stringify(cfg({ kind: 'grid', file: 'blob.f32', dims: [2, 2, 3], boundsMin: box, boundsMax: [1, 1, 1] })));
      writeFileSync(join(fx, 'not-a-config.json'), JSON.stringify({ hello: 1 }));
      writeFileSync(join(root, 'lessons', '01-beer-lambert', 'scene.json'), JSON.stringify(cfg({ kind: 'box', boundsMin: box, boundsMax: [1, 1, -2] })));
      writeFileSync(
        join(ex, 'assets.manifest.json'),
        JSON.stringify({
          schemaVersion: 1,
          assets: [
            {
              id: 'blob', file: 'validation/fixtures/blob.f32', recipe: 'zeros', seed: 0, dims: [2, 2, 2], format: 'r32float', type: 'float32-le',
              channels: { r: 'density' }, layout: 'x fastest, then y, then z', wrap: 'clamp-to-edge', filter: 'linear', mipmaps: 'none', bytes: 32, sha256: sha(grid),
            },
          ],
        }),
      );
      const t0 = performance.now();
      const r = runValidation({ root });
      expect(performance.now() - t0).toBeLessThan(2000);
      expect(r.checked).toBe(5); // 3 configs + manifest + ownership
      expect(r.failed).toBe(2);
      expect(r.lines).toContain('ok   validation/fixtures/good.json');
      expect(r.lines).toContain('FAIL validation/fixtures/wrongsize.json');
      expect(r.lines).toContain('FAIL lessons/01-beer-lambert/scene.json');
      expect(r.lines).toContain('ok   examples/webgpu-weather-volume-clouds/assets.manifest.json');
      expect(r.lines.some((l) => l.includes('not-a-config'))).toBe(false);
      expect(r.lines.at(-1)).toBe('validation: 5 checked, 2 failed');
    } finally {
      rmSync(root, { recursive: true, force: true });
    }
  });
});
