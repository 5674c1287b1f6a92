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
 * @typedef {{ primarySteps: number, lightSteps: number, subpixel: number }} MarchSettings
 * @typedef {{ multipleScattering: boolean, powder: boolean, ambient: boolean }} Approximations
 * @typedef {MarchSettings & { approximations: Approximations }} QualityPreset
 *
 * @typedef {{ kind: 'grid', file: string, dims: Vec3, boundsMin: Vec3, boundsMax: Vec3 }
 *         | { kind: 'box', value: number, boundsMin: Vec3, boundsMax: Vec3 }} NormalizedDensity
 * @typedef {{ kind: 'hg', g: number }
 *         | { kind: 'dualLobe', g1: number, g2: number, w1: number, w2: number }} NormalizedPhase
 *
 * @typedef {{
 *   camera: { position: Vec3, target: Vec3, up: Vec3, fovXDeg: number, fovYDeg: number,
 *             width: number, height: number, near: number, far: number },
 *   sun: { directionToSun: Vec3, irradiance: Vec3 },
 *   medium: { density: NormalizedDensity, betaS: Vec3, betaA: Vec3, phase: NormalizedPhase },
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
  approximations: { multipleScattering: false, powder: false, ambient: false },
};

/**
 * Quality presets. Adding a tier is one entry, e.g.
 * `fast: { ...REFERENCE_PRESET, primarySteps: 64, approximations: { ...REFERENCE_PRESET.approximations, powder: true } }`.
 * @type {Readonly<Record<string, QualityPreset>>}
 */
export const QUALITY_PRESETS = deepFreeze({
  reference: { ...REFERENCE_PRESET },
});

/** Minimum sub-pixel ray count per axis for the reference tier (4×4 stratified). */
const REFERENCE_MIN_SUBPIXEL = 4;

export const TONE_MAPPINGS = deepFreeze(['agx', 'aces', 'neutral', 'none']);
export const DENSITY_KINDS = deepFreeze(['grid', 'box']);
export const PHASE_KINDS = deepFreeze(['hg', 'isotropic', 'dualLobe']);

/** Defaults for every optional field. Required fields have no entry here. */
export const CLOUD_CONFIG_DEFAULTS = deepFreeze({
  camera: { up: [0, 0, 1] },
  medium: {
    density: { box: { value: 1 } },
    phase: { kind: 'hg', g: 0 },
  },
  quality: 'reference',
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
});

const KEYS = {
  root: ['camera', 'sun', 'medium', 'quality', 'march', 'output', 'background'],
  camera: ['position', 'target', 'up', 'fovXDeg', 'fovYDeg', 'width', 'height', 'near', 'far'],
  sun: ['directionToSun', 'irradiance'],
  medium: ['density', 'betaS', 'betaA', 'phase'],
  densityGrid: ['kind', 'file', 'dims', 'boundsMin', 'boundsMax'],
  densityBox: ['kind', 'value', 'boundsMin', 'boundsMax'],
  densityAny: ['kind', 'file', 'dims', 'value', 'boundsMin', 'boundsMax'],
  phaseHg: ['kind', 'g'],
  phaseIso: ['kind'],
  phaseDual: ['kind', 'g1', 'g2', 'w1', 'w2'],
  phaseAny: ['kind', 'g', 'g1', 'g2', 'w1', 'w2'],
  march: ['primarySteps', 'lightSteps', 'subpixel'],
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
 * Array of exactly 3 elements, each validated by `each`.
 * @param {Collector} c @param {unknown} v @param {string} path @param {string} what
 * @param {(c: Collector, e: unknown, p: string) => number | null} each
 * @returns {Vec3 | null}
 */
function vec3(c, v, path, what, each) {
  if (v === undefined) {
    c.error(path, 'required', `is required and must be ${what}`);
    return null;
  }
  if (!Array.isArray(v)) {
    c.error(path, 'not-array', `must be ${what}, got ${describe(v)}`);
    return null;
  }
  if (v.length !== 3) {
    c.error(path, 'bad-length', `must be ${what}, got ${describe(v)}`);
    return null;
  }
  const out = [];
  let ok = true;
  for (let i = 0; i < 3; i++) {
    const n = each(c, v[i], idx(path, i));
    if (n === null) ok = false;
    out.push(n);
  }
  return ok ? /** @type {Vec3} */ (out) : null;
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

/** @param {Collector} c @param {unknown} den @param {{ baseDir?: unknown }} options */
function checkDensity(c, den, options) {
  const P = 'medium.density';
  if (den === undefined) {
    c.error(P, 'required', 'is required and must be an object ({ kind: "grid" | "box", ... })');
    return null;
  }
  if (!isObject(den)) {
    c.error(P, 'not-object', `must be an object ({ kind: "grid" | "box", ... }), got ${describe(den)}`);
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
    const fileIn = get(den, 'file');
    /** @type {string | null} */
    let file = null;
    if (fileIn === undefined) c.error(join(P, 'file'), 'required', 'is required for kind "grid" and must be a non-empty path to a float32 little-endian volume');
    else if (typeof fileIn !== 'string') c.error(join(P, 'file'), 'not-string', `must be a non-empty string path, got ${describe(fileIn)}`);
    else if (fileIn.length === 0) c.error(join(P, 'file'), 'empty', 'must be a non-empty string path');
    else file = fileIn;
    const dims = vec3(c, get(den, 'dims'), join(P, 'dims'), `an array of 3 positive integers <= ${LIMITS.maxGridDim}`, (cc, e, p) =>
      positiveInteger(cc, e, p, LIMITS.maxGridDim),
    );
    if (file === null || !dims || !boundsOk || !boundsMin || !boundsMax) return null;
    const baseDir = options.baseDir;
    if (typeof baseDir === 'string' && baseDir.length > 0) file = resolveRelativePath(baseDir, file);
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
    c.error(P, 'not-object', `must be an object ({ kind: "hg" | "isotropic" | "dualLobe", ... }), got ${describe(ph)}`);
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

/** @param {Collector} c @param {unknown} m @param {string | null} quality @returns {MarchSettings | null} */
function checkMarch(c, m, quality) {
  const P = 'march';
  const preset = QUALITY_PRESETS[quality ?? CLOUD_CONFIG_DEFAULTS.quality];
  /** @type {MarchSettings} */
  const out = { primarySteps: preset.primarySteps, lightSteps: preset.lightSteps, subpixel: preset.subpixel };
  if (m === undefined) return out;
  if (!isObject(m)) {
    c.error(P, 'not-object', `must be an object ({ primarySteps, lightSteps, subpixel }), got ${describe(m)}`);
    return null;
  }
  c.unknownKeys(m, P, KEYS.march);
  let ok = true;
  for (const key of /** @type {(keyof MarchSettings)[]} */ (KEYS.march)) {
    const v = get(m, key);
    if (v === undefined) continue;
    const [lo, hi] = LIMITS[key];
    const n = positiveInteger(c, v, join(P, key), hi, lo);
    if (n === null) ok = false;
    else out[key] = n;
  }
  if (ok && quality === 'reference' && out.subpixel < REFERENCE_MIN_SUBPIXEL) {
    c.error(
      join(P, 'subpixel'),
      'out-of-range',
      `must be >= ${REFERENCE_MIN_SUBPIXEL} for quality "reference", which needs ${REFERENCE_MIN_SUBPIXEL}x${REFERENCE_MIN_SUBPIXEL} stratified sub-pixel rays per pixel, got ${out.subpixel}`,
    );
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
 *   a relative `medium.density.file` is resolved against it.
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
    const march = checkMarch(c, get(config, 'march'), quality);
    const output = checkOutput(c, get(config, 'output'));
    const bgIn = get(config, 'background');
    const background = bgIn === undefined ? /** @type {Vec3} */ ([...CLOUD_CONFIG_DEFAULTS.background]) : rgbNonNegative(c, bgIn, 'background');

    const ok = c.errors.length === 0;
    /** @type {NormalizedCloudConfig | null} */
    let normalized = null;
    if (ok && camera && sun && medium && quality !== null && march && output && background) {
      normalized = { camera, sun, medium, quality, march, output, background };
    }
    return { ok: ok && normalized !== null, errors: c.errors, warnings: c.warnings, normalized };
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
