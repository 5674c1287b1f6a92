// Evidence bundles (schema v2): what was rendered, on what, and what each number is.
// Number classes (SKILL.md): Derived — follows from formats/sizes; Gated — compared with a limit;
// Measured — read from a run on named hardware; Authored — chosen by a person.
import { createHash } from 'node:crypto';
import { readFileSync } from 'node:fs';
import { execFileSync } from 'node:child_process';
import Ajv from 'ajv/dist/2020.js';
import { canonicalJSON, defaultsApplied } from '../examples/webgpu-weather-volume-clouds/config/index.js';
import { BYTES_PER_TEXEL } from '../examples/webgpu-weather-volume-clouds/resources.js';
import { resourcesOf, hostRows } from './resources-of.js';
import { stats } from './metrics.js';
import { REPO_ROOT } from './harness.js';

const SCHEMA = JSON.parse(readFileSync(new URL('./bundle.schema.json', import.meta.url), 'utf8'));
const validateSchema = new Ajv({ allErrors: true, strict: false }).compile(SCHEMA);

export const sha256 = (bytes) => createHash('sha256').update(bytes).digest('hex');

/** sha256 of the normalized config's canonical JSON, with the grid file path replaced by its content hash. */
export function configSha256(normalized, gridBytes = null) {
  const c = structuredClone(normalized);
  if (c.medium.density.kind === 'grid') c.medium.density.file = gridBytes ? 'sha256:' + sha256(gridBytes) : c.medium.density.file;
  return sha256(canonicalJSON(c));
}

export function gitInfo() {
  try {
    const commit = execFileSync('git', ['rev-parse', 'HEAD'], { cwd: REPO_ROOT, stdio: ['ignore', 'pipe', 'ignore'] }).toString().trim();
    const dirty = execFileSync('git', ['status', '--porcelain'], { cwd: REPO_ROOT, stdio: ['ignore', 'pipe', 'ignore'] }).toString().trim() !== '';
    return { commit, dirty };
  } catch { return { commit: 'unknown', dirty: true }; }
}

const PKG = JSON.parse(readFileSync(new URL('../package.json', import.meta.url), 'utf8'));

/** A readback target's entry: format, size, content hash and value statistics. */
export function targetEntry(name, format, width, height, values) {
  const s = stats(values);
  return { name, format, width, height, sha256: sha256(new Uint8Array(values.buffer, values.byteOffset, values.byteLength)), ...s };
}

/**
 * Derived bytes of the route: every allocation the node (and the CLI's host pass) makes, read from
 * the library's own resources() (validation/resources-of.js), and the bytes the march writes and
 * reads per dispatch. Density reads go through the texture cache: counted as fetches, not bytes.
 */
export function derivedBytes(config) {
  const { width: w, height: h } = config.camera, px = w * h;
  const bytes = {};
  for (const r of [...resourcesOf(config), ...hostRows(w, h)]) bytes[r.label] = (bytes[r.label] ?? 0) + r.bytes;
  bytes.marchWrittenPerDispatch = px * (BYTES_PER_TEXEL.rgba16float + BYTES_PER_TEXEL.rgba32float);   // radiance + counters
  bytes.marchDepthReadPerDispatch = px * 4;
  return bytes;
}

/** The route the validator resolved: tier, march, skipping, shadow product, lighting terms, and every default it applied. */
export function resolvedRoute(config, raw = null) {
  const m = config.march, sh = config.shadow, l = config.lighting;
  return { tier: config.quality, kernel: 'clouds() march (march/marchKernel.js)', primarySteps: m.primarySteps, lightSteps: m.lightSteps, subpixel: m.subpixel,
    resolutionScale: 1, offset: m.offset, adaptive: m.adaptive, earlyExit: m.earlyExit, emptySpaceSkipping: m.emptySpaceSkipping, maxDistance: m.maxDistance,
    shadow: { mode: sh.mode, update: sh.update, cascades: sh.cascades, resolution: sh.resolution },
    lighting: { multipleScattering: l.multipleScattering.enabled, powder: l.powder.enabled, phase: config.medium.phase.kind },
    ...(raw ? { defaultsApplied: defaultsApplied(raw, config) } : {}) };
}

export const DEFAULT_NUMBER_CLASSES = {
  schemaVersion: 'Authored', viewport: 'Authored', route: 'Authored', 'targets[*].width': 'Derived', 'targets[*].height': 'Derived',
  'targets[*]': 'Measured', 'gates[*].value': 'Gated', 'gates[*].threshold': 'Authored', timings: 'Measured',
  'timings.samples': 'Authored', counters: 'Measured', derived: 'Derived',
};

/** Assemble a bundle. `render` is the harness result; `gates` are gate records. */
export function makeBundle({ fixtureId, config, raw = null, gridBytes = null, adapter, render, gates = [], timings = null }) {
  const { commit, dirty } = gitInfo();
  const { width, height } = config.camera;
  const counters = render.counters;
  let fetchSum = 0; for (const v of counters) fetchSum += v;
  const bundle = {
    schemaVersion: 2,
    package: { name: PKG.name, version: PKG.version, commit, dirty },
    three: { revision: adapter.revision },
    adapter: { vendor: adapter.vendor, architecture: adapter.architecture, device: adapter.device, description: adapter.description, features: adapter.features },
    viewport: { width, height },
    fixture: { id: fixtureId, configSha256: configSha256(config, gridBytes) },
    route: resolvedRoute(config, raw),
    targets: [
      config.quality === 'reference' ? targetEntry('cloudRadianceReference', 'rgba32float', width, height, render.radiance) : targetEntry('cloudRadiance', 'rgba16float', width, height, render.radiance),
      targetEntry('cloudCounters.r (density fetches)', 'rgba32float', width, height, render.counters),
      targetEntry('composite', 'rgba32float', width, height, render.preview),
    ],
    gates,
    counters: { densityFetchesPerPixel: fetchSum / counters.length,
      ...(render.probes ? { occupancyProbesPerPixel: render.probes.reduce((a, b) => a + b, 0) / render.probes.length } : {}) },
    derived: { bytes: derivedBytes(config) },
    numberClasses: DEFAULT_NUMBER_CLASSES,
  };
  if (timings) bundle.timings = timings;
  return bundle;
}

function classFor(path, classes) {
  // Longest matching pattern wins; "a[*]" matches "a[3]" and everything below it.
  let best = null, bestLen = -1;
  for (const [pattern, cls] of Object.entries(classes)) {
    const re = new RegExp('^' + pattern.replace(/[.[\]]/g, (c) => '\\' + c).replace(/\\\[\*\\\]/g, '\\[\\d+\\]') + '(\\.|\\[|$)');
    if (re.test(path) && pattern.length > bestLen) { best = cls; bestLen = pattern.length; }
  }
  return best;
}

/** Schema check plus: every numeric leaf has a class; gate pass flags are consistent with nothing else claimed. */
export function validateBundle(bundle) {
  const errors = [];
  if (!validateSchema(bundle)) for (const e of validateSchema.errors) errors.push(`${e.instancePath || '/'}: ${e.message}`);
  const walk = (v, path) => {
    if (typeof v === 'number') {
      if (!Number.isFinite(v)) errors.push(`${path}: number is not finite`);
      if (!classFor(path, bundle.numberClasses || {})) errors.push(`${path}: number has no class (Derived/Gated/Measured/Authored)`);
    } else if (Array.isArray(v)) v.forEach((x, i) => walk(x, `${path}[${i}]`));
    else if (v && typeof v === 'object') for (const [k, x] of Object.entries(v)) if (path !== '' || k !== 'numberClasses') walk(x, path ? `${path}.${k}` : k);
  };
  walk(bundle, '');
  return { ok: errors.length === 0, errors };
}
