// @ts-check
/**
 * The cloud configuration: `validateCloudConfig` (the render CLI's JSON, camera included) and
 * `validateCloudParams` (the clouds() node's params: the same without camera). Structure is the JSON
 * Schema in schema.js (compiled by ajv, mapped to typed errors in structure.js); derived fields and
 * the physics rules between fields are rules.js. Browser-safe. Both are pure and never throw: every
 * problem is `{ path, code, message }` with `path` dotted (`camera.position[1]`) and `message`
 * starting with that path. Unknown keys are errors with a did-you-mean.
 *
 * Units: lengths in metres, extinction/scattering coefficients in m⁻¹, irradiance in W m⁻²,
 * angles in degrees, time in seconds.
 * @module config
 */
import { checkStructure } from './structure.js';
import * as rules from './rules.js';
import { deepFreeze, QUALITY_PRESETS, NODE_DEFAULTS } from './presets.js';
import { CONFIG_SCHEMA, PARAMS_SCHEMA, LIMITS, TONE_MAPPINGS, DENSITY_KINDS, PHASE_KINDS, SHELL_KINDS, WEATHER_CHANNELS } from './schema.js';

export { QUALITY_PRESETS, LAYER_PRESETS, CLOUD_PRESETS, LAYER_DEFAULTS, SHADOW_DEFAULTS, MACROCELL_DEFAULTS, NODE_DEFAULTS, TEMPORAL_DEFAULTS, NODE_TEMPORAL, TIER_TEMPORAL, TIER_SHADOW, WEATHER_MAP_RECIPE_DEFAULTS,
  MULTIPLE_SCATTERING_FIT, SKY_LIGHT_FIT, LAYER_PRESET_OPTICAL_DEPTH } from './presets.js';
export { CONFIG_SCHEMA, PARAMS_SCHEMA, LIMITS, TONE_MAPPINGS, DENSITY_KINDS, PHASE_KINDS, SHELL_KINDS, WEATHER_CHANNELS };
export { resolveRelativePath } from './rules.js';
export { didYouMean } from './structure.js';

/** @typedef {{ path: string, code: string, message: string }} ConfigIssue */
/** @typedef {{ ok: boolean, errors: ConfigIssue[], warnings: ConfigIssue[], normalized: any }} CloudConfigResult */

/** Defaults of the render-CLI config that are not in the schema's per-field defaults. */
export const CLOUD_CONFIG_DEFAULTS = deepFreeze({ quality: 'reference', background: [0, 0, 0], output: { toneMapping: 'agx', exposure: 1 } });

/** Thrown by clouds() for invalid params: `errors` lists every offending path. */
export class CloudParamsError extends Error {
  /** @param {ConfigIssue[]} errors */
  constructor(errors) {
    super(`invalid cloud params:\n  ${errors.map((e) => e.message).join('\n  ')}`);
    this.name = 'CloudParamsError';
    this.errors = errors;
  }
}

const isObject = (v) => v !== null && typeof v === 'object' && !Array.isArray(v);

/**
 * Validates and normalises a render-CLI cloud config. Pure; never throws.
 * @param {unknown} config parsed JSON (or any JS value)
 * @param {{ baseDir?: string }} [options] baseDir: folder the config lives in; relative
 *   `medium.density.file` / `medium.density.weatherMap.file` are resolved against it
 * @returns {CloudConfigResult}
 */
export function validateCloudConfig(config, options = {}) {
  return run(config, isObject(options) ? options : {}, 'config');
}

/**
 * Validates and normalises the clouds() node's params (no camera; every section optional, filled
 * from NODE_DEFAULTS: three's Y-up slab, a procedural weather map, quality "default"). `sun` may be
 * a THREE.DirectionalLight, followed every frame. Pure; never throws.
 * @param {unknown} params
 * @returns {CloudConfigResult & { sunLight: any }}
 */
export function validateCloudParams(params = {}) {
  let sunLight = null, skyLight = null, input = params;
  if (isObject(params) && params.sun && /** @type {any} */ (params.sun).isDirectionalLight === true) {
    sunLight = params.sun;
    input = { ...input, sun: lightAsSun(sunLight) };      // checked as the node will read it, every frame
  }
  if (isObject(params) && params.sky && /** @type {any} */ (params.sky).isHemisphereLight === true) {
    skyLight = params.sky;
    input = { ...input, sky: lightAsSky(skyLight) };
  }
  return { ...run(input, { sunIsLight: !!sunLight }, 'params'), sunLight, skyLight };
}

/**
 * A HemisphereLight as the sky: three's hemisphere light gives irradiance colour × intensity on a
 * surface facing it, which an isotropic hemisphere of radiance L gives as πL; so L = colour × intensity / π
 * (sky colour above, ground colour below).
 * @param {any} light
 */
export function lightAsSky(light) {
  return { radiance: light.color.toArray().map((c) => (c * light.intensity) / Math.PI), groundRadiance: light.groundColor.toArray().map((c) => (c * light.intensity) / Math.PI) };
}

/**
 * A DirectionalLight as a sun: direction from its target to it (world space), E = colour × intensity.
 * @param {any} light
 */
export function lightAsSun(light) {
  light.updateMatrixWorld(); light.target.updateMatrixWorld();
  const a = light.matrixWorld.elements, b = light.target.matrixWorld.elements;
  return { directionToSun: [a[12] - b[12], a[13] - b[13], a[14] - b[14]], irradiance: light.color.toArray().map((c) => c * light.intensity) };
}

/** @param {unknown} raw @param {{ baseDir?: unknown }} options @param {'config' | 'params'} mode */
function run(raw, options, mode) {
  const errors = [], warnings = [];
  try {
    // Params: the node's defaults fill absent sections first, so the schema sees what will run.
    const data = /** @type {any} */ (mode === 'params' ? rules.withNodeDefaults(raw) : raw);
    const structural = checkStructure(data, mode);
    errors.push(...structural);
    if (!isObject(data)) return { ok: false, errors, warnings, normalized: null };
    const R = new rules.Rules(structural);
    const quality = R.ok('quality') ? data.quality ?? CLOUD_CONFIG_DEFAULTS.quality : null;
    const section = (k) => (isObject(data[k]) ? data[k] : {});
    const camera = mode === 'config' && isObject(data.camera) ? rules.camera(R, data.camera) : null;
    const sun = isObject(data.sun) ? rules.sun(R, data.sun) : null;
    const sky = rules.sky(R, section('sky'));
    const medium = isObject(data.medium) ? rules.medium(R, data.medium, options, mode) : null;
    const lighting = quality && rules.lighting(R, section('lighting'), quality);
    const maxDistance = mode === 'config' ? (camera ? camera.far : 1) : NODE_DEFAULTS.march.maxDistance;
    const march = quality && rules.march(R, section('march'), quality, maxDistance);
    const shadow = rules.shadow(R, section('shadow'));
    const temporal = rules.temporal(R, section('temporal'));
    const debug = { counters: false, occupiedSkipCheck: false, ...section('debug') };
    rules.crossRules(R, { medium, march, shadow, sun, lighting, quality, temporal, sunIsLight: !!options.sunIsLight });
    errors.push(...R.errors); warnings.push(...R.warnings);
    let normalized = null;
    if (errors.length === 0 && sun && sky && medium && lighting && shadow && temporal && quality && march && (mode === 'params' || camera)) {
      normalized = mode === 'config'
        ? { camera, sun, sky, medium, lighting, shadow, quality, march, temporal,
          output: { ...CLOUD_CONFIG_DEFAULTS.output, ...section('output') },
          background: data.background === undefined ? [...CLOUD_CONFIG_DEFAULTS.background] : (typeof data.background === 'number' ? [data.background, data.background, data.background] : [...data.background]),
          debug }
        : { sun, sky, medium, lighting, shadow, quality, march, temporal, debug };
    }
    return { ok: errors.length === 0 && normalized !== null, errors, warnings, normalized };
  } catch (err) {
    // Safety net: validation must never throw. Reaching here is a bug.
    errors.push({ path: '', code: 'internal', message: `(config): internal validator error: ${err instanceof Error ? err.message : 'unknown failure'}` });
    return { ok: false, errors, warnings, normalized: null };
  }
}

/**
 * Fields the validator filled in: the leaf paths of `normalized` that `raw` does not give (arrays are
 * leaves; derived fields such as bands and layer indices are included, marked by the caller if needed).
 * @param {unknown} raw @param {object} normalized
 * @returns {string[]}
 */
export function defaultsApplied(raw, normalized) {
  const out = [];
  const walk = (n, r, path) => {
    if (n === null || typeof n !== 'object' || Array.isArray(n) || ArrayBuffer.isView(n) || n.isTexture) {
      if (r === undefined) out.push(path);
      return;
    }
    for (const [k, v] of Object.entries(n)) {
      const rv = r !== null && typeof r === 'object' && !Array.isArray(r) ? r[k] : undefined;
      if (Array.isArray(v) && v.length && typeof v[0] === 'object' && !Array.isArray(v[0])) {
        v.forEach((item, i) => walk(item, Array.isArray(rv) ? rv.find((x) => x && x.channel === item.channel) ?? rv[i] : undefined, `${path ? `${path}.` : ''}${k}[${i}]`));
      } else walk(v, rv, path ? `${path}.${k}` : k);
    }
  };
  walk(normalized, raw, '');
  return out;
}

/**
 * Deterministic JSON: object keys sorted (code-unit order), arrays in order, `undefined`/function
 * members dropped as JSON.stringify does; typed arrays and textures by a short tag. For hashing.
 * Throws TypeError on cycles.
 * @param {unknown} value
 * @returns {string}
 */
export function canonicalJSON(value) {
  const stack = new Set();
  /** @param {any} v @param {boolean} inArray @returns {string | undefined} */
  const enc = (v, inArray) => {
    if (v !== null && typeof v === 'object' && v.isTexture) return JSON.stringify(`texture:${v.uuid}`);
    if (v !== null && typeof v === 'object' && typeof v.toJSON === 'function') v = v.toJSON();
    if (v === undefined || typeof v === 'function' || typeof v === 'symbol') return inArray ? 'null' : undefined;
    if (v === null || typeof v !== 'object') return JSON.stringify(v);
    if (ArrayBuffer.isView(v)) return JSON.stringify(`${v.constructor.name}(${/** @type {any} */ (v).length})`);
    if (stack.has(v)) throw new TypeError('canonicalJSON: cyclic structure');
    stack.add(v);
    let s;
    if (Array.isArray(v)) s = `[${v.map((e) => enc(e, true)).join(',')}]`;
    else {
      const parts = [];
      for (const k of Object.keys(v).sort()) { const e = enc(v[k], false); if (e !== undefined) parts.push(`${JSON.stringify(k)}:${e}`); }
      s = `{${parts.join(',')}}`;
    }
    stack.delete(v);
    return s;
  };
  return enc(value, true) ?? 'null';
}
