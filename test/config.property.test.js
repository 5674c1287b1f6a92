import { describe, it, expect } from 'vitest';
import fc from 'fast-check';
import { validateCloudConfig } from '../examples/webgpu-weather-volume-clouds/config/index.js';

const PARAMS = { seed: 20261213, numRuns: 2000 };
// fast-check prints the seed and a shrunk counterexample on failure; long timeouts for slow CI.

// ---------------------------------------------------------------------------
// generator of VALID configs

const num = (min, max) => fc.double({ min, max, noNaN: true, noDefaultInfinity: true });

/** A vector with at least one component of magnitude >= 1 (never zero-length). */
const nonZeroVec = (range) =>
  fc
    .tuple(num(-range, range), num(-range, range), num(-range, range), fc.integer({ min: 0, max: 2 }), num(1, range), fc.boolean())
    .map(([x, y, z, axis, mag, neg]) => {
      const v = [x, y, z];
      v[axis] = neg ? -mag : mag;
      return v;
    });

const nonNegRgb = fc.oneof(num(0, 10), fc.tuple(num(0, 10), num(0, 10), num(0, 10)));

function cross(a, b) {
  return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
}
function unit(v) {
  const l = Math.hypot(...v);
  return v.map((x) => x / l);
}

const cameraArb = fc
  .record({
    position: fc.tuple(num(-1e5, 1e5), num(-1e5, 1e5), num(-1e5, 1e5)),
    offset: nonZeroVec(1e4),
    up: nonZeroVec(10),
    fov: fc.oneof(fc.record({ fovXDeg: num(0.01, 179.9) }), fc.record({ fovYDeg: num(0.01, 179.9) })),
    width: fc.integer({ min: 1, max: 4096 }),
    height: fc.integer({ min: 1, max: 4096 }),
    near: num(1e-3, 10),
    farScale: num(1.001, 1e6),
    omitUp: fc.boolean(),
  })
  .map(({ position, offset, up, fov, width, height, near, farScale, omitUp }) => {
    const target = position.map((p, i) => p + offset[i]);
    const view = unit(target.map((t, i) => t - position[i]));
    let u = omitUp ? [0, 0, 1] : up;
    if (Math.hypot(...cross(unit(u), view)) < 1e-3) {
      // replace a (nearly) parallel up with one perpendicular to the view direction
      const axis = Math.abs(view[0]) < 0.5 ? [1, 0, 0] : [0, 1, 0];
      u = cross(view, axis);
      omitUp = false;
    }
    const cam = { position, target, ...(omitUp ? {} : { up: u }), ...fov, width, height, near, far: near * farScale };
    return cam;
  });

const boundsArb = fc
  .tuple(fc.tuple(num(-1e4, 1e4), num(-1e4, 1e4), num(0, 1e4)), fc.tuple(num(1e-3, 1e4), num(1e-3, 1e4), num(1e-3, 1e4)))
  .map(([min, ext]) => ({ boundsMin: min, boundsMax: min.map((m, i) => m + ext[i]) }));

/** Sorts `items` by the random keys (ties by position): a generated permutation. */
function permute(items, keys) {
  return items
    .map((item, i) => [keys[i], i, item])
    .sort((a, b) => a[0] - b[0] || a[1] - b[1])
    .map((e) => e[2]);
}

const optional = (arb) => fc.option(arb, { nil: undefined });
/** Drops undefined members so optional fields are really absent. */
const compact = (o) => Object.fromEntries(Object.entries(o).filter(([, v]) => v !== undefined));

/** A vector with magnitude below `max`: each of n components bounded by max / sqrt(n), shrunk a little. */
const boundedVec = (n, max) => fc.array(num(-(0.99 * max) / Math.sqrt(n), (0.99 * max) / Math.sqrt(n)), { minLength: n, maxLength: n });

const layerExtrasArb = fc.record(
  {
    profile: fc
      .record({ rampUp: num(0, 1), fraction: num(0, 1), omitDown: fc.boolean() })
      .map(({ rampUp, fraction, omitDown }) => (omitDown && rampUp <= 0.65 ? { rampUp } : { rampUp, rampDown: fraction * (1 - rampUp) })),
    cloudType: num(0, 1),
    coverage: num(0, 1),
    precipitation: num(0, 1),
    anvilBias: num(0, 1),
    densityScale: num(1e-3, 100),
    erosion: num(0, 1),
    motion: fc.record({ weather: boundedVec(2, 50), shape: boundedVec(3, 50), detail: boundedVec(3, 50) }, { requiredKeys: [] }),
  },
  { requiredKeys: [] },
);

/**
 * 1..4 disjoint layers (some touching), unique channels, given in a shuffled order.
 * Altitudes stay below 4 * (5000 + 6000) m, under every generated planet radius.
 */
const layersArb = fc
  .tuple(
    fc.integer({ min: 1, max: 4 }),
    num(0, 5000),
    fc.array(fc.tuple(fc.oneof(fc.constant(0), num(0, 5000)), num(1, 6000)), { minLength: 4, maxLength: 4 }),
    fc.array(fc.double({ min: 0, max: 1, noNaN: true }), { minLength: 4, maxLength: 4 }),
    fc.array(fc.double({ min: 0, max: 1, noNaN: true }), { minLength: 4, maxLength: 4 }),
    fc.array(fc.tuple(num(1, 1e5), num(1, 1e5), layerExtrasArb), { minLength: 4, maxLength: 4 }),
  )
  .map(([count, start, spans, channelKeys, orderKeys, rest]) => {
    const channels = permute(['r', 'g', 'b', 'a'], channelKeys);
    const layers = [];
    let alt = start;
    for (let i = 0; i < count; i++) {
      const [gap, thickness] = spans[i];
      const base = alt + (i === 0 ? 0 : gap);
      const top = base + thickness;
      const [shapeScale, detailScale, extras] = rest[i];
      layers.push({ channel: channels[i], base, top, shapeScale, detailScale, ...extras });
      alt = top;
    }
    return permute(layers, orderKeys);
  });

const noiseOctaveArb = fc.record(
  { size: fc.constantFrom(8, 16, 32, 64, 128, 256), seed: fc.integer({ min: 0, max: 2 ** 31 - 1 }), octaves: fc.integer({ min: 1, max: 6 }) },
  { requiredKeys: [] },
);

const weatherArb = fc
  .record({
    shell: optional(
      fc.oneof(
        fc.record({ kind: fc.constant('slab'), up: fc.constantFrom('z', 'y') }, { requiredKeys: ['kind'] }),
        fc.record({ kind: fc.constant('sphere'), planetRadius: num(1e5, 1e7), planetCenter: fc.tuple(num(-1e7, 1e7), num(-1e7, 1e7), num(-1e7, 1e7)) }, { requiredKeys: ['kind', 'planetRadius'] }),
      ),
    ),
    weatherMap: fc.record(
      {
        file: fc.stringMatching(/^[a-z0-9_./-]{1,20}$/),
        size: fc.tuple(fc.integer({ min: 1, max: 4096 }), fc.integer({ min: 1, max: 4096 })),
        format: fc.constant('rgba32float'),
        origin: fc.tuple(num(-1e6, 1e6), num(-1e6, 1e6)),
        extent: fc.tuple(num(1, 1e6), num(1, 1e6)),
      },
      { requiredKeys: ['file', 'size', 'extent'] },
    ),
    layers: layersArb,
    advection: optional(boundedVec(3, 200)),
    time: optional(num(0, 1e6)),
    noise: optional(fc.record({ shape: noiseOctaveArb, detail: noiseOctaveArb }, { requiredKeys: [] })),
  })
  .map((w) => ({ kind: 'weather', ...compact(w) }));

const densityArb = fc.oneof(
  fc
    .tuple(boundsArb, fc.option(num(0, 100), { nil: undefined }))
    .map(([b, value]) => ({ kind: 'box', ...(value === undefined ? {} : { value }), ...b })),
  fc
    .tuple(boundsArb, fc.tuple(fc.integer({ min: 1, max: 1024 }), fc.integer({ min: 1, max: 1024 }), fc.integer({ min: 1, max: 1024 })), fc.stringMatching(/^[a-z0-9_./-]{1,20}$/))
    .map(([b, dims, file]) => ({ kind: 'grid', file, dims, ...b })),
  weatherArb,
);

const phaseArb = fc.oneof(
  // |g| ≤ 0.95 keeps E·max p inside the rgba16float range for E ≤ 10 (stronger lobes need a smaller E; see the overflow check)
  num(-0.95, 0.95).map((g) => ({ kind: 'hg', g })),
  fc.constant({ kind: 'isotropic' }),
  fc.tuple(num(0.001, 0.95), num(-0.95, -0.001), num(0, 1)).map(([g1, g2, w1]) => ({ kind: 'dualLobe', g1, g2, w1, w2: 1 - w1 })),
  num(-0.95, 0.95).map((g) => ({ kind: 'cornetteShanks', g })),
);

/** Multiple-scattering factors with b ≤ a/4 (inside the energy bound for every phase: Σ (b/a)^i ≤ 4/3 of a single-scattered flux ≤ 0.6); given together or not at all. */
const lightingArb = fc.record(
  {
    multipleScattering: fc
      .record({
        enabled: optional(fc.boolean()),
        octaves: optional(fc.integer({ min: 1, max: 8 })),
        ab: optional(fc.tuple(num(1e-3, 1), num(1e-3, 1))),
        c: optional(num(1e-3, 1)),
      })
      .map(({ ab, ...rest }) => compact({ ...rest, ...(ab ? { a: ab[1], b: 0.25 * ab[0] * ab[1] } : rest.octaves !== undefined ? { a: 0.5, b: 0.1 } : {}) })),
    powder: fc.record({ enabled: fc.boolean(), strength: num(0, 1) }, { requiredKeys: [] }),
  },
  { requiredKeys: [] },
);

const marchArb = fc.record(
  {
    primarySteps: fc.integer({ min: 1, max: 4096 }),
    lightSteps: fc.integer({ min: 1, max: 1024 }),
    subpixel: fc.integer({ min: 1, max: 16 }),
    offset: fc.constantFrom('fixed', 'blueNoise'),
    frameIndex: fc.nat(),
    adaptive: fc.boolean(),
    maxStepStretch: num(1, 16),
    emptyDensity: num(0, 10),
    earlyExit: fc.boolean(),
    radianceBudget: num(1e-9, 1),
    emptySpaceSkipping: fc.constantFrom('altitudeIntervals', 'none'),
    maxLightDistance: num(1, 1e6),
  },
  { requiredKeys: [] },
);

/** Reference quality (given or defaulted) forbids sub-4x4 sampling, adaptive/early-exit marching and lighting approximations. */
function respectReference(cfg) {
  if (cfg.quality !== undefined && cfg.quality !== 'reference') return cfg;
  const out = { ...cfg };
  if (out.march) {
    out.march = { ...out.march };
    if (out.march.subpixel !== undefined) out.march.subpixel = Math.max(4, out.march.subpixel);
    if (out.march.adaptive !== undefined) out.march.adaptive = false;
    if (out.march.earlyExit !== undefined) out.march.earlyExit = false;
  }
  if (out.lighting) {
    out.lighting = structuredClone(out.lighting);
    for (const key of ['multipleScattering', 'powder']) {
      if (out.lighting[key] && out.lighting[key].enabled !== undefined) out.lighting[key].enabled = false;
    }
  }
  return out;
}

const validConfigArb = fc.record(
  {
    camera: cameraArb,
    sun: fc.record({ directionToSun: nonZeroVec(100), irradiance: nonNegRgb }),
    // Grey extinction βt > 0 (never a vacuum) split per channel by an albedo ω ∈ [0, 1].
    medium: fc
      .record(
        { density: densityArb, betaT: num(1e-6, 1), albedo: fc.tuple(num(0, 1), num(0, 1), num(0, 1)), phase: phaseArb },
        { requiredKeys: ['density', 'betaT', 'albedo'] },
      )
      .map(({ betaT, albedo, ...rest }) => {
        const betaS = albedo.map((w) => w * betaT);
        return { ...rest, betaS, betaA: betaS.map((s) => betaT - s) };
      }),
    lighting: lightingArb,
    quality: fc.constantFrom('reference', 'high', 'default'),
    march: marchArb,
    output: fc.record({ toneMapping: fc.constantFrom('agx', 'aces', 'neutral', 'none'), exposure: num(1e-3, 100) }, { requiredKeys: [] }),
    background: nonNegRgb,
  },
  { requiredKeys: ['camera', 'sun', 'medium'] },
).map(respectReference);

// ---------------------------------------------------------------------------
// helpers

/** All paths (as key/index arrays) in a JSON-like value, including inner nodes. */
function allPaths(value, prefix = []) {
  const out = [];
  if (value !== null && typeof value === 'object') {
    const keys = Array.isArray(value) ? value.map((_, i) => i) : Object.keys(value);
    for (const k of keys) {
      const p = [...prefix, k];
      out.push(p);
      out.push(...allPaths(value[k], p));
    }
  }
  return out;
}

function pathString(p) {
  return p.reduce((s, k) => (typeof k === 'number' ? `${s}[${k}]` : s ? `${s}.${k}` : k), '');
}

function setPath(obj, p, v) {
  const clone = structuredClone(obj);
  let o = clone;
  for (const k of p.slice(0, -1)) o = o[k];
  o[p[p.length - 1]] = v;
  return clone;
}

function getPath(obj, p) {
  return p.reduce((o, k) => o[k], obj);
}

function expectWellFormed(r) {
  expect(typeof r.ok).toBe('boolean');
  expect(Array.isArray(r.errors)).toBe(true);
  expect(Array.isArray(r.warnings)).toBe(true);
  expect(r.ok).toBe(r.errors.length === 0);
  if (!r.ok) expect(r.normalized).toBeNull();
  for (const e of [...r.errors, ...r.warnings]) {
    expect(typeof e.path).toBe('string');
    expect(typeof e.code).toBe('string');
    expect(e.code).toMatch(/^[a-z]+(-[a-z0-9]+)*$/);
    expect(typeof e.message).toBe('string');
    expect(e.message.startsWith(e.path)).toBe(true);
    expect(e.message.length).toBeGreaterThan(e.path.length + 2);
  }
  expect(r.errors.some((e) => e.code === 'internal')).toBe(false);
}

const junkArb = fc.oneof(
  fc.constantFrom(NaN, -1, 'str', '', null, [1, 2], [1, 2, 3, 4], [], 0, 1e309, -1e309, -0, true, {}, undefined, 1e308, -1e308, 5e-324, 0.5, 4097, 2 ** 53),
  fc.anything(),
);

// ---------------------------------------------------------------------------

describe('validateCloudConfig properties (seed 20261213)', () => {
  it('never throws on arbitrary input', () => {
    fc.assert(
      fc.property(fc.anything({ withNullPrototype: true, withBoxedValues: true, withSparseArray: true, withBigInt: true, withDate: true, withTypedArray: true }), (v) => {
        expectWellFormed(validateCloudConfig(v));
        expectWellFormed(validateCloudConfig({ camera: v, sun: v, medium: { density: v, betaS: v, betaA: v, phase: v }, march: v, output: v, quality: v, background: v }));
      }),
      PARAMS,
    );
  }, 60_000);

  it('never throws on valid configs with one field replaced by junk', () => {
    fc.assert(
      fc.property(validConfigArb, fc.nat(), junkArb, (cfg, pick, junk) => {
        const paths = allPaths(cfg);
        const p = paths[pick % paths.length];
        const mutated = setPath(cfg, p, junk);
        expectWellFormed(validateCloudConfig(mutated));
        expectWellFormed(validateCloudConfig(mutated, { baseDir: '/tmp/x' }));
      }),
      PARAMS,
    );
  }, 60_000);

  it('generated valid configs pass and normalize idempotently, warning-free', () => {
    fc.assert(
      fc.property(validConfigArb, (cfg) => {
        const r1 = validateCloudConfig(cfg);
        expect(r1.errors).toEqual([]);
        expect(r1.ok).toBe(true);
        expect(r1.warnings).toEqual([]);
        const n = r1.normalized;
        expect(Object.keys(n)).toEqual(['camera', 'sun', 'sky', 'medium', 'lighting', 'shadow', 'quality', 'march', 'temporal', 'output', 'background', 'debug']);
        expect(Math.abs(Math.hypot(...n.camera.up) - 1)).toBeLessThan(1e-12);
        expect(Math.abs(Math.hypot(...n.sun.directionToSun) - 1)).toBeLessThan(1e-12);
        const ratio = Math.tan((n.camera.fovYDeg * Math.PI) / 360) / Math.tan((n.camera.fovXDeg * Math.PI) / 360);
        expect(Math.abs(ratio / (n.camera.height / n.camera.width) - 1)).toBeLessThan(1e-8);
        const d = n.medium.density;
        if (d.kind === 'weather') {
          // layers sorted by base, indices a permutation, bands ascending, disjoint and covering every layer
          for (let i = 1; i < d.layers.length; i++) expect(d.layers[i].base).toBeGreaterThanOrEqual(d.layers[i - 1].top);
          expect(d.layers.map((l) => l.index).sort()).toEqual(d.layers.map((_, i) => i));
          for (let i = 1; i < d.bands.length; i++) expect(d.bands[i][0]).toBeGreaterThan(d.bands[i - 1][1] + 1e-9);
          for (const l of d.layers) expect(d.bands.some(([lo, hi]) => lo <= l.base && l.top <= hi)).toBe(true);
        }
        const r2 = validateCloudConfig(n);
        expect(r2.errors).toEqual([]);
        expect(r2.warnings).toEqual([]);
        expect(r2.normalized).toStrictEqual(n);
        expect(validateCloudConfig(r2.normalized).normalized).toStrictEqual(n);
      }),
      PARAMS,
    );
  }, 60_000);

  it('NaN in any numeric field fails at exactly that path', () => {
    fc.assert(
      fc.property(validConfigArb, fc.nat(), (cfg, pick) => {
        const numeric = allPaths(cfg).filter((p) => typeof getPath(cfg, p) === 'number');
        const p = numeric[pick % numeric.length];
        const r = validateCloudConfig(setPath(cfg, p, NaN));
        expect(r.ok).toBe(false);
        expect(r.normalized).toBeNull();
        const path = pathString(p);
        expect(r.errors.map((e) => e.path)).toContain(path);
      }),
      PARAMS,
    );
  }, 60_000);
});
