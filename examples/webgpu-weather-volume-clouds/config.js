// @ts-check
/**
 * Render-CLI cloud configuration: validation and normalisation.
 *
 * Browser-safe (no Node imports). `validateCloudConfig` is pure and never
 * throws: every problem is reported as `{ path, code, message }` where `path`
 * is a dotted path with array indices in brackets (`camera.position[1]`) and
 * `message` starts with that path, names the field and says what it must be.
 *
 * Units: lengths in metres, extinction/scattering coefficients in m^-1,
 * irradiance in W m^-2, angles in degrees.
 *
 * @module config
 */

/**
 * @typedef {{ path: string, code: string, message: string }} ConfigIssue
 * @typedef {[number, number, number]} Vec3
 * @typedef {[number, number]} Vec2
 * @typedef {{ primarySteps: number, lightSteps: number, subpixel: number,
 *             offset: 'fixed' | 'blueNoise', frameIndex: number,
 *             adaptive: boolean, maxStepStretch: number, emptyDensity: number,
 *             earlyExit: boolean, radianceBudget: number,
 *             emptySpaceSkipping: 'altitudeIntervals' | 'none', maxLightDistance: number }} MarchSettings
 * @typedef {{ multipleScattering: boolean, powder: boolean, ambient: boolean }} Approximations
 * @typedef {Omit<MarchSettings, 'frameIndex'> & { approximations: Approximations }} QualityPreset
 *
 * @typedef {{ kind: 'slab', up: 'z' | 'y' }
 *         | { kind: 'sphere', planetRadius: number, planetCenter: Vec3 }} NormalizedShell
 * @typedef {{ index: number, channel: 'r' | 'g' | 'b' | 'a', base: number, top: number,
 *             profile: { rampUp: number, rampDown: number }, cloudType: number, coverage: number,
 *             precipitation: number, anvilBias: number, densityScale: number,
 *             shapeScale: number, detailScale: number, erosion: number,
 *             motion: { weather: Vec2, shape: Vec3, detail: Vec3 } }} NormalizedLayer
 * @typedef {{ size: number, seed: number, octaves: number }} NoiseSettings
 * @typedef {{ kind: 'weather', shell: NormalizedShell,
 *             weatherMap: { file: string, size: Vec2, format: 'rgba32float', origin: Vec2, extent: Vec2 },
 *             layers: NormalizedLayer[], advection: Vec3, time: number,
 *             noise: { shape: NoiseSettings, detail: NoiseSettings },
 *             bands: Vec2[] }} NormalizedWeatherDensity
 * @typedef {{ kind: 'grid', file: string, dims: Vec3, boundsMin: Vec3, boundsMax: Vec3 }
 *         | { kind: 'box', value: number, boundsMin: Vec3, boundsMax: Vec3 }
 *         | NormalizedWeatherDensity} NormalizedDensity
 * @typedef {{ kind: 'hg', g: number }
 *         | { kind: 'cornetteShanks', g: number }
 *         | { kind: 'dualLobe', g1: number, g2: number, w1: number, w2: number }} NormalizedPhase
 * @typedef {{ multipleScattering: { enabled: boolean, octaves: number, a: number, b: number, c: number },
 *             powder: { enabled: boolean, strength: number } }} NormalizedLighting
 *
 * @typedef {{
 *   camera: { position: Vec3, target: Vec3, up: Vec3, fovXDeg: number, fovYDeg: number,
 *             width: number, height: number, near: number, far: number },
 *   sun: { directionToSun: Vec3, irradiance: Vec3 },
 *   medium: { density: NormalizedDensity, betaS: Vec3, betaA: Vec3, phase: NormalizedPhase },
 *   lighting: NormalizedLighting,
 *   quality: string,
 *   march: MarchSettings,
 *   output: { toneMapping: string, exposure: number },
 *   background: Vec3,
 * }} NormalizedCloudConfig
 *
 * @typedef {{ ok: boolean, errors: ConfigIssue[], warnings: ConfigIssue[],
 *             normalized: NormalizedCloudConfig | null }} CloudConfigResult
 */

/**
 * @template T
 * @param {T} value
 * @returns {T}
 */
function deepFreeze(value) {
  if (value !== null && typeof value === 'object') {
    for (const key of Object.keys(value)) deepFreeze(/** @type {any} */ (value)[key]);
    Object.freeze(value);
  }
  return value;
}

/** The reference tier: brute-force, no approximations. Other tiers spread it. */
const REFERENCE_PRESET = {
  primarySteps: 128,
  lightSteps: 32,
  subpixel: 4,
  offset: /** @type {'fixed' | 'blueNoise'} */ ('fixed'),
  adaptive: false,
  maxStepStretch: 4,
  emptyDensity: 1e-3,
  earlyExit: false,
  radianceBudget: 1e-4,
  emptySpaceSkipping: /** @type {'altitudeIntervals' | 'none'} */ ('altitudeIntervals'),
  maxLightDistance: 20000,
  approximations: { multipleScattering: false, powder: false, ambient: false },
};

/**
 * Quality presets. Adding a tier is one entry, e.g.
 * `fast: { ...REFERENCE_PRESET, primarySteps: 64, approximations: { ...REFERENCE_PRESET.approximations, powder: true } }`.
 * @type {Readonly<Record<string, QualityPreset>>}
 */
export const QUALITY_PRESETS = deepFreeze({
  reference: { ...REFERENCE_PRESET },
  high: {
    ...REFERENCE_PRESET,
    subpixel: 1, // one ray per pixel: the blue-noise offset plus temporal accumulation replaces 4x4 supersampling
    primarySteps: 96, // adaptive steps stretch over empty air, so fewer are needed for the same in-cloud spacing
    lightSteps: 6, // short sun march: the shadow term is low-frequency and clamped to maxLightDistance
    offset: 'blueNoise', // jittered first sample turns step banding into unstructured, filterable noise
    adaptive: true, // grow steps while density stays below emptyDensity
    earlyExit: true, // stop once the remaining contribution is below radianceBudget
  },
  default: {
    ...REFERENCE_PRESET,
    subpixel: 1, // one ray per pixel, as in high
    primarySteps: 64, // real-time budget: two thirds of high's primary steps
    lightSteps: 4, // real-time budget: the fewest sun steps that still resolve self-shadowing of a layer
    offset: 'blueNoise', // hides the coarser step banding as noise
    adaptive: true, // spend steps inside clouds, not in empty air
    earlyExit: true, // opaque cores end the ray early
  },
});

/** Minimum sub-pixel ray count per axis for the reference tier (4×4 stratified). */
const REFERENCE_MIN_SUBPIXEL = 4;

export const TONE_MAPPINGS = deepFreeze(['agx', 'aces', 'neutral', 'none']);
export const DENSITY_KINDS = deepFreeze(['grid', 'box', 'weather']);
export const PHASE_KINDS = deepFreeze(['hg', 'isotropic', 'dualLobe', 'cornetteShanks']);
export const SHELL_KINDS = deepFreeze(['slab', 'sphere']);
export const SLAB_UP_AXES = deepFreeze(['z', 'y']);
export const WEATHER_CHANNELS = deepFreeze(['r', 'g', 'b', 'a']);
export const WEATHER_MAP_FORMATS = deepFreeze(['rgba32float']);
export const MARCH_OFFSETS = deepFreeze(['fixed', 'blueNoise']);
export const EMPTY_SPACE_SKIPPING = deepFreeze(['altitudeIntervals', 'macrocells', 'none']);
export const SHADOW_MODES = deepFreeze(['march', 'map']);
export const SHADOW_UPDATES = deepFreeze(['all', 'roundRobin']);

/** Defaults of the macrocell grid (march.macrocells) and of the cloud shadow product (shadow). */
export const MACROCELL_DEFAULTS = deepFreeze({ texelsPerCell: 1, altitudeSlices: 8 });
export const SHADOW_DEFAULTS = deepFreeze({
  // 128² texels over ±3 km (47 m) and ±12 km; 4 short light steps over the first 300 m carry the
  // detail the product's texels cannot (lesson 06 measures the error against the marched sun).
  mode: 'march', cascades: 2, resolution: 128, slices: 32, extents: [3000, 12000], substeps: 4,
  shortSteps: 4, shortDistance: 300, update: 'all',
});

/** Defaults for every optional field. Required fields have no entry here. */
export const CLOUD_CONFIG_DEFAULTS = deepFreeze({
  camera: { up: [0, 0, 1] },
  medium: {
    density: {
      box: { value: 1 },
      weather: {
        shell: { kind: 'slab', up: 'z' },
        weatherMap: { format: 'rgba32float', origin: [0, 0] },
        layer: {
          profile: { rampUp: 0.15, rampDown: 0.35 },
          cloudType: 0.5,
          coverage: 1,
          precipitation: 0,
          anvilBias: 0,
          densityScale: 1,
          erosion: 0.5,
          motion: { weather: [0, 0], shape: [0, 0, 0], detail: [0, 0, 0] },
        },
        advection: [0, 0, 0],
        time: 0,
        noise: { shape: { size: 64, seed: 17, octaves: 3 }, detail: { size: 32, seed: 29, octaves: 3 } },
      },
    },
    phase: { kind: 'hg', g: 0 },
  },
  lighting: {
    multipleScattering: { enabled: false, octaves: 3, a: 0.5, b: 0.6, c: 0.5 },
    powder: { enabled: false, strength: 1 },
  },
  quality: 'reference',
  march: { frameIndex: 0 },
  output: { toneMapping: 'agx', exposure: 1 },
  background: [0, 0, 0],
});

export const LIMITS = deepFreeze({
  maxImageSize: 4096,
  maxGridDim: 1024,
  primarySteps: [1, 4096],
  lightSteps: [1, 1024],
  subpixel: [1, 16],
  parallelEpsilon: 1e-6,
  fovRelativeTolerance: 1e-9,
  weightsSumTolerance: 1e-6,
  maxWeatherMapSize: 4096,
  maxLayers: 4,
  maxRelativeMotion: 50,
  maxAdvection: 200,
  bandMergeTolerance: 1e-9,
  noiseSize: [8, 256],
  noiseOctaves: [1, 6],
  maxSeed: 2 ** 31 - 1,
  multipleScatteringOctaves: [1, 8],
  maxStepStretch: [1, 16],
});

const KEYS = {
  root: ['camera', 'sun', 'medium', 'lighting', 'shadow', 'quality', 'march', 'output', 'background'],
  shadow: ['mode', 'cascades', 'resolution', 'slices', 'extents', 'substeps', 'shortSteps', 'shortDistance', 'update'],
  macrocells: ['texelsPerCell', 'altitudeSlices'],
  camera: ['position', 'target', 'up', 'fovXDeg', 'fovYDeg', 'width', 'height', 'near', 'far'],
  sun: ['directionToSun', 'irradiance'],
  medium: ['density', 'betaS', 'betaA', 'phase'],
  densityGrid: ['kind', 'file', 'dims', 'boundsMin', 'boundsMax'],
  densityBox: ['kind', 'value', 'boundsMin', 'boundsMax'],
  densityWeather: ['kind', 'shell', 'weatherMap', 'layers', 'advection', 'time', 'noise', 'bands'],
  densityAny: ['kind', 'file', 'dims', 'value', 'boundsMin', 'boundsMax', 'shell', 'weatherMap', 'layers', 'advection', 'time', 'noise', 'bands'],
  shellSlab: ['kind', 'up'],
  shellSphere: ['kind', 'planetRadius', 'planetCenter'],
  shellAny: ['kind', 'up', 'planetRadius', 'planetCenter'],
  weatherMap: ['file', 'size', 'format', 'origin', 'extent'],
  layer: ['index', 'channel', 'base', 'top', 'profile', 'cloudType', 'coverage', 'precipitation', 'anvilBias',
    'densityScale', 'shapeScale', 'detailScale', 'erosion', 'motion'],
  profile: ['rampUp', 'rampDown'],
  motion: ['weather', 'shape', 'detail'],
  noise: ['shape', 'detail'],
  noiseOctave: ['size', 'seed', 'octaves'],
  lighting: ['multipleScattering', 'powder'],
  multipleScattering: ['enabled', 'octaves', 'a', 'b', 'c'],
  powder: ['enabled', 'strength'],
  phaseHg: ['kind', 'g'],
  phaseIso: ['kind'],
  phaseDual: ['kind', 'g1', 'g2', 'w1', 'w2'],
  phaseAny: ['kind', 'g', 'g1', 'g2', 'w1', 'w2'],
  march: ['primarySteps', 'lightSteps', 'subpixel', 'offset', 'frameIndex', 'adaptive', 'maxStepStretch', 'emptyDensity',
    'earlyExit', 'radianceBudget', 'emptySpaceSkipping', 'maxLightDistance', 'macrocells'],
  marchIntegers: ['primarySteps', 'lightSteps', 'subpixel'],
  output: ['toneMapping', 'exposure'],
};

// ---------------------------------------------------------------------------
// small helpers

/** @param {unknown} v @returns {v is Record<string, unknown>} */
function isObject(v) {
  return v !== null && typeof v === 'object' && !Array.isArray(v);
}

/** @param {unknown} o @param {string} k */
function hasOwn(o, k) {
  return o !== null && typeof o === 'object' && Object.prototype.hasOwnProperty.call(o, k);
}

/** @param {unknown} o @param {string} k @returns {unknown} */
function get(o, k) {
  return hasOwn(o, k) ? /** @type {any} */ (o)[k] : undefined;
}

/** @param {string} base @param {string} key */
function join(base, key) {
  return base ? `${base}.${key}` : key;
}

/** @param {string} base @param {number} i */
function idx(base, i) {
  return `${base}[${i}]`;
}

/** Human description of a value's type, safe for any input. @param {unknown} v */
function describe(v) {
  if (v === null) return 'null';
  if (Array.isArray(v)) return `an array of length ${v.length}`;
  if (typeof v === 'number') {
    if (Number.isNaN(v)) return 'NaN';
    if (!Number.isFinite(v)) return v > 0 ? 'Infinity' : '-Infinity';
    return String(v);
  }
  if (typeof v === 'string') return v.length > 40 ? `a string of length ${v.length}` : JSON.stringify(v);
  if (typeof v === 'boolean') return String(v);
  return `a value of type ${typeof v}`;
}

class Collector {
  constructor() {
    /** @type {ConfigIssue[]} */
    this.errors = [];
    /** @type {ConfigIssue[]} */
    this.warnings = [];
  }

  /** @param {string} path @param {string} code @param {string} what */
  error(path, code, what) {
    this.errors.push({ path, code, message: `${path || '(config)'}: ${what}` });
  }

  /** @param {string} path @param {string} code @param {string} what */
  warn(path, code, what) {
    this.warnings.push({ path, code, message: `${path || '(config)'}: ${what}` });
  }

  /** @param {Record<string, unknown>} obj @param {string} path @param {readonly string[]} allowed */
  unknownKeys(obj, path, allowed) {
    for (const key of Object.keys(obj)) {
      if (!allowed.includes(key)) {
        this.warn(join(path, key), 'unknown-key', `unknown key "${key}" is ignored (allowed: ${allowed.join(', ')})`);
      }
    }
  }
}

/**
 * Checks that `v` is a finite number, reporting `required` / `not-number` /
 * `not-finite`. Returns the number or null.
 * @param {Collector} c @param {unknown} v @param {string} path @param {string} what
 * @returns {number | null}
 */
function finiteNumber(c, v, path, what) {
  if (v === undefined) {
    c.error(path, 'required', `is required and must be ${what}`);
    return null;
  }
  if (typeof v !== 'number') {
    c.error(path, 'not-number', `must be ${what}, got ${describe(v)}`);
    return null;
  }
  if (!Number.isFinite(v)) {
    c.error(path, 'not-finite', `must be ${what}, got ${describe(v)}`);
    return null;
  }
  return v;
}

/** @param {Collector} c @param {unknown} v @param {string} path @returns {number | null} */
function nonNegative(c, v, path) {
  const what = 'a finite number >= 0';
  const n = finiteNumber(c, v, path, what);
  if (n === null) return null;
  if (n < 0) {
    c.error(path, 'negative', `must be ${what}, got ${describe(n)}`);
    return null;
  }
  return n;
}

/** @param {Collector} c @param {unknown} v @param {string} path @returns {number | null} */
function positive(c, v, path) {
  const what = 'a finite number > 0';
  const n = finiteNumber(c, v, path, what);
  if (n === null) return null;
  if (!(n > 0)) {
    c.error(path, 'not-positive', `must be ${what}, got ${describe(n)}`);
    return null;
  }
  return n;
}

/**
 * Positive integer in [min, max].
 * @param {Collector} c @param {unknown} v @param {string} path @param {number} max
 * @param {number} [min]
 * @returns {number | null}
 */
function positiveInteger(c, v, path, max, min = 1) {
  const what = min === 1 ? `a positive integer <= ${max}` : `an integer in ${min}..${max}`;
  const n = finiteNumber(c, v, path, what);
  if (n === null) return null;
  if (!Number.isInteger(n) || n < 1) {
    c.error(path, 'not-positive-integer', `must be ${what}, got ${describe(n)}`);
    return null;
  }
  if (n < min || n > max) {
    c.error(path, 'out-of-range', `must be ${what}, got ${describe(n)}`);
    return null;
  }
  return n;
}

/**
 * Number strictly inside (lo, hi).
 * @param {Collector} c @param {unknown} v @param {string} path @param {number} lo @param {number} hi
 * @param {string} [why]
 * @returns {number | null}
 */
function openInterval(c, v, path, lo, hi, why = '') {
  const what = `a finite number strictly between ${lo} and ${hi}${why}`;
  const n = finiteNumber(c, v, path, what);
  if (n === null) return null;
  if (!(n > lo && n < hi)) {
    c.error(path, 'out-of-range', `must be ${what}, got ${describe(n)}`);
    return null;
  }
  return n;
}

/**
 * Number in the closed interval [lo, hi] (`out-of-range` otherwise).
 * @param {Collector} c @param {unknown} v @param {string} path @param {number} lo @param {number} hi
 * @param {string} [why]
 * @returns {number | null}
 */
function closedInterval(c, v, path, lo, hi, why = '') {
  const what = `a finite number in [${lo}, ${hi}]${why}`;
  const n = finiteNumber(c, v, path, what);
  if (n === null) return null;
  if (!(n >= lo && n <= hi)) {
    c.error(path, 'out-of-range', `must be ${what}, got ${describe(n)}`);
    return null;
  }
  return n;
}

/**
 * Number in the half-open interval (0, 1] (`out-of-range` otherwise).
 * @param {Collector} c @param {unknown} v @param {string} path @param {string} [why]
 * @returns {number | null}
 */
function unitHalfOpen(c, v, path, why = '') {
  const what = `a finite number in (0, 1]${why}`;
  const n = finiteNumber(c, v, path, what);
  if (n === null) return null;
  if (!(n > 0 && n <= 1)) {
    c.error(path, 'out-of-range', `must be ${what}, got ${describe(n)}`);
    return null;
  }
  return n;
}

/**
 * Strictly positive length: `negative` below zero, `not-positive` at zero.
 * @param {Collector} c @param {unknown} v @param {string} path @param {string} [unit]
 * @returns {number | null}
 */
function positiveLength(c, v, path, unit = ' m') {
  const what = `a finite number > 0${unit}`;
  const n = finiteNumber(c, v, path, what);
  if (n === null) return null;
  if (n < 0) {
    c.error(path, 'negative', `must be ${what}, got ${describe(n)}`);
    return null;
  }
  if (!(n > 0)) {
    c.error(path, 'not-positive', `must be ${what}, got ${describe(n)}`);
    return null;
  }
  return n;
}

/**
 * Integer in [lo, hi]: `not-integer`, then `negative` (lo = 0) or `out-of-range`.
 * @param {Collector} c @param {unknown} v @param {string} path @param {number} lo @param {number} hi
 * @returns {number | null}
 */
function integerInRange(c, v, path, lo, hi) {
  const what = hi === Number.MAX_SAFE_INTEGER ? `an integer >= ${lo}` : `an integer in ${lo}..${hi}`;
  const n = finiteNumber(c, v, path, what);
  if (n === null) return null;
  if (!Number.isInteger(n)) {
    c.error(path, 'not-integer', `must be ${what}, got ${describe(n)}`);
    return null;
  }
  if (n < lo || n > hi) {
    c.error(path, lo === 0 && n < 0 ? 'negative' : 'out-of-range', `must be ${what}, got ${describe(n)}`);
    return null;
  }
  return n;
}

/**
 * Optional boolean (`not-boolean` otherwise).
 * @param {Collector} c @param {unknown} v @param {string} path @param {boolean} dflt
 * @returns {boolean | null}
 */
function booleanField(c, v, path, dflt) {
  if (v === undefined) return dflt;
  if (typeof v !== 'boolean') {
    c.error(path, 'not-boolean', `must be true or false, got ${describe(v)}`);
    return null;
  }
  return v;
}

/**
 * Optional string enum (`bad-enum` otherwise).
 * @template {string} T
 * @param {Collector} c @param {unknown} v @param {string} path @param {readonly T[]} allowed @param {T} dflt
 * @returns {T | null}
 */
function enumField(c, v, path, allowed, dflt) {
  if (v === undefined) return dflt;
  if (typeof v !== 'string' || !allowed.includes(/** @type {T} */ (v))) {
    c.error(path, 'bad-enum', enumList(v, allowed));
    return null;
  }
  return /** @type {T} */ (v);
}

/**
 * Optional object section: undefined → `{}` (all defaults), non-object → `not-object` and null.
 * Warns about unknown keys.
 * @param {Collector} c @param {unknown} v @param {string} path @param {readonly string[]} allowed
 * @returns {Record<string, unknown> | null}
 */
function optionalSection(c, v, path, allowed) {
  if (v === undefined) return {};
  if (!isObject(v)) {
    c.error(path, 'not-object', `must be an object ({ ${allowed.join(', ')} }), got ${describe(v)}`);
    return null;
  }
  c.unknownKeys(v, path, allowed);
  return v;
}

/**
 * Array of exactly n elements, each validated by `each`.
 * @param {Collector} c @param {unknown} v @param {string} path @param {number} n @param {string} what
 * @param {(c: Collector, e: unknown, p: string) => number | null} each
 * @returns {number[] | null}
 */
function vecN(c, v, path, n, what, each) {
  if (v === undefined) {
    c.error(path, 'required', `is required and must be ${what}`);
    return null;
  }
  if (!Array.isArray(v)) {
    c.error(path, 'not-array', `must be ${what}, got ${describe(v)}`);
    return null;
  }
  if (v.length !== n) {
    c.error(path, 'bad-length', `must be ${what}, got ${describe(v)}`);
    return null;
  }
  const out = [];
  let ok = true;
  for (let i = 0; i < n; i++) {
    const e = each(c, v[i], idx(path, i));
    if (e === null) ok = false;
    out.push(e);
  }
  return ok ? /** @type {number[]} */ (out) : null;
}

/**
 * Finite n-vector whose Euclidean magnitude is at most `maxMag` (`out-of-range` at the vector's path).
 * @param {Collector} c @param {unknown} v @param {string} path @param {number} n @param {number} maxMag
 * @param {string} why
 * @returns {number[] | null}
 */
function boundedVector(c, v, path, n, maxMag, why) {
  const out = vecN(c, v, path, n, `an array of ${n} finite numbers (m/s)`, (cc, e, p) => finiteNumber(cc, e, p, 'a finite number (m/s)'));
  if (!out) return null;
  const mag = Math.hypot(...out);
  if (!(mag <= maxMag)) {
    c.error(path, 'out-of-range', `must have magnitude <= ${maxMag} m/s (${why}), got |v| = ${describe(mag)}`);
    return null;
  }
  return out;
}

/**
 * Array of exactly 3 elements, each validated by `each`.
 * @param {Collector} c @param {unknown} v @param {string} path @param {string} what
 * @param {(c: Collector, e: unknown, p: string) => number | null} each
 * @returns {Vec3 | null}
 */
function vec3(c, v, path, what, each) {
  return /** @type {Vec3 | null} */ (vecN(c, v, path, 3, what, each));
}

/** @param {Collector} c @param {unknown} v @param {string} path */
function finiteVec3(c, v, path) {
  return vec3(c, v, path, 'an array of 3 finite numbers', (cc, e, p) => finiteNumber(cc, e, p, 'a finite number'));
}

/**
 * Scalar (expanded to [v,v,v]) or [r,g,b]; each finite >= 0.
 * @param {Collector} c @param {unknown} v @param {string} path
 * @returns {Vec3 | null}
 */
function rgbNonNegative(c, v, path) {
  if (typeof v === 'number') {
    const n = nonNegative(c, v, path);
    return n === null ? null : [n, n, n];
  }
  if (v === undefined) {
    c.error(path, 'required', 'is required and must be a finite number >= 0 or an [r, g, b] array of them');
    return null;
  }
  if (!Array.isArray(v)) {
    c.error(path, 'not-number', `must be a finite number >= 0 or an [r, g, b] array of them, got ${describe(v)}`);
    return null;
  }
  return vec3(c, v, path, 'a finite number >= 0 or an [r, g, b] array of them', nonNegative);
}

/**
 * Unit vector of `v`, robust to overflow/underflow; null for the zero vector.
 * @param {readonly number[]} v
 * @returns {Vec3 | null}
 */
function unitVector(v) {
  const m = Math.max(Math.abs(v[0]), Math.abs(v[1]), Math.abs(v[2]));
  if (!(m > 0) || !Number.isFinite(m)) return null;
  const s = [v[0] / m, v[1] / m, v[2] / m];
  const len = Math.hypot(s[0], s[1], s[2]);
  return [s[0] / len, s[1] / len, s[2] / len];
}

/**
 * Normalises a vector for the output, keeping it bit-identical when it is
 * already unit length (so normalisation is idempotent).
 * @param {Vec3} v
 * @returns {Vec3 | null}
 */
function normalizeForOutput(v) {
  const len = Math.hypot(v[0], v[1], v[2]);
  if (Math.abs(len - 1) <= 4 * Number.EPSILON) return [v[0], v[1], v[2]];
  return unitVector(v);
}

/** @param {Vec3} a @param {Vec3} b */
function crossLength(a, b) {
  return Math.hypot(a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]);
}

/** @param {unknown} v @param {readonly string[]} allowed */
function enumList(v, allowed) {
  return `must be one of ${allowed.map((a) => JSON.stringify(a)).join(', ')}, got ${describe(v)}`;
}

const DEG = Math.PI / 180;

/** @param {number} fovDeg @param {number} ratio other/this aspect ratio */
function deriveFov(fovDeg, ratio) {
  return (2 * Math.atan(Math.tan((fovDeg * DEG) / 2) * ratio)) / DEG;
}

/**
 * Joins a relative file onto a base directory and collapses `.`/`..`
 * segments, by hand so this module stays browser-safe.
 * @param {string} baseDir @param {string} file
 */
export function resolveRelativePath(baseDir, file) {
  if (file.startsWith('/') || /^[A-Za-z]:[\\/]/.test(file)) return file;
  const joined = `${baseDir.replace(/\/+$/, '')}/${file}`;
  const absolute = joined.startsWith('/');
  /** @type {string[]} */
  const out = [];
  for (const seg of joined.split('/')) {
    if (seg === '' || seg === '.') continue;
    if (seg === '..') {
      if (out.length > 0 && out[out.length - 1] !== '..') out.pop();
      else if (!absolute) out.push('..');
      continue;
    }
    out.push(seg);
  }
  const body = out.join('/');
  return absolute ? `/${body}` : body || '.';
}

// ---------------------------------------------------------------------------
// sections

/** @param {Collector} c @param {unknown} cam */
function checkCamera(c, cam) {
  const P = 'camera';
  if (cam === undefined) {
    c.error(P, 'required', 'is required and must be an object');
    return null;
  }
  if (!isObject(cam)) {
    c.error(P, 'not-object', `must be an object, got ${describe(cam)}`);
    return null;
  }
  c.unknownKeys(cam, P, KEYS.camera);

  const position = finiteVec3(c, get(cam, 'position'), join(P, 'position'));
  const target = finiteVec3(c, get(cam, 'target'), join(P, 'target'));
  const upIn = get(cam, 'up');
  const upRaw = upIn === undefined ? /** @type {Vec3} */ ([...CLOUD_CONFIG_DEFAULTS.camera.up]) : finiteVec3(c, upIn, join(P, 'up'));

  /** @type {Vec3 | null} */
  let viewDir = null;
  if (position && target) {
    if (position[0] === target[0] && position[1] === target[1] && position[2] === target[2]) {
      c.error(join(P, 'target'), 'zero-length', 'must differ from camera.position (the view direction would have zero length)');
    } else {
      let d = [target[0] - position[0], target[1] - position[1], target[2] - position[2]];
      if (!d.every(Number.isFinite)) d = [target[0] / 2 - position[0] / 2, target[1] / 2 - position[1] / 2, target[2] / 2 - position[2] / 2];
      viewDir = unitVector(d);
    }
  }
  /** @type {Vec3 | null} */
  let up = null;
  if (upRaw) {
    up = normalizeForOutput(upRaw);
    if (!up) {
      c.error(join(P, 'up'), 'zero-length', 'must be a non-zero vector');
    } else if (viewDir) {
      const upUnit = unitVector(upRaw);
      if (upUnit && crossLength(upUnit, viewDir) < LIMITS.parallelEpsilon) {
        c.error(join(P, 'up'), 'parallel', 'must not be parallel to the view direction (camera.target - camera.position)');
        up = null;
      }
    }
  }

  const maxSize = LIMITS.maxImageSize;
  const width = positiveInteger(c, get(cam, 'width'), join(P, 'width'), maxSize);
  const height = positiveInteger(c, get(cam, 'height'), join(P, 'height'), maxSize);

  const fovXIn = get(cam, 'fovXDeg');
  const fovYIn = get(cam, 'fovYDeg');
  /** @type {number | null} */
  let fovX = null;
  /** @type {number | null} */
  let fovY = null;
  let fovOk = true;
  if (fovXIn === undefined && fovYIn === undefined) {
    c.error(join(P, 'fovXDeg'), 'required', 'exactly one of camera.fovXDeg or camera.fovYDeg is required (degrees, 0 < fov < 180)');
    fovOk = false;
  } else {
    if (fovXIn !== undefined) {
      fovX = openInterval(c, fovXIn, join(P, 'fovXDeg'), 0, 180, ' (horizontal field of view in degrees)');
      if (fovX === null) fovOk = false;
    }
    if (fovYIn !== undefined) {
      fovY = openInterval(c, fovYIn, join(P, 'fovYDeg'), 0, 180, ' (vertical field of view in degrees)');
      if (fovY === null) fovOk = false;
    }
  }
  if (fovOk && width !== null && height !== null) {
    if (fovX !== null && fovY !== null) {
      const derivedY = deriveFov(fovX, height / width);
      if (!(Math.abs(derivedY - fovY) <= LIMITS.fovRelativeTolerance * Math.abs(fovY))) {
        c.error(
          join(P, 'fovYDeg'),
          'conflict',
          `conflicts with camera.fovXDeg: give exactly one of fovXDeg / fovYDeg (for width ${width}, height ${height} and fovXDeg ${fovX}, fovYDeg would be ${derivedY})`,
        );
        fovOk = false;
      }
    } else if (fovX !== null) {
      fovY = deriveFov(fovX, height / width);
    } else if (fovY !== null) {
      fovX = deriveFov(fovY, width / height);
    }
  }

  const near = positive(c, get(cam, 'near'), join(P, 'near'));
  const far = positive(c, get(cam, 'far'), join(P, 'far'));
  let orderOk = true;
  if (near !== null && far !== null && !(far > near)) {
    c.error(join(P, 'far'), 'bad-order', `must be greater than camera.near (${near}), got ${far}`);
    orderOk = false;
  }

  if (!position || !target || !viewDir || !up || width === null || height === null) return null;
  if (!fovOk || fovX === null || fovY === null || near === null || far === null || !orderOk) return null;
  return { position, target, up, fovXDeg: fovX, fovYDeg: fovY, width, height, near, far };
}

/** @param {Collector} c @param {unknown} sun */
function checkSun(c, sun) {
  const P = 'sun';
  if (sun === undefined) {
    c.error(P, 'required', 'is required and must be an object');
    return null;
  }
  if (!isObject(sun)) {
    c.error(P, 'not-object', `must be an object, got ${describe(sun)}`);
    return null;
  }
  c.unknownKeys(sun, P, KEYS.sun);
  const dirRaw = finiteVec3(c, get(sun, 'directionToSun'), join(P, 'directionToSun'));
  /** @type {Vec3 | null} */
  let dir = null;
  if (dirRaw) {
    dir = normalizeForOutput(dirRaw);
    if (!dir) c.error(join(P, 'directionToSun'), 'zero-length', 'must be a non-zero vector pointing towards the sun');
  }
  const irradiance = rgbNonNegative(c, get(sun, 'irradiance'), join(P, 'irradiance'));
  if (!dir || !irradiance) return null;
  return { directionToSun: dir, irradiance };
}

/**
 * A required, non-empty file path string, resolved against `options.baseDir` when given.
 * @param {Collector} c @param {unknown} fileIn @param {string} path @param {string} what
 * @param {{ baseDir?: unknown }} options
 * @returns {string | null}
 */
function filePath(c, fileIn, path, what, options) {
  if (fileIn === undefined) {
    c.error(path, 'required', `is required and must be a non-empty path to ${what}`);
    return null;
  }
  if (typeof fileIn !== 'string') {
    c.error(path, 'not-string', `must be a non-empty string path, got ${describe(fileIn)}`);
    return null;
  }
  if (fileIn.length === 0) {
    c.error(path, 'empty', 'must be a non-empty string path');
    return null;
  }
  const baseDir = options.baseDir;
  return typeof baseDir === 'string' && baseDir.length > 0 ? resolveRelativePath(baseDir, fileIn) : fileIn;
}

/** @param {Collector} c @param {unknown} sh @param {string} P @returns {NormalizedShell | null} */
function checkShell(c, sh, P) {
  const d = CLOUD_CONFIG_DEFAULTS.medium.density.weather.shell;
  if (sh === undefined) return { kind: 'slab', up: /** @type {'z'} */ (d.up) };
  if (!isObject(sh)) {
    c.error(P, 'not-object', `must be an object ({ kind: "slab", up } or { kind: "sphere", planetRadius, planetCenter }), got ${describe(sh)}`);
    return null;
  }
  const kind = get(sh, 'kind');
  if (kind === undefined || typeof kind !== 'string' || !SHELL_KINDS.includes(kind)) {
    c.error(join(P, 'kind'), kind === undefined ? 'required' : 'bad-enum', `${kind === undefined ? 'is required and ' : ''}${enumList(kind, SHELL_KINDS)}`);
    c.unknownKeys(sh, P, KEYS.shellAny);
    return null;
  }
  if (kind === 'slab') {
    c.unknownKeys(sh, P, KEYS.shellSlab);
    const up = enumField(c, get(sh, 'up'), join(P, 'up'), SLAB_UP_AXES, /** @type {'z' | 'y'} */ (d.up));
    return up === null ? null : { kind: 'slab', up };
  }
  c.unknownKeys(sh, P, KEYS.shellSphere);
  const planetRadius = positive(c, get(sh, 'planetRadius'), join(P, 'planetRadius'));
  const centerIn = get(sh, 'planetCenter');
  const planetCenter =
    centerIn === undefined
      ? planetRadius === null
        ? null
        : /** @type {Vec3} */ ([0, 0, -planetRadius])
      : finiteVec3(c, centerIn, join(P, 'planetCenter'));
  if (planetRadius === null || planetCenter === null) return null;
  return { kind: 'sphere', planetRadius, planetCenter };
}

/** @param {Collector} c @param {unknown} wm @param {string} P @param {{ baseDir?: unknown }} options */
function checkWeatherMap(c, wm, P, options) {
  const d = CLOUD_CONFIG_DEFAULTS.medium.density.weather.weatherMap;
  if (wm === undefined) {
    c.error(P, 'required', 'is required and must be an object ({ file, size, format, origin, extent })');
    return null;
  }
  if (!isObject(wm)) {
    c.error(P, 'not-object', `must be an object ({ file, size, format, origin, extent }), got ${describe(wm)}`);
    return null;
  }
  c.unknownKeys(wm, P, KEYS.weatherMap);
  const file = filePath(c, get(wm, 'file'), join(P, 'file'), 'a little-endian float32 RGBA weather map (nx*ny*4 floats, x fastest)', options);
  const max = LIMITS.maxWeatherMapSize;
  const size = vecN(c, get(wm, 'size'), join(P, 'size'), 2, `an array of 2 positive integers <= ${max} ([nx, ny] texels)`, (cc, e, p) =>
    positiveInteger(cc, e, p, max),
  );
  const formatIn = get(wm, 'format');
  let format = /** @type {'rgba32float' | null} */ (/** @type {'rgba32float'} */ (d.format));
  if (formatIn !== undefined && !(typeof formatIn === 'string' && WEATHER_MAP_FORMATS.includes(formatIn))) {
    c.error(join(P, 'format'), 'bad-enum', `must be "rgba32float" (only rgba32float is supported: four little-endian float32 channels per texel), got ${describe(formatIn)}`);
    format = null;
  }
  const originIn = get(wm, 'origin');
  const origin =
    originIn === undefined
      ? [...d.origin]
      : vecN(c, originIn, join(P, 'origin'), 2, 'an array of 2 finite numbers (m, world position of texel (0, 0)\'s corner)', (cc, e, p) =>
          finiteNumber(cc, e, p, 'a finite number'),
        );
  const extent = vecN(c, get(wm, 'extent'), join(P, 'extent'), 2, 'an array of 2 finite numbers > 0 (m per tile; the map repeats)', positive);
  if (file === null || !size || format === null || !origin || !extent) return null;
  return { file, size: /** @type {Vec2} */ (size), format, origin: /** @type {Vec2} */ (origin), extent: /** @type {Vec2} */ (extent) };
}

/**
 * One weather layer. Returns the normalized layer (index filled later when absent) or null.
 * `alt` receives the validated base/top even when other fields fail, for the pairwise checks.
 * @param {Collector} c @param {unknown} L @param {string} P @param {number} count
 * @param {{ base: number | null, top: number | null, channel: string | null, index: number | null }} alt
 * @returns {Omit<NormalizedLayer, 'index'> | null}
 */
function checkLayer(c, L, P, count, alt) {
  const d = CLOUD_CONFIG_DEFAULTS.medium.density.weather.layer;
  if (!isObject(L)) {
    c.error(P, L === undefined ? 'required' : 'not-object', `must be a layer object ({ channel, base, top, shapeScale, detailScale, ... }), got ${describe(L)}`);
    return null;
  }
  c.unknownKeys(L, P, KEYS.layer);
  let ok = true;
  const indexIn = get(L, 'index');
  if (indexIn !== undefined) {
    alt.index = integerInRange(c, indexIn, join(P, 'index'), 0, count - 1);
    if (alt.index === null) ok = false;
  }
  const channelIn = get(L, 'channel');
  if (channelIn === undefined || typeof channelIn !== 'string' || !WEATHER_CHANNELS.includes(channelIn)) {
    c.error(join(P, 'channel'), channelIn === undefined ? 'required' : 'bad-enum',
      `${channelIn === undefined ? 'is required and ' : ''}${enumList(channelIn, WEATHER_CHANNELS)} (the weather-map channel holding this layer's coverage)`);
    ok = false;
  } else alt.channel = channelIn;
  alt.base = nonNegative(c, get(L, 'base'), join(P, 'base'));
  alt.top = finiteNumber(c, get(L, 'top'), join(P, 'top'), 'a finite number (m, altitude of the layer top)');
  if (alt.base !== null && alt.top !== null && !(alt.top > alt.base)) {
    c.error(join(P, 'top'), 'bad-order', `top must be above base (${join(P, 'base')} = ${alt.base}), got ${alt.top}`);
    alt.top = null;
  }
  if (alt.base === null || alt.top === null) ok = false;

  /** @type {{ rampUp: number, rampDown: number } | null} */
  let profile = null;
  const prIn = optionalSection(c, get(L, 'profile'), join(P, 'profile'), KEYS.profile);
  if (prIn) {
    const upIn = get(prIn, 'rampUp');
    const downIn = get(prIn, 'rampDown');
    const why = ' (fraction of the layer thickness)';
    const rampUp = upIn === undefined ? d.profile.rampUp : closedInterval(c, upIn, join(P, 'profile.rampUp'), 0, 1, why);
    const rampDown = downIn === undefined ? d.profile.rampDown : closedInterval(c, downIn, join(P, 'profile.rampDown'), 0, 1, why);
    if (rampUp !== null && rampDown !== null) {
      if (rampUp + rampDown <= 1) profile = { rampUp, rampDown };
      else c.error(join(P, 'profile.rampDown'), 'out-of-range',
        `rampUp + rampDown must be <= 1 (the ramps are fractions of one layer thickness), got ${rampUp} + ${rampDown} = ${rampUp + rampDown}`);
    }
  }
  if (!profile) ok = false;

  /** @param {string} key @param {number} dflt @param {string} why */
  const unit = (key, dflt, why) => {
    const v = get(L, key);
    const n = v === undefined ? dflt : closedInterval(c, v, join(P, key), 0, 1, why);
    if (n === null) ok = false;
    return /** @type {number} */ (n);
  };
  const cloudType = unit('cloudType', d.cloudType, ' (0 stratiform ... 1 cumuliform)');
  const coverage = unit('coverage', d.coverage, ' (multiplier of the weather channel)');
  const precipitation = unit('precipitation', d.precipitation, '');
  const anvilBias = unit('anvilBias', d.anvilBias, '');
  const dsIn = get(L, 'densityScale');
  const densityScale = dsIn === undefined ? d.densityScale : positive(c, dsIn, join(P, 'densityScale'));
  const shapeScale = positiveLength(c, get(L, 'shapeScale'), join(P, 'shapeScale'), ' (m, period of the shape noise)');
  const detailScale = positiveLength(c, get(L, 'detailScale'), join(P, 'detailScale'), ' (m, period of the detail noise)');
  const erosion = unit('erosion', d.erosion, ' (how much detail noise erodes the shape)');
  if (densityScale === null || shapeScale === null || detailScale === null) ok = false;

  /** @type {{ weather: Vec2, shape: Vec3, detail: Vec3 } | null} */
  let motion = null;
  const moIn = optionalSection(c, get(L, 'motion'), join(P, 'motion'), KEYS.motion);
  if (moIn) {
    const why = 'bounded relative motion on top of the common advection';
    const max = LIMITS.maxRelativeMotion;
    /** @param {'weather' | 'shape' | 'detail'} key @param {number} n */
    const vel = (key, n) => {
      const v = get(moIn, key);
      return v === undefined ? [...d.motion[key]] : boundedVector(c, v, join(P, `motion.${key}`), n, max, why);
    };
    const weather = vel('weather', 2);
    const shape = vel('shape', 3);
    const detail = vel('detail', 3);
    if (weather && shape && detail) motion = { weather: /** @type {Vec2} */ (weather), shape: /** @type {Vec3} */ (shape), detail: /** @type {Vec3} */ (detail) };
  }
  if (!motion) ok = false;

  if (!ok || !profile || !motion || alt.base === null || alt.top === null || alt.channel === null) return null;
  return {
    channel: /** @type {NormalizedLayer['channel']} */ (alt.channel),
    base: alt.base,
    top: alt.top,
    profile,
    cloudType,
    coverage,
    precipitation,
    anvilBias,
    densityScale: /** @type {number} */ (densityScale),
    shapeScale: /** @type {number} */ (shapeScale),
    detailScale: /** @type {number} */ (detailScale),
    erosion,
    motion,
  };
}

/**
 * The layer list: per-layer checks, then unique channels/indices, disjoint altitude intervals
 * (touching is legal) and, for sphere shells, tops below the planet radius.
 * Returns the layers in INPUT order, each with its `index`.
 * @param {Collector} c @param {unknown} layersIn @param {string} P @param {NormalizedShell | null} shell
 * @returns {NormalizedLayer[] | null}
 */
function checkLayers(c, layersIn, P, shell) {
  const max = LIMITS.maxLayers;
  const what = `an array of 1..${max} layer objects`;
  if (layersIn === undefined) {
    c.error(P, 'required', `is required and must be ${what}`);
    return null;
  }
  if (!Array.isArray(layersIn)) {
    c.error(P, 'not-array', `must be ${what}, got ${describe(layersIn)}`);
    return null;
  }
  if (layersIn.length < 1 || layersIn.length > max) {
    c.error(P, 'bad-length', `must be ${what} (one per weather-map channel at most), got ${describe(layersIn)}`);
    return null;
  }
  const n = layersIn.length;
  /** @type {{ base: number | null, top: number | null, channel: string | null, index: number | null }[]} */
  const alts = [];
  /** @type {(Omit<NormalizedLayer, 'index'> | null)[]} */
  const layers = [];
  let ok = true;
  for (let i = 0; i < n; i++) {
    const alt = { base: null, top: null, channel: null, index: i };
    const L = checkLayer(c, layersIn[i], idx(P, i), n, alt);
    if (!L) ok = false;
    alts.push(alt);
    layers.push(L);
  }
  for (let j = 0; j < n; j++) {
    const aj = alts[j];
    const Pj = idx(P, j);
    for (let i = 0; i < j; i++) {
      const ai = alts[i];
      if (aj.channel !== null && ai.channel === aj.channel) {
        c.error(join(Pj, 'channel'), 'duplicate', `channel "${aj.channel}" is already used by ${idx(P, i)}; each layer needs its own weather-map channel`);
        ok = false;
      }
      if (aj.index !== null && ai.index === aj.index) {
        // both implied indices are distinct positions, so at least one of the two was given explicitly
        const [at, other] = hasOwn(layersIn[j], 'index') ? [Pj, idx(P, i)] : [idx(P, i), Pj];
        c.error(join(at, 'index'), 'duplicate', `index ${aj.index} is also used by ${other} (given or implied by its position); indices must be a permutation of 0..${n - 1}`);
        ok = false;
      }
      if (ai.base !== null && ai.top !== null && aj.base !== null && aj.top !== null) {
        const lo = Math.max(ai.base, aj.base);
        const hi = Math.min(ai.top, aj.top);
        if (hi > lo) {
          c.error(join(Pj, 'base'), 'overlap',
            `layer ${j} [${aj.base}, ${aj.top}] m overlaps layer ${i} [${ai.base}, ${ai.top}] m by ${hi - lo} m; layers must occupy disjoint altitude intervals (touching is allowed)`);
          ok = false;
        }
      }
    }
    if (shell && shell.kind === 'sphere' && aj.top !== null && !(aj.top < shell.planetRadius)) {
      c.error(join(Pj, 'top'), 'out-of-range', `must be below the sphere shell's planetRadius (${shell.planetRadius} m), got ${aj.top}`);
      ok = false;
    }
  }
  if (!ok) return null;
  return layers.map((L, i) => ({ index: /** @type {number} */ (alts[i].index), .../** @type {Omit<NormalizedLayer, 'index'>} */ (L) }));
}

/**
 * Occupied altitude intervals of base-sorted, disjoint layers; layers that touch
 * (within LIMITS.bandMergeTolerance) merge into one band.
 * @param {readonly NormalizedLayer[]} sorted
 * @returns {Vec2[]}
 */
function mergeBands(sorted) {
  /** @type {Vec2[]} */
  const bands = [];
  for (const L of sorted) {
    const last = bands[bands.length - 1];
    if (last && L.base - last[1] <= LIMITS.bandMergeTolerance) last[1] = Math.max(last[1], L.top);
    else bands.push([L.base, L.top]);
  }
  return bands;
}

/** @param {Collector} c @param {unknown} no @param {string} P */
function checkNoise(c, no, P) {
  const d = CLOUD_CONFIG_DEFAULTS.medium.density.weather.noise;
  const sec = optionalSection(c, no, P, KEYS.noise);
  if (!sec) return null;
  /** @param {'shape' | 'detail'} key @returns {NoiseSettings | null} */
  const octave = (key) => {
    const Q = join(P, key);
    const o = optionalSection(c, get(sec, key), Q, KEYS.noiseOctave);
    if (!o) return null;
    const [sLo, sHi] = LIMITS.noiseSize;
    const sizeIn = get(o, 'size');
    let size = sizeIn === undefined ? d[key].size : integerInRange(c, sizeIn, join(Q, 'size'), sLo, sHi);
    if (size !== null && (size & (size - 1)) !== 0) {
      c.error(join(Q, 'size'), 'not-power-of-two', `must be a power of two in ${sLo}..${sHi} (texels per edge of the tiling noise volume), got ${size}`);
      size = null;
    }
    const seedIn = get(o, 'seed');
    const seed = seedIn === undefined ? d[key].seed : integerInRange(c, seedIn, join(Q, 'seed'), 0, LIMITS.maxSeed);
    const [oLo, oHi] = LIMITS.noiseOctaves;
    const octIn = get(o, 'octaves');
    const octaves = octIn === undefined ? d[key].octaves : integerInRange(c, octIn, join(Q, 'octaves'), oLo, oHi);
    if (size === null || seed === null || octaves === null) return null;
    return { size, seed, octaves };
  };
  const shape = octave('shape');
  const detail = octave('detail');
  return shape && detail ? { shape, detail } : null;
}

/**
 * `kind: "weather"`: a weather map drives 1..4 altitude layers inside a slab or sphere shell.
 * @param {Collector} c @param {Record<string, unknown>} den @param {string} P @param {{ baseDir?: unknown }} options
 * @returns {NormalizedWeatherDensity | null}
 */
function checkWeatherDensity(c, den, P, options) {
  const d = CLOUD_CONFIG_DEFAULTS.medium.density.weather;
  const shell = checkShell(c, get(den, 'shell'), join(P, 'shell'));
  const weatherMap = checkWeatherMap(c, get(den, 'weatherMap'), join(P, 'weatherMap'), options);
  const layers = checkLayers(c, get(den, 'layers'), join(P, 'layers'), shell);
  const advIn = get(den, 'advection');
  const advection =
    advIn === undefined ? [...d.advection] : boundedVector(c, advIn, join(P, 'advection'), 3, LIMITS.maxAdvection, 'common macro advection of every layer');
  const timeIn = get(den, 'time');
  const time = timeIn === undefined ? d.time : nonNegative(c, timeIn, join(P, 'time'));
  const noise = checkNoise(c, get(den, 'noise'), join(P, 'noise'));
  // `bands` is derived: accepted as a key (so normalized output re-validates) and recomputed.
  if (!shell || !weatherMap || !layers || !advection || time === null || !noise) return null;
  const sorted = [...layers].sort((a, b) => a.base - b.base || a.index - b.index);
  return { kind: 'weather', shell, weatherMap, layers: sorted, advection: /** @type {Vec3} */ (advection), time, noise, bands: mergeBands(sorted) };
}

/** @param {Collector} c @param {unknown} den @param {{ baseDir?: unknown }} options */
function checkDensity(c, den, options) {
  const P = 'medium.density';
  const kinds = '{ kind: "grid" | "box" | "weather", ... }';
  if (den === undefined) {
    c.error(P, 'required', `is required and must be an object (${kinds})`);
    return null;
  }
  if (!isObject(den)) {
    c.error(P, 'not-object', `must be an object (${kinds}), got ${describe(den)}`);
    return null;
  }
  const kind = get(den, 'kind');
  let kindOk = true;
  if (kind === undefined) {
    c.error(join(P, 'kind'), 'required', `is required and ${enumList(kind, DENSITY_KINDS)}`);
    kindOk = false;
  } else if (typeof kind !== 'string' || !DENSITY_KINDS.includes(kind)) {
    c.error(join(P, 'kind'), 'bad-enum', enumList(kind, DENSITY_KINDS));
    kindOk = false;
  }
  if (kindOk && kind === 'weather') {
    c.unknownKeys(den, P, KEYS.densityWeather);
    return checkWeatherDensity(c, den, P, options);
  }
  c.unknownKeys(den, P, !kindOk ? KEYS.densityAny : kind === 'grid' ? KEYS.densityGrid : KEYS.densityBox);

  const boundsMin = finiteVec3(c, get(den, 'boundsMin'), join(P, 'boundsMin'));
  const boundsMax = finiteVec3(c, get(den, 'boundsMax'), join(P, 'boundsMax'));
  let boundsOk = !!(boundsMin && boundsMax);
  if (boundsMin && boundsMax) {
    for (let i = 0; i < 3; i++) {
      if (!(boundsMax[i] > boundsMin[i])) {
        const what = i === 2 ? `top must be above base (boundsMin[2] = ${boundsMin[2]})` : `must be greater than boundsMin[${i}] (${boundsMin[i]})`;
        c.error(idx(join(P, 'boundsMax'), i), 'bad-order', `${what}, got ${boundsMax[i]}`);
        boundsOk = false;
      }
    }
  }
  if (!kindOk) return null;

  if (kind === 'grid') {
    const file = filePath(c, get(den, 'file'), join(P, 'file'), 'a float32 little-endian volume (required for kind "grid")', options);
    const dims = vec3(c, get(den, 'dims'), join(P, 'dims'), `an array of 3 positive integers <= ${LIMITS.maxGridDim}`, (cc, e, p) =>
      positiveInteger(cc, e, p, LIMITS.maxGridDim),
    );
    if (file === null || !dims || !boundsOk || !boundsMin || !boundsMax) return null;
    return { kind: 'grid', file, dims, boundsMin, boundsMax };
  }

  const valueIn = get(den, 'value');
  const value = valueIn === undefined ? CLOUD_CONFIG_DEFAULTS.medium.density.box.value : nonNegative(c, valueIn, join(P, 'value'));
  if (value === null || !boundsOk || !boundsMin || !boundsMax) return null;
  return { kind: 'box', value, boundsMin, boundsMax };
}

/** @param {Collector} c @param {unknown} ph @returns {NormalizedPhase | null} */
function checkPhase(c, ph) {
  const P = 'medium.phase';
  if (ph === undefined) return { ...CLOUD_CONFIG_DEFAULTS.medium.phase, kind: 'hg' };
  if (!isObject(ph)) {
    c.error(P, 'not-object', `must be an object ({ kind: "hg" | "isotropic" | "dualLobe" | "cornetteShanks", ... }), got ${describe(ph)}`);
    return null;
  }
  const kind = get(ph, 'kind');
  if (kind === undefined) {
    c.error(join(P, 'kind'), 'required', `is required and ${enumList(kind, PHASE_KINDS)}`);
    c.unknownKeys(ph, P, KEYS.phaseAny);
    return null;
  }
  if (typeof kind !== 'string' || !PHASE_KINDS.includes(kind)) {
    c.error(join(P, 'kind'), 'bad-enum', enumList(kind, PHASE_KINDS));
    c.unknownKeys(ph, P, KEYS.phaseAny);
    return null;
  }
  if (kind === 'isotropic') {
    c.unknownKeys(ph, P, KEYS.phaseIso);
    return { kind: 'hg', g: 0 };
  }
  if (kind === 'hg') {
    c.unknownKeys(ph, P, KEYS.phaseHg);
    const g = openInterval(c, get(ph, 'g'), join(P, 'g'), -1, 1, ' (Henyey-Greenstein asymmetry)');
    return g === null ? null : { kind: 'hg', g };
  }
  if (kind === 'cornetteShanks') {
    c.unknownKeys(ph, P, KEYS.phaseHg);
    const g = openInterval(c, get(ph, 'g'), join(P, 'g'), -1, 1, ' (Cornette-Shanks asymmetry)');
    return g === null ? null : { kind: 'cornetteShanks', g };
  }
  c.unknownKeys(ph, P, KEYS.phaseDual);
  const g1 = openInterval(c, get(ph, 'g1'), join(P, 'g1'), 0, 1, ' (forward lobe)');
  const g2 = openInterval(c, get(ph, 'g2'), join(P, 'g2'), -1, 0, ' (backward lobe)');
  const w1 = nonNegative(c, get(ph, 'w1'), join(P, 'w1'));
  const w2 = nonNegative(c, get(ph, 'w2'), join(P, 'w2'));
  let sumOk = true;
  if (w1 !== null && w2 !== null && !(Math.abs(w1 + w2 - 1) <= LIMITS.weightsSumTolerance)) {
    c.error(join(P, 'w1'), 'weights-sum', `medium.phase.w1 + medium.phase.w2 must equal 1 (within ${LIMITS.weightsSumTolerance}), got ${w1} + ${w2} = ${w1 + w2}`);
    sumOk = false;
  }
  if (g1 === null || g2 === null || w1 === null || w2 === null || !sumOk) return null;
  return { kind: 'dualLobe', g1, g2, w1, w2 };
}

/** @param {Collector} c @param {unknown} med @param {{ baseDir?: unknown }} options */
function checkMedium(c, med, options) {
  const P = 'medium';
  if (med === undefined) {
    c.error(P, 'required', 'is required and must be an object');
    return null;
  }
  if (!isObject(med)) {
    c.error(P, 'not-object', `must be an object, got ${describe(med)}`);
    return null;
  }
  c.unknownKeys(med, P, KEYS.medium);
  const density = checkDensity(c, get(med, 'density'), options);
  const betaS = rgbNonNegative(c, get(med, 'betaS'), join(P, 'betaS'));
  const betaA = rgbNonNegative(c, get(med, 'betaA'), join(P, 'betaA'));
  // The kernels carry one transmittance per ray (the target's alpha), so extinction must be grey;
  // colour lives in the scattering albedo (chromatic betaS with betaA compensating).
  if (betaS && betaA) {
    const t = betaS.map((v, i) => v + betaA[i]);
    if (Math.abs(t[1] - t[0]) > 1e-9 * Math.max(t[0], 1e-30) || Math.abs(t[2] - t[0]) > 1e-9 * Math.max(t[0], 1e-30)) {
      c.error(join(P, 'betaA'), 'chromatic-extinction',
        `betaS + betaA must be equal in r, g and b (grey extinction), got [${t.join(', ')}]; put colour in betaS and balance it with betaA`);
    }
  }
  if (betaS && betaA && betaS.every((v, i) => v + betaA[i] === 0)) {
    c.warn(P, 'vacuum', 'betaS + betaA is zero in every channel: the medium is a vacuum and renders nothing');
  }
  const phase = checkPhase(c, get(med, 'phase'));
  if (!density || !betaS || !betaA || !phase) return null;
  return { density, betaS, betaA, phase };
}

/** @param {Collector} c @param {unknown} q @returns {string | null} */
function checkQuality(c, q) {
  const names = Object.keys(QUALITY_PRESETS);
  if (q === undefined) return CLOUD_CONFIG_DEFAULTS.quality;
  if (typeof q !== 'string' || !Object.prototype.hasOwnProperty.call(QUALITY_PRESETS, q)) {
    c.error('quality', 'bad-enum', enumList(q, names));
    return null;
  }
  return q;
}

/**
 * Declared lighting approximations (both off by default; never allowed in reference quality).
 * @param {Collector} c @param {unknown} l @param {string | null} quality @returns {NormalizedLighting | null}
 */
function checkLighting(c, l, quality) {
  const P = 'lighting';
  const d = CLOUD_CONFIG_DEFAULTS.lighting;
  const sec = optionalSection(c, l, P, KEYS.lighting);
  if (!sec) return null;
  const isReference = (quality ?? CLOUD_CONFIG_DEFAULTS.quality) === 'reference';
  /** @param {string} path @param {boolean | null} enabled */
  const notInReference = (path, enabled) => {
    if (enabled === true && isReference) {
      c.error(path, 'approximation-in-reference', 'must be false in reference quality: reference mode is single scattering only');
      return null;
    }
    return enabled;
  };

  /** @type {NormalizedLighting['multipleScattering'] | null} */
  let multipleScattering = null;
  const Q = join(P, 'multipleScattering');
  const ms = optionalSection(c, get(sec, 'multipleScattering'), Q, KEYS.multipleScattering);
  if (ms) {
    const enabled = notInReference(join(Q, 'enabled'), booleanField(c, get(ms, 'enabled'), join(Q, 'enabled'), d.multipleScattering.enabled));
    const [oLo, oHi] = LIMITS.multipleScatteringOctaves;
    const octIn = get(ms, 'octaves');
    const octaves = octIn === undefined ? d.multipleScattering.octaves : integerInRange(c, octIn, join(Q, 'octaves'), oLo, oHi);
    /** @param {'a' | 'b' | 'c'} key @param {string} why */
    const factor = (key, why) => {
      const v = get(ms, key);
      return v === undefined ? d.multipleScattering[key] : unitHalfOpen(c, v, join(Q, key), why);
    };
    const a = factor('a', ' (extinction factor per octave)');
    const b = factor('b', ' (scattering factor per octave)');
    const cc = factor('c', ' (phase asymmetry factor per octave)');
    let energyOk = true;
    if (a !== null && b !== null && !(a <= b)) {
      c.error(join(Q, 'a'), 'energy', `must be <= lighting.multipleScattering.b (${b}): octave i scatters b^i but attenuates only a^i, so a > b would add energy; got ${a}`);
      energyOk = false;
    }
    if (enabled !== null && octaves !== null && a !== null && b !== null && cc !== null && energyOk) {
      multipleScattering = { enabled, octaves, a, b, c: cc };
    }
  }

  /** @type {NormalizedLighting['powder'] | null} */
  let powder = null;
  const R = join(P, 'powder');
  const pw = optionalSection(c, get(sec, 'powder'), R, KEYS.powder);
  if (pw) {
    const enabled = notInReference(join(R, 'enabled'), booleanField(c, get(pw, 'enabled'), join(R, 'enabled'), d.powder.enabled));
    const stIn = get(pw, 'strength');
    const strength = stIn === undefined ? d.powder.strength : closedInterval(c, stIn, join(R, 'strength'), 0, 1, ' (blend weight of the powder term)');
    if (enabled !== null && strength !== null) powder = { enabled, strength };
  }
  return multipleScattering && powder ? { multipleScattering, powder } : null;
}

/** @param {Collector} c @param {unknown} m @param {string | null} quality @returns {MarchSettings | null} */
function checkMarch(c, m, quality) {
  const P = 'march';
  const preset = QUALITY_PRESETS[quality ?? CLOUD_CONFIG_DEFAULTS.quality];
  /** @type {MarchSettings} */
  const out = {
    primarySteps: preset.primarySteps,
    lightSteps: preset.lightSteps,
    subpixel: preset.subpixel,
    offset: preset.offset,
    frameIndex: CLOUD_CONFIG_DEFAULTS.march.frameIndex,
    adaptive: preset.adaptive,
    maxStepStretch: preset.maxStepStretch,
    emptyDensity: preset.emptyDensity,
    earlyExit: preset.earlyExit,
    radianceBudget: preset.radianceBudget,
    emptySpaceSkipping: preset.emptySpaceSkipping,
    maxLightDistance: preset.maxLightDistance,
    macrocells: { ...MACROCELL_DEFAULTS },
  };
  if (m === undefined) return out;
  if (!isObject(m)) {
    c.error(P, 'not-object', `must be an object ({ primarySteps, lightSteps, subpixel, ... }), got ${describe(m)}`);
    return null;
  }
  c.unknownKeys(m, P, KEYS.march);
  let ok = true;
  /** @template T @param {T | null} v @param {(v: T) => void} set */
  const take = (v, set) => {
    if (v === null) ok = false;
    else set(v);
  };
  for (const key of /** @type {('primarySteps' | 'lightSteps' | 'subpixel')[]} */ (KEYS.marchIntegers)) {
    const v = get(m, key);
    if (v === undefined) continue;
    const [lo, hi] = LIMITS[key];
    take(positiveInteger(c, v, join(P, key), hi, lo), (n) => (out[key] = n));
  }
  take(enumField(c, get(m, 'offset'), join(P, 'offset'), MARCH_OFFSETS, out.offset), (v) => (out.offset = v));
  const fiIn = get(m, 'frameIndex');
  if (fiIn !== undefined) take(integerInRange(c, fiIn, join(P, 'frameIndex'), 0, Number.MAX_SAFE_INTEGER), (v) => (out.frameIndex = v));
  take(booleanField(c, get(m, 'adaptive'), join(P, 'adaptive'), out.adaptive), (v) => (out.adaptive = v));
  const [sLo, sHi] = LIMITS.maxStepStretch;
  const stIn = get(m, 'maxStepStretch');
  if (stIn !== undefined) take(closedInterval(c, stIn, join(P, 'maxStepStretch'), sLo, sHi, ' (largest step as a multiple of the base step)'), (v) => (out.maxStepStretch = v));
  const edIn = get(m, 'emptyDensity');
  if (edIn !== undefined) take(nonNegative(c, edIn, join(P, 'emptyDensity')), (v) => (out.emptyDensity = v));
  take(booleanField(c, get(m, 'earlyExit'), join(P, 'earlyExit'), out.earlyExit), (v) => (out.earlyExit = v));
  const rbIn = get(m, 'radianceBudget');
  if (rbIn !== undefined) take(positive(c, rbIn, join(P, 'radianceBudget')), (v) => (out.radianceBudget = v));
  take(enumField(c, get(m, 'emptySpaceSkipping'), join(P, 'emptySpaceSkipping'), EMPTY_SPACE_SKIPPING, out.emptySpaceSkipping), (v) => (out.emptySpaceSkipping = v));
  const mlIn = get(m, 'maxLightDistance');
  if (mlIn !== undefined) take(positive(c, mlIn, join(P, 'maxLightDistance')), (v) => (out.maxLightDistance = v));
  const mcIn = get(m, 'macrocells');
  if (mcIn !== undefined) {
    const MP = join(P, 'macrocells');
    if (!isObject(mcIn)) { c.error(MP, 'not-object', `must be an object ({ texelsPerCell, altitudeSlices }), got ${describe(mcIn)}`); ok = false; }
    else {
      c.unknownKeys(mcIn, MP, KEYS.macrocells);
      for (const [key, hi] of [['texelsPerCell', 64], ['altitudeSlices', 64]]) {
        const v = get(mcIn, key);
        if (v !== undefined) take(integerInRange(c, v, join(MP, key), 1, hi), (n) => (out.macrocells[key] = n));
      }
    }
  }

  if (ok && quality === 'reference' && out.subpixel < REFERENCE_MIN_SUBPIXEL) {
    c.error(
      join(P, 'subpixel'),
      'out-of-range',
      `must be >= ${REFERENCE_MIN_SUBPIXEL} for quality "reference", which needs ${REFERENCE_MIN_SUBPIXEL}x${REFERENCE_MIN_SUBPIXEL} stratified sub-pixel rays per pixel, got ${out.subpixel}`,
    );
    ok = false;
  }
  if (quality === 'reference') {
    for (const key of /** @type {const} */ (['adaptive', 'earlyExit'])) {
      if (out[key] === true) {
        c.error(join(P, key), 'out-of-range', 'must be false for quality "reference": reference marches every step (no stretched steps, no early termination)');
        ok = false;
      }
    }
  }
  return ok ? out : null;
}

/** The cloud shadow product (lesson 06). @param {Collector} c @param {unknown} sh */
function checkShadow(c, sh) {
  const P = 'shadow', d = SHADOW_DEFAULTS;
  const out = { ...d, extents: [...d.extents] };
  if (sh === undefined) return out;
  if (!isObject(sh)) { c.error(P, 'not-object', `must be an object ({ mode, cascades, resolution, ... }), got ${describe(sh)}`); return null; }
  c.unknownKeys(sh, P, KEYS.shadow);
  let ok = true;
  const take = (v, set) => { if (v === null) ok = false; else set(v); };
  take(enumField(c, get(sh, 'mode'), join(P, 'mode'), SHADOW_MODES, out.mode), (v) => (out.mode = v));
  take(enumField(c, get(sh, 'update'), join(P, 'update'), SHADOW_UPDATES, out.update), (v) => (out.update = v));
  for (const [key, lo, hi] of [['cascades', 1, 4], ['slices', 2, 256], ['substeps', 1, 16], ['shortSteps', 0, 8]]) {
    const v = get(sh, key);
    if (v !== undefined) take(integerInRange(c, v, join(P, key), lo, hi), (n) => (out[key] = n));
  }
  const res = get(sh, 'resolution');
  if (res !== undefined) {
    take(integerInRange(c, res, join(P, 'resolution'), 8, 2048), (n) => {
      if ((n & (n - 1)) !== 0) { c.error(join(P, 'resolution'), 'not-power-of-two', `must be a power of two (texels per cascade side), got ${n}`); ok = false; }
      else out.resolution = n;
    });
  }
  const sd = get(sh, 'shortDistance');
  if (sd !== undefined) take(positive(c, sd, join(P, 'shortDistance')), (v) => (out.shortDistance = v));
  const ex = get(sh, 'extents');
  if (ex !== undefined) {
    if (!Array.isArray(ex)) { c.error(join(P, 'extents'), 'not-array', `must be an array of cascade half-widths in metres, got ${describe(ex)}`); ok = false; }
    else {
      const vals = ex.map((v, i) => positive(c, v, `${P}.extents[${i}]`));
      if (vals.some((v) => v === null)) ok = false;
      else {
        for (let i = 1; i < vals.length; i++) if (!(vals[i] > vals[i - 1])) {
          c.error(`${P}.extents[${i}]`, 'bad-order', `cascade extents must increase (${vals[i]} after ${vals[i - 1]})`); ok = false;
        }
        out.extents = vals;
      }
    }
  }
  if (ok && out.extents.length !== out.cascades) {
    c.error(join(P, 'extents'), 'bad-length', `must list one half-width per cascade: ${out.cascades} cascades, ${out.extents.length} extents`);
    ok = false;
  }
  return ok ? out : null;
}

/** @param {Collector} c @param {unknown} o */
function checkOutput(c, o) {
  const P = 'output';
  const d = CLOUD_CONFIG_DEFAULTS.output;
  if (o === undefined) return { toneMapping: d.toneMapping, exposure: d.exposure };
  if (!isObject(o)) {
    c.error(P, 'not-object', `must be an object ({ toneMapping, exposure }), got ${describe(o)}`);
    return null;
  }
  c.unknownKeys(o, P, KEYS.output);
  let toneMapping = /** @type {string | null} */ (d.toneMapping);
  const tm = get(o, 'toneMapping');
  if (tm !== undefined) {
    if (typeof tm !== 'string' || !TONE_MAPPINGS.includes(tm)) {
      c.error(join(P, 'toneMapping'), 'bad-enum', enumList(tm, TONE_MAPPINGS));
      toneMapping = null;
    } else toneMapping = tm;
  }
  const ex = get(o, 'exposure');
  const exposure = ex === undefined ? d.exposure : positive(c, ex, join(P, 'exposure'));
  if (toneMapping === null || exposure === null) return null;
  return { toneMapping, exposure };
}

// ---------------------------------------------------------------------------

/**
 * Validates and normalises a render-CLI cloud config. Pure; never throws.
 *
 * @param {unknown} config parsed JSON (or any JS value)
 * @param {{ baseDir?: string }} [options] baseDir: folder the config lives in;
 *   a relative `medium.density.file` / `medium.density.weatherMap.file` is resolved against it.
 * @returns {CloudConfigResult}
 */
export function validateCloudConfig(config, options = {}) {
  const c = new Collector();
  try {
    const opts = isObject(options) ? options : {};
    if (!isObject(config)) {
      c.error('', 'not-object', `the config must be a JSON object with camera, sun and medium, got ${describe(config)}`);
      return { ok: false, errors: c.errors, warnings: c.warnings, normalized: null };
    }
    c.unknownKeys(config, '', KEYS.root);
    const camera = checkCamera(c, get(config, 'camera'));
    const sun = checkSun(c, get(config, 'sun'));
    const medium = checkMedium(c, get(config, 'medium'), opts);
    const quality = checkQuality(c, get(config, 'quality'));
    const lighting = checkLighting(c, get(config, 'lighting'), quality);
    const march = checkMarch(c, get(config, 'march'), quality);
    const shadow = checkShadow(c, get(config, 'shadow'));
    const output = checkOutput(c, get(config, 'output'));
    // Macrocells and the shadow product are built over weather layers in a planar slab.
    const slabWeather = medium && medium.density.kind === 'weather' && medium.density.shell.kind === 'slab';
    if (medium && march && march.emptySpaceSkipping === 'macrocells' && !slabWeather) {
      c.error('march.emptySpaceSkipping', 'unsupported', '"macrocells" needs a weather density in a slab shell (the grid is built over the weather map and altitude bands)');
    }
    if (shadow && shadow.mode === 'map' && quality === 'reference') {
      c.error('shadow.mode', 'approximation-in-reference', '"map" must not be used in reference quality: the shadow product is a discretization of the sun ray (reference marches the sun)');
    }
    if (medium && sun && shadow && shadow.mode === 'map' && slabWeather) {
      const upIndex = medium.density.shell.up === 'y' ? 1 : 2;
      if (sun.directionToSun[upIndex] < 0.05) {
        c.error('sun.directionToSun', 'out-of-range', `the sun must be at least 0.05 above the slab's horizon (up component ${sun.directionToSun[upIndex].toFixed(3)}) for shadow.mode "map": its columns shear by 1/up`);
      }
    }
    // The radiance target is rgba16float (max 65504). Single scattering is bounded by E·max p (T ≤ 1,
    // albedo ≤ 1): refuse inputs that could overflow rather than write Inf. Scale E and output.exposure instead.
    if (medium && sun) {
      const ph = medium.phase, g = Math.max(...(ph.kind === 'dualLobe' ? [ph.g1, -ph.g2] : [Math.abs(ph.g ?? 0)]));
      const peak = ((1 + g) / (4 * Math.PI * (1 - g) ** 2)) * (ph.kind === 'cornetteShanks' ? 1.5 : 1);
      const octaves = lighting?.multipleScattering?.enabled ? lighting.multipleScattering.octaves : 1;
      const bound = Math.max(...sun.irradiance) * peak * octaves;
      if (bound > 60000) {
        c.error('sun.irradiance', 'out-of-range', `E·max p = ${bound.toExponential(2)} W m⁻² sr⁻¹ could overflow the rgba16float radiance target (max 65504); scale irradiance down and output.exposure up by the same factor`);
      }
    }
    if (medium && shadow && shadow.mode === 'map' && !slabWeather) {
      c.error('shadow.mode', 'unsupported', '"map" needs a weather density in a slab shell (the shadow volume is indexed by the slab\'s altitude)');
    }
    const bgIn = get(config, 'background');
    const background = bgIn === undefined ? /** @type {Vec3} */ ([...CLOUD_CONFIG_DEFAULTS.background]) : rgbNonNegative(c, bgIn, 'background');

    /** @type {NormalizedCloudConfig | null} */
    let normalized = null;
    if (c.errors.length === 0 && camera && sun && medium && lighting && shadow && quality !== null && march && output && background) {
      normalized = { camera, sun, medium, lighting, shadow, quality, march, output, background };
    }
    return { ok: c.errors.length === 0 && normalized !== null, errors: c.errors, warnings: c.warnings, normalized };
  } catch (err) {
    // Safety net: validation must never throw. Reaching here is a bug.
    const why = err instanceof Error ? err.message : 'unknown failure';
    c.errors.push({ path: '', code: 'internal', message: `(config): internal validator error: ${why}` });
    return { ok: false, errors: c.errors, warnings: c.warnings, normalized: null };
  }
}

/**
 * Deterministic JSON: object keys sorted (code-unit order), arrays in order,
 * `undefined`/function members dropped as JSON.stringify does. For hashing.
 * Throws TypeError on cycles.
 * @param {unknown} value
 * @returns {string}
 */
export function canonicalJSON(value) {
  /** @type {Set<object>} */
  const stack = new Set();
  /** @param {unknown} v @param {boolean} inArray @returns {string | undefined} */
  const enc = (v, inArray) => {
    if (v !== null && typeof v === 'object' && typeof (/** @type {any} */ (v).toJSON) === 'function') v = /** @type {any} */ (v).toJSON();
    if (v === undefined || typeof v === 'function' || typeof v === 'symbol') return inArray ? 'null' : undefined;
    if (v === null || typeof v !== 'object') return JSON.stringify(v);
    if (stack.has(v)) throw new TypeError('canonicalJSON: cyclic structure');
    stack.add(v);
    let s;
    if (Array.isArray(v)) {
      s = `[${v.map((e) => enc(e, true)).join(',')}]`;
    } else {
      const parts = [];
      for (const k of Object.keys(v).sort()) {
        const e = enc(/** @type {any} */ (v)[k], false);
        if (e !== undefined) parts.push(`${JSON.stringify(k)}:${e}`);
      }
      s = `{${parts.join(',')}}`;
    }
    stack.delete(v);
    return s;
  };
  return enc(value, true) ?? 'null';
}
