// Normalization and the cross-field physics rules of the cloud config — what a JSON Schema cannot
// say: derived fields (the other field of view, merged altitude bands, unit vectors, rgb expansion),
// defaults that depend on other fields (the quality preset's march, the planet centre), and rules
// between fields (ordering, disjoint layers, weights that sum to one, grey extinction, refusals in
// reference quality, what the shadow product and macrocells support, half-float overflow).
// Runs on structurally valid sections only (structure.js reported the rest).
import { QUALITY_PRESETS, REFERENCE_MIN_SUBPIXEL, MACROCELL_DEFAULTS, SHADOW_DEFAULTS, NODE_DEFAULTS, TEMPORAL_DEFAULTS, NODE_TEMPORAL, TIER_TEMPORAL, TIER_SHADOW } from './presets.js';
import { LIMITS } from './schema.js';
import { describe } from './structure.js';
import { SHADOW_MIN_SUN_UP } from '../shadow/shadowLayout.js';
import { filePath } from './paths.js';
import { firstBadValue, isDensity } from './dataValues.js';
import { weatherDensity } from './weatherRules.js';
import { worstSunFluxRatio } from '../medium/energy.js';
import { scatteringOctaves, escapeKappa } from '../medium/shell.js';
export { resolveRelativePath } from './paths.js';

const DEG = Math.PI / 180;
const deriveFov = (fovDeg, ratio) => (2 * Math.atan(Math.tan((fovDeg * DEG) / 2) * ratio)) / DEG;
const idx = (base, i) => `${base}[${i}]`;
const clone = (v) => (v && typeof v === 'object' && !ArrayBuffer.isView(v) && !v.isTexture ? structuredClone(v) : v);

/** Unit vector of `v`, robust to overflow/underflow; null for the zero vector. */
function unitVector(v) {
  const m = Math.max(Math.abs(v[0]), Math.abs(v[1]), Math.abs(v[2]));
  if (!(m > 0) || !Number.isFinite(m)) return null;
  const s = [v[0] / m, v[1] / m, v[2] / m], len = Math.hypot(s[0], s[1], s[2]);
  return [s[0] / len, s[1] / len, s[2] / len];
}
/** Normalise for the output, bit-identical when already unit length (normalisation is idempotent). */
function normalizeForOutput(v) {
  const len = Math.hypot(v[0], v[1], v[2]);
  return Math.abs(len - 1) <= 4 * Number.EPSILON ? [v[0], v[1], v[2]] : unitVector(v);
}
const crossLength = (a, b) => Math.hypot(a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]);
const rgb = (v) => (typeof v === 'number' ? [v, v, v] : [...v]);

/** Issue collector with a view of which paths failed structurally. */
export class Rules {
  constructor(structural) { this.errors = []; this.warnings = []; this.bad = structural.map((e) => e.path); }
  error(path, code, text) { this.errors.push({ path, code, message: `${path || '(config)'}: ${text}` }); }
  warn(path, code, text) { this.warnings.push({ path, code, message: `${path || '(config)'}: ${text}` }); }
  /** True when nothing at or below `path` failed the schema. */
  ok(path) { return !this.bad.some((p) => p === path || p.startsWith(`${path}.`) || p.startsWith(`${path}[`)); }
  /** True when `path` itself (not necessarily what is below it) passed the schema. */
  okHere(path) { return !this.bad.includes(path); }
}

export function camera(R, cam) {
  const P = 'camera', ok = (k) => R.ok(`${P}.${k}`);
  const position = cam.position, target = cam.target, upRaw = cam.up ?? [0, 0, 1];
  let good = R.ok(P), viewDir = null, up = null;
  if (ok('position') && ok('target')) {
    if (position.every((v, i) => v === target[i])) { R.error(`${P}.target`, 'zero-length', 'must differ from camera.position (the view direction would have zero length)'); good = false; }
    else {
      let d = target.map((t, i) => t - position[i]);
      if (!d.every(Number.isFinite)) d = target.map((t, i) => t / 2 - position[i] / 2);
      viewDir = unitVector(d);
    }
  }
  if (ok('up')) {
    up = normalizeForOutput(upRaw);
    if (!up) { R.error(`${P}.up`, 'zero-length', 'must be a non-zero vector'); good = false; }
    else if (viewDir && crossLength(unitVector(upRaw), viewDir) < LIMITS.parallelEpsilon) {
      R.error(`${P}.up`, 'parallel', 'must not be parallel to the view direction (camera.target - camera.position)'); good = false;
    }
  }
  let fovX = cam.fovXDeg ?? null, fovY = cam.fovYDeg ?? null;
  if (ok('fovXDeg') && ok('fovYDeg')) {
    if (fovX === null && fovY === null) { R.error(`${P}.fovXDeg`, 'required', 'exactly one of camera.fovXDeg or camera.fovYDeg is required (degrees, 0 < fov < 180)'); good = false; }
    else if (ok('width') && ok('height')) {
      if (fovX !== null && fovY !== null) {
        const derivedY = deriveFov(fovX, cam.height / cam.width);
        if (!(Math.abs(derivedY - fovY) <= LIMITS.fovRelativeTolerance * Math.abs(fovY))) {
          R.error(`${P}.fovYDeg`, 'conflict', `conflicts with camera.fovXDeg: give exactly one of fovXDeg / fovYDeg (for width ${cam.width}, height ${cam.height} and fovXDeg ${fovX}, fovYDeg would be ${derivedY})`);
          good = false;
        }
      } else if (fovX !== null) fovY = deriveFov(fovX, cam.height / cam.width);
      else fovX = deriveFov(fovY, cam.width / cam.height);
    }
  }
  if (ok('near') && ok('far') && !(cam.far > cam.near)) { R.error(`${P}.far`, 'bad-order', `must be greater than camera.near (${cam.near}), got ${cam.far}`); good = false; }
  return good ? { position: [...position], target: [...target], up, fovXDeg: fovX, fovYDeg: fovY, width: cam.width, height: cam.height, near: cam.near, far: cam.far } : null;
}

export function sun(R, s) {
  if (!R.ok('sun.directionToSun')) return null;
  const dir = normalizeForOutput(s.directionToSun);
  if (!dir) { R.error('sun.directionToSun', 'zero-length', 'must be a non-zero vector pointing towards the sun'); return null; }
  return R.ok('sun') ? { directionToSun: dir, irradiance: rgb(s.irradiance) } : null;
}

function boxBounds(R, d, P) {
  let ok = true;
  for (let i = 0; i < 3; i++) if (!(d.boundsMax[i] > d.boundsMin[i])) {
    const w = i === 2 ? `top must be above base (boundsMin[2] = ${d.boundsMin[2]})` : `must be greater than boundsMin[${i}] (${d.boundsMin[i]})`;
    R.error(idx(`${P}.boundsMax`, i), 'bad-order', `${w}, got ${d.boundsMax[i]}`); ok = false;
  }
  return ok;
}

export function density(R, d, options, mode, betaT) {
  const P = 'medium.density';
  if (d.kind === 'weather') return weatherDensity(R, d, P, options, mode, betaT);
  if (!R.ok(P)) return null;
  if (!boxBounds(R, d, P)) return null;
  if (d.kind === 'grid') {
    const grid = { kind: 'grid', dims: [...d.dims], boundsMin: [...d.boundsMin], boundsMax: [...d.boundsMax] };
    if (d.file !== undefined && d.data !== undefined) { R.error(`${P}.data`, 'conflict', 'give exactly one of medium.density.file and medium.density.data'); return null; }
    if (d.data !== undefined) {
      const need = d.dims[0] * d.dims[1] * d.dims[2];
      if (!(d.data instanceof Float32Array) || d.data.length !== need) { R.error(`${P}.data`, 'bad-length', `must be a Float32Array of ${need} densities (dims ${d.dims.join('×')}), got ${describe(d.data)}`); return null; }
      const bad = firstBadValue(d.data, 'density', isDensity);
      if (bad >= 0) { R.error(`${P}.data`, 'bad-value', `value ${d.data[bad]} at index ${bad} is not a finite non-negative density`); return null; }
      return { ...grid, data: d.data };
    }
    if (mode === 'params') { R.error(d.file === undefined ? `${P}.data` : `${P}.file`, d.file === undefined ? 'required' : 'unsupported', 'clouds() needs the grid as data (a Float32Array of dims[0]·dims[1]·dims[2] densities); files are read by the render CLI'); return null; }
    if (d.file === undefined) { R.error(`${P}.file`, 'required', 'is required and must be a non-empty path to a float32 little-endian volume (required for kind "grid")'); return null; }
    const file = filePath(R, d.file, `${P}.file`, options.baseDir);
    return file === null ? null : { kind: 'grid', file, dims: grid.dims, boundsMin: grid.boundsMin, boundsMax: grid.boundsMax };
  }
  return { kind: 'box', value: d.value ?? 1, boundsMin: [...d.boundsMin], boundsMax: [...d.boundsMax] };
}

export function phase(R, ph) {
  if (ph === undefined || ph.kind === 'isotropic') return { kind: 'hg', g: 0 };
  if (ph.kind === 'hg' || ph.kind === 'cornetteShanks') return { kind: ph.kind, g: ph.g };
  if (!(Math.abs(ph.w1 + ph.w2 - 1) <= LIMITS.weightsSumTolerance)) {
    R.error('medium.phase.w1', 'weights-sum', `medium.phase.w1 + medium.phase.w2 must equal 1 (within ${LIMITS.weightsSumTolerance}), got ${ph.w1} + ${ph.w2} = ${ph.w1 + ph.w2}`);
    return null;
  }
  return { kind: 'dualLobe', g1: ph.g1, g2: ph.g2, w1: ph.w1, w2: ph.w2 };
}

export function medium(R, m, options, mode) {
  const betaS = R.ok('medium.betaS') ? rgb(m.betaS) : null, betaA = R.ok('medium.betaA') ? rgb(m.betaA) : null;
  const betaT = betaS && betaA ? betaS[0] + betaA[0] : NaN;   // a layer's opticalDepth derives its densityScale from it
  const dens = R.ok('medium.density') || (m.density?.kind === 'weather' && R.okHere('medium.density') && R.okHere('medium.density.kind')) ? density(R, m.density, options, mode, betaT) : null;
  let ok = !!(dens && betaS && betaA);
  // The kernels carry one transmittance per ray (the target's alpha), so extinction must be grey;
  // colour lives in the scattering albedo (chromatic betaS with betaA compensating).
  if (betaS && betaA) {
    const t = betaS.map((v, i) => v + betaA[i]);
    if (Math.abs(t[1] - t[0]) > 1e-9 * Math.max(t[0], 1e-30) || Math.abs(t[2] - t[0]) > 1e-9 * Math.max(t[0], 1e-30)) {
      R.error('medium.betaA', 'chromatic-extinction', `betaS + betaA must be equal in r, g and b (grey extinction), got [${t.join(', ')}]; put colour in betaS and balance it with betaA`); ok = false;
    }
    if (t.every((v) => v === 0)) R.warn('medium', 'vacuum', 'betaS + betaA is zero in every channel: the medium is a vacuum and renders nothing');
  }
  const ph = R.ok('medium.phase') ? phase(R, m.phase) : null;
  return ok && ph ? { density: dens, betaS, betaA, phase: ph } : null;
}

export function lighting(R, l = {}, quality) {
  const reference = quality === 'reference', tier = QUALITY_PRESETS[quality].lighting;
  const ms = { ...tier.multipleScattering, ...(l.multipleScattering ?? {}) };
  const pw = { ...tier.powder, ...(l.powder ?? {}) };
  const sky = { ...tier.skyLight, ...(l.skyLight ?? {}) };
  let ok = R.ok('lighting');
  for (const [path, on] of [['lighting.multipleScattering.enabled', ms.enabled], ['lighting.powder.enabled', pw.enabled], ['lighting.skyLight.enabled', sky.enabled]]) {
    if (on === true && reference) { R.error(path, 'approximation-in-reference', 'must be false in reference quality: reference mode is single scattering only'); ok = false; }
  }
  return ok ? { columnSteps: l.columnSteps ?? tier.columnSteps, multipleScattering: ms, powder: pw, skyLight: sky } : null;
}

/** The sky: radiance over the upper hemisphere and either the ground's albedo or its radiance. */
export function sky(R, s = {}) {
  if (!R.ok('sky')) return null;
  if (s.groundAlbedo !== undefined && s.groundRadiance !== undefined) { R.error('sky.groundRadiance', 'conflict', 'give sky.groundAlbedo or sky.groundRadiance, not both'); return null; }
  const radiance = s.radiance === undefined ? [0, 0, 0] : rgb(s.radiance);
  // One ground source in the normalized form too, so it re-validates.
  return s.groundRadiance !== undefined ? { radiance, groundRadiance: rgb(s.groundRadiance) } : { radiance, groundAlbedo: s.groundAlbedo ?? 0 };
}

export function march(R, m = {}, quality, maxDistanceDefault) {
  const { lighting: _lighting, ...preset } = QUALITY_PRESETS[quality];
  const out = { ...preset, frameIndex: 0, maxDistance: maxDistanceDefault, ...m, macrocells: { ...MACROCELL_DEFAULTS, ...(m.macrocells ?? {}) } };
  // The sun and column samples follow the first-sample offset unless the config or the tier sets their own.
  out.lightOffset ??= out.offset;
  const keys = ['primarySteps', 'lightSteps', 'subpixel', 'offset', 'lightOffset', 'frameIndex', 'adaptive', 'maxStepStretch', 'emptyDensity', 'earlyExit',
    'radianceBudget', 'thickSteps', 'maxStepOpticalDepth', 'maxSubsteps', 'emptySpaceSkipping', 'maxLightDistance', 'maxDistance', 'macrocells'];
  let ok = R.ok('march');
  if (quality === 'reference') {
    if (R.ok('march.subpixel') && out.subpixel < REFERENCE_MIN_SUBPIXEL) {
      R.error('march.subpixel', 'out-of-range', `must be >= ${REFERENCE_MIN_SUBPIXEL} for quality "reference", which needs ${REFERENCE_MIN_SUBPIXEL}x${REFERENCE_MIN_SUBPIXEL} stratified sub-pixel rays per pixel, got ${out.subpixel}`); ok = false;
    }
    for (const key of ['adaptive', 'earlyExit']) if (out[key] === true) {
      R.error(`march.${key}`, 'out-of-range', 'must be false for quality "reference": reference marches every step (no stretched steps, no early termination)'); ok = false;
    }
  }
  return ok ? Object.fromEntries(keys.map((k) => [k, out[k]])) : null;
}

export function shadow(R, sh = {}) {
  const out = { ...SHADOW_DEFAULTS, ...sh, extents: [...(sh.extents ?? SHADOW_DEFAULTS.extents)] };
  let ok = R.ok('shadow');
  if (R.ok('shadow.resolution') && (out.resolution & (out.resolution - 1)) !== 0) { R.error('shadow.resolution', 'not-power-of-two', `must be a power of two (texels per cascade side), got ${out.resolution}`); ok = false; }
  if (R.ok('shadow.extents')) {
    for (let i = 1; i < out.extents.length; i++) if (!(out.extents[i] > out.extents[i - 1])) {
      R.error(`shadow.extents[${i}]`, 'bad-order', `cascade extents must increase (${out.extents[i]} after ${out.extents[i - 1]})`); ok = false;
    }
    if (ok && out.extents.length !== out.cascades) { R.error('shadow.extents', 'bad-length', `must list one half-width per cascade: ${out.cascades} cascades, ${out.extents.length} extents`); ok = false; }
  }
  return ok ? out : null;
}

/** The temporal section over its defaults. */
export function temporal(R, t = {}) {
  if (!R.ok('temporal')) return null;
  // One decay length: in pixels or as an angle, never both (one would be ignored in silence).
  if (t.motionDegrees !== undefined && t.motionPixels !== undefined) {
    R.error('temporal.motionDegrees', 'conflict', `gives the count decay's length as an angle (${t.motionDegrees}°) and temporal.motionPixels gives it in pixels (${t.motionPixels}); give one`);
    return null;
  }
  const out = { ...TEMPORAL_DEFAULTS, ...t };
  if (out.motionDegrees !== undefined) delete out.motionPixels;
  return out;
}

/** Rules between sections, after each section normalized. */
const energyCache = new Map();
/** worstSunFluxRatio, memoized (≈ 9 ms per new phase and octave set on a CI core; a panel slider makes a new one per value). */
function octaveEnergy(phase, octaves, kappa) {
  const key = JSON.stringify([phase, octaves, kappa]);
  if (!energyCache.has(key)) { if (energyCache.size > 256) energyCache.clear(); energyCache.set(key, worstSunFluxRatio(phase, octaves, kappa)); }
  return energyCache.get(key);
}

export function crossRules(R, { medium: med, march: mar, shadow: sh, sun: s, lighting: lit, quality, temporal: tem = null, sunIsLight = false }) {
  if (tem && tem.route !== 'full' && quality === 'reference') {
    R.error('temporal.route', 'approximation-in-reference', `"${tem.route}" must not be used in reference quality: reference marches every pixel every frame (set temporal.route "full")`);
  }
  const slabWeather = med && med.density.kind === 'weather' && med.density.shell.kind === 'slab';
  if (med && mar && mar.emptySpaceSkipping === 'macrocells' && !slabWeather) {
    R.error('march.emptySpaceSkipping', 'unsupported', '"macrocells" needs a weather density in a slab shell (the grid is built over the weather map and altitude bands)');
  }
  if (sh && sh.mode !== 'march' && quality === 'reference') {
    R.error('shadow.mode', 'approximation-in-reference', `"${sh.mode}" must not be used in reference quality: the shadow product is a discretization of the sun ray (reference marches the sun)`);
  }
  // A static sun too low for the product is refused; a light that moves there at run time is handled
  // by the product itself (it stops refreshing and the march takes the sun over).
  if (med && s && sh && sh.mode === 'map' && slabWeather && Array.isArray(s.directionToSun) && !sunIsLight) {
    const up = med.density.shell.up === 'y' ? 1 : 2;
    if (s.directionToSun[up] < SHADOW_MIN_SUN_UP) {
      R.error('sun.directionToSun', 'out-of-range', `the sun must be at least ${SHADOW_MIN_SUN_UP} above the slab's horizon (up component ${s.directionToSun[up].toFixed(3)}) for shadow.mode "map": its columns shear by 1/up`);
    }
  }
  // The real-time tiers' radiance target is rgba16float (max 65504). Single scattering is bounded by E·max p
  // (T ≤ 1, albedo ≤ 1): refuse inputs that could overflow rather than write Inf. Scale E and the exposure
  // instead. Reference quality writes float32 radiance (cloudRadianceReference), so the bound does not apply.
  if (med && s && quality !== 'reference') {
    const bound = irradianceBound(med.phase, lit, s.irradiance);
    if (bound > 60000) R.error('sun.irradiance', 'out-of-range', `E·max p = ${bound.toExponential(2)} W m⁻² sr⁻¹ could overflow the rgba16float radiance target (max 65504); scale irradiance down and the exposure up by the same factor`);
  }
  // Energy: with albedo ≤ 1 the octaves must not send more flux out of a slab than the sun brings in
  // (medium/energy.js; checked over its grid of optical depths and sun elevations for this phase).
  if (med && lit && lit.multipleScattering.enabled) {
    const worst = octaveEnergy(med.phase, scatteringOctaves(lit), escapeKappa(lit));
    if (worst.ratio > 1 + 1e-9) {
      R.error('lighting.multipleScattering', 'energy', `octaves (${lit.multipleScattering.octaves}, a ${lit.multipleScattering.a}, b ${lit.multipleScattering.b}, c ${lit.multipleScattering.c}) ${escapeKappa(lit) === Infinity ? '' : `escape-weighted with κ ${lit.multipleScattering.kappa} `}with this phase send ${worst.ratio.toFixed(3)}× the incident sun flux out of a slab of optical depth ${worst.tau} at sun cosine ${worst.muSun} (must be ≤ 1 with albedo ≤ 1); lower b or the octave count, or raise a`);
    }
  }
  if (med && sh && sh.mode === 'map' && !slabWeather) {
    R.error('shadow.mode', 'unsupported', '"map" needs a weather density in a slab shell (the shadow volume is indexed by the slab\'s altitude)');
  }
}

/** E·max p·octaves: the largest single-scattered radiance a sample can add (W m⁻² sr⁻¹). */
export function irradianceBound(ph, lit, irradiance) {
  const g = Math.max(...(ph.kind === 'dualLobe' ? [ph.g1, -ph.g2] : [Math.abs(ph.g ?? 0)]));
  const peak = ((1 + g) / (4 * Math.PI * (1 - g) ** 2)) * (ph.kind === 'cornetteShanks' ? 1.5 : 1);
  const octaves = lit?.multipleScattering?.enabled ? lit.multipleScattering.octaves : 1;
  return Math.max(...irradiance) * peak * octaves;
}

/**
 * A temporal section without the count-decay length `given` replaces: a length in either unit
 * (motionPixels, motionDegrees) replaces the other unit's, since a section holds one (temporal() above).
 * @param {object} base a temporal section (a tier's, or normalized) @param {object} [given] the fields laid over it
 */
export function withoutReplacedDecayLength(base, given) {
  const t = { ...base }, has = (k) => given !== null && typeof given === 'object' && given[k] !== undefined;
  if (has('motionPixels')) delete t.motionDegrees;
  if (has('motionDegrees')) delete t.motionPixels;
  return t;
}

/** Params of the clouds() node: the app's sections over NODE_DEFAULTS, section by section (only absent ones are filled); temporal and shadow field by field over the tier's. */
export function withNodeDefaults(p) {
  const isObj = (v) => v !== null && typeof v === 'object' && !Array.isArray(v);
  if (!isObj(p)) return p;
  const pick = (v, d) => (v === undefined ? clone(d) : v);
  // The tier's temporal route and shadow under the app's fields, field by field: an app that sets one
  // field (temporal.historyFilter, shadow.resolution) keeps the rest of its tier's section, not the
  // config defaults (route "full", the marched sun) in silence.
  // A field set to undefined counts as not given (the tier's value stays).
  const over = (v, d) => (isObj(v) ? { ...clone(d), ...Object.fromEntries(Object.entries(v).filter(([, x]) => x !== undefined)) } : pick(v, d));
  const med = p.medium;
  return {
    ...p,
    quality: pick(p.quality, NODE_DEFAULTS.quality),
    sun: pick(p.sun, NODE_DEFAULTS.sun),
    temporal: over(p.temporal, withoutReplacedDecayLength(TIER_TEMPORAL[p.quality ?? NODE_DEFAULTS.quality] ?? NODE_TEMPORAL, p.temporal)),
    shadow: over(p.shadow, TIER_SHADOW[p.quality ?? NODE_DEFAULTS.quality] ?? TIER_SHADOW[NODE_DEFAULTS.quality]),
    medium: med === undefined ? clone(NODE_DEFAULTS.medium) : !isObj(med) ? med : {
      ...med, density: pick(med.density, NODE_DEFAULTS.medium.density), betaS: pick(med.betaS, NODE_DEFAULTS.medium.betaS),
      betaA: pick(med.betaA, NODE_DEFAULTS.medium.betaA), phase: pick(med.phase, NODE_DEFAULTS.medium.phase) },
  };
}
