// Normalization and the cross-field physics rules of the cloud config — what a JSON Schema cannot
// say: derived fields (the other field of view, merged altitude bands, unit vectors, rgb expansion),
// defaults that depend on other fields (the quality preset's march, the planet centre), and rules
// between fields (ordering, disjoint layers, weights that sum to one, grey extinction, refusals in
// reference quality, what the shadow product and macrocells support, half-float overflow).
// Runs on structurally valid sections only (structure.js reported the rest).
import { QUALITY_PRESETS, REFERENCE_MIN_SUBPIXEL, LAYER_DEFAULTS, LAYER_PRESETS, MACROCELL_DEFAULTS, SHADOW_DEFAULTS, NODE_DEFAULTS } from './presets.js';
import { LIMITS } from './schema.js';
import { describe } from './structure.js';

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

/**
 * Joins a relative file onto a base directory and collapses `.`/`..` segments, by hand so this
 * module stays browser-safe.
 */
export function resolveRelativePath(baseDir, file) {
  if (file.startsWith('/') || /^[A-Za-z]:[\\/]/.test(file)) return file;
  const joined = `${baseDir.replace(/\/+$/, '')}/${file}`, absolute = joined.startsWith('/'), out = [];
  for (const seg of joined.split('/')) {
    if (seg === '' || seg === '.') continue;
    if (seg === '..') { if (out.length > 0 && out[out.length - 1] !== '..') out.pop(); else if (!absolute) out.push('..'); continue; }
    out.push(seg);
  }
  const body = out.join('/');
  return absolute ? `/${body}` : body || '.';
}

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

function filePath(R, file, path, baseDir) {
  if (file.length === 0) { R.error(path, 'empty', 'must be a non-empty string path'); return null; }
  return typeof baseDir === 'string' && baseDir.length > 0 ? resolveRelativePath(baseDir, file) : file;
}

/** A layer with its preset (if named) underneath and every default filled. */
function resolvedLayer(L) {
  const base = L.preset ? LAYER_PRESETS[L.preset] : LAYER_DEFAULTS, out = {};
  for (const key of ['channel', 'base', 'top', 'cloudType', 'coverage', 'precipitation', 'anvilBias', 'densityScale', 'shapeScale', 'detailScale', 'erosion']) {
    out[key] = L[key] ?? base[key] ?? LAYER_DEFAULTS[key];
  }
  out.profile = { ...LAYER_DEFAULTS.profile, ...base.profile, ...L.profile };
  out.motion = Object.fromEntries(Object.keys(LAYER_DEFAULTS.motion).map((k) => [k, [...(L.motion?.[k] ?? base.motion?.[k] ?? LAYER_DEFAULTS.motion[k])]]));
  out.turbulence = { ...LAYER_DEFAULTS.turbulence, ...base.turbulence, ...L.turbulence };
  return out;
}

function layers(R, list, P, shell) {
  const n = list.length, out = [];
  let ok = true;
  list.forEach((raw, i) => {
    const Pi = idx(P, i);
    if (!R.ok(Pi)) { ok = false; out.push(null); return; }
    const L = resolvedLayer(raw);
    if (raw.index !== undefined && raw.index > n - 1) { R.error(`${Pi}.index`, 'out-of-range', `must be an integer in 0..${n - 1}, got ${raw.index}`); ok = false; }
    if (!(L.top > L.base)) { R.error(`${Pi}.top`, 'bad-order', `top must be above base (${Pi}.base = ${L.base}), got ${L.top}`); ok = false; }
    if (L.profile.rampUp + L.profile.rampDown > 1) {
      R.error(`${Pi}.profile.rampDown`, 'out-of-range', `rampUp + rampDown must be <= 1 (the ramps are fractions of one layer thickness), got ${L.profile.rampUp} + ${L.profile.rampDown} = ${L.profile.rampUp + L.profile.rampDown}`);
      ok = false;
    }
    for (const [key, v] of Object.entries(L.motion)) {
      const mag = Math.hypot(...v);
      if (!(mag <= LIMITS.maxRelativeMotion)) {
        R.error(`${Pi}.motion.${key}`, 'out-of-range', `must have magnitude <= ${LIMITS.maxRelativeMotion} m/s (bounded relative motion on top of the common advection), got |v| = ${describe(mag)}`);
        ok = false;
      }
    }
    out.push({ index: raw.index ?? i, ...L });
  });
  for (let j = 0; j < n; j++) for (let i = 0; i < j; i++) {
    const a = out[i], b = out[j];
    if (!a || !b) continue;
    const Pj = idx(P, j);
    if (a.channel === b.channel) { R.error(`${Pj}.channel`, 'duplicate', `channel "${b.channel}" is already used by ${idx(P, i)}; each layer needs its own weather-map channel`); ok = false; }
    if (a.index === b.index) {
      const [at, other] = list[j].index !== undefined ? [Pj, idx(P, i)] : [idx(P, i), Pj];
      R.error(`${at}.index`, 'duplicate', `index ${b.index} is also used by ${other} (given or implied by its position); indices must be a permutation of 0..${n - 1}`); ok = false;
    }
    const lo = Math.max(a.base, b.base), hi = Math.min(a.top, b.top);
    if (a.top > a.base && b.top > b.base && hi > lo) {
      R.error(`${Pj}.base`, 'overlap', `layer ${j} [${b.base}, ${b.top}] m overlaps layer ${i} [${a.base}, ${a.top}] m by ${hi - lo} m; layers must occupy disjoint altitude intervals (touching is allowed)`);
      ok = false;
    }
  }
  if (shell && shell.kind === 'sphere') out.forEach((L, j) => {
    if (L && !(L.top < shell.planetRadius)) { R.error(`${idx(P, j)}.top`, 'out-of-range', `must be below the sphere shell's planetRadius (${shell.planetRadius} m), got ${L.top}`); ok = false; }
  });
  return ok ? out : null;
}

/** Occupied altitude intervals of base-sorted, disjoint layers; touching layers merge into one band. */
function mergeBands(sorted) {
  const bands = [];
  for (const L of sorted) {
    const last = bands[bands.length - 1];
    if (last && L.base - last[1] <= LIMITS.bandMergeTolerance) last[1] = Math.max(last[1], L.top);
    else bands.push([L.base, L.top]);
  }
  return bands;
}

function weatherMap(R, wm, P, options) {
  const sources = ['file', 'procedural', 'data', 'texture'].filter((k) => wm[k] !== undefined);
  if (sources.length !== 1) {
    R.error(sources.length ? `${P}.${sources[1]}` : `${P}.file`, sources.length ? 'conflict' : 'required',
      sources.length ? `give exactly one weather-map source (file, procedural, data or texture), got ${sources.join(' and ')}` : 'is required (or one of procedural, data, texture): the weather map needs a source');
    return null;
  }
  const out = {};
  if (wm.file !== undefined) { out.file = filePath(R, wm.file, `${P}.file`, options.baseDir); if (out.file === null) return null; }
  if (wm.procedural !== undefined) out.procedural = { seed: 1, octaves: 4, cellsPerTile: 4, coverage: [0.45, 0.35, 0, 0], ...clone(wm.procedural) };
  if (wm.data !== undefined) {
    const need = 4 * wm.size[0] * wm.size[1];
    if (!(wm.data instanceof Float32Array) || wm.data.length !== need) { R.error(`${P}.data`, 'bad-length', `must be a Float32Array of ${need} values (size ${wm.size.join('×')} × rgba), got ${describe(wm.data)}${wm.data?.length !== undefined ? ` of length ${wm.data.length}` : ''}`); return null; }
    out.data = wm.data;
  }
  if (wm.texture !== undefined) {
    if (wm.texture.isTexture !== true) { R.error(`${P}.texture`, 'not-texture', `must be a THREE.Texture (rgba float, repeat wrap, linear filter), got ${describe(wm.texture)}`); return null; }
    out.texture = wm.texture;
  }
  return { ...out, size: [...wm.size], format: wm.format ?? 'rgba32float', origin: [...(wm.origin ?? [0, 0])], extent: [...wm.extent] };
}

function weatherDensity(R, d, P, options, mode) {
  const shellOk = R.ok(`${P}.shell`);
  let shell = null;
  if (shellOk) {
    shell = d.shell ?? { kind: 'slab', up: mode === 'params' ? 'y' : 'z' };
    if (shell.kind === 'slab') shell = { kind: 'slab', up: shell.up ?? 'z' };
    else shell = { kind: 'sphere', planetRadius: shell.planetRadius, planetCenter: [...(shell.planetCenter ?? [0, 0, -shell.planetRadius])] };
  }
  const map = R.ok(`${P}.weatherMap`) ? weatherMap(R, d.weatherMap, `${P}.weatherMap`, options) : null;
  const list = R.okHere(`${P}.layers`) && Array.isArray(d.layers) ? layers(R, d.layers, `${P}.layers`, shellOk ? shell : null) : null;
  const advection = R.ok(`${P}.advection`) ? [...(d.advection ?? [0, 0, 0])] : [0, 0, 0];
  let ok = shellOk && map !== null && list !== null && R.ok(`${P}.advection`) && R.ok(`${P}.time`) && R.ok(`${P}.noise`) && R.ok(`${P}.coverageScale`);
  if (R.ok(`${P}.advection`) && !(Math.hypot(...advection) <= LIMITS.maxAdvection)) {
    R.error(`${P}.advection`, 'out-of-range', `must have magnitude <= ${LIMITS.maxAdvection} m/s (common macro advection of every layer), got |v| = ${describe(Math.hypot(...advection))}`); ok = false;
  }
  const noise = {};
  for (const [key, dflt] of [['shape', { size: 64, seed: 17, octaves: 3 }], ['detail', { size: 32, seed: 29, octaves: 3 }]]) {
    noise[key] = { ...dflt, ...(R.ok(`${P}.noise`) ? d.noise?.[key] : {}) };
    const s = noise[key].size;
    if (R.ok(`${P}.noise.${key}.size`) && (s & (s - 1)) !== 0) {
      R.error(`${P}.noise.${key}.size`, 'not-power-of-two', `must be a power of two in ${LIMITS.noiseSize[0]}..${LIMITS.noiseSize[1]} (texels per edge of the tiling noise volume), got ${s}`); ok = false;
    }
  }
  if (!ok) return null;
  const sorted = [...list].sort((a, b) => a.base - b.base || a.index - b.index);
  return { kind: 'weather', shell, weatherMap: map, layers: sorted, advection, time: d.time ?? 0, coverageScale: d.coverageScale ?? 1, noise, bands: mergeBands(sorted) };
}

export function density(R, d, options, mode) {
  const P = 'medium.density';
  if (d.kind === 'weather') return weatherDensity(R, d, P, options, mode);
  if (!R.ok(P)) return null;
  if (!boxBounds(R, d, P)) return null;
  if (d.kind === 'grid') {
    const grid = { kind: 'grid', dims: [...d.dims], boundsMin: [...d.boundsMin], boundsMax: [...d.boundsMax] };
    if (d.file !== undefined && d.data !== undefined) { R.error(`${P}.data`, 'conflict', 'give exactly one of medium.density.file and medium.density.data'); return null; }
    if (d.data !== undefined) {
      const need = d.dims[0] * d.dims[1] * d.dims[2];
      if (!(d.data instanceof Float32Array) || d.data.length !== need) { R.error(`${P}.data`, 'bad-length', `must be a Float32Array of ${need} densities (dims ${d.dims.join('×')}), got ${describe(d.data)}`); return null; }
      return { ...grid, data: d.data };
    }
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
  const dens = R.ok('medium.density') || (m.density?.kind === 'weather' && R.okHere('medium.density') && R.okHere('medium.density.kind')) ? density(R, m.density, options, mode) : null;
  const betaS = R.ok('medium.betaS') ? rgb(m.betaS) : null, betaA = R.ok('medium.betaA') ? rgb(m.betaA) : null;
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
  const reference = quality === 'reference';
  const ms = { enabled: false, octaves: 3, a: 0.5, b: 0.6, c: 0.5, ...(l.multipleScattering ?? {}) };
  const pw = { enabled: false, strength: 1, ...(l.powder ?? {}) };
  let ok = R.ok('lighting');
  for (const [path, on] of [['lighting.multipleScattering.enabled', ms.enabled], ['lighting.powder.enabled', pw.enabled]]) {
    if (on === true && reference) { R.error(path, 'approximation-in-reference', 'must be false in reference quality: reference mode is single scattering only'); ok = false; }
  }
  if (R.ok('lighting.multipleScattering') && !(ms.a <= ms.b)) {
    R.error('lighting.multipleScattering.a', 'energy', `must be <= lighting.multipleScattering.b (${ms.b}): octave i scatters b^i but attenuates only a^i, so a > b would add energy; got ${ms.a}`); ok = false;
  }
  return ok ? { multipleScattering: ms, powder: pw } : null;
}

export function march(R, m = {}, quality, maxDistanceDefault) {
  const { approximations, ...preset } = QUALITY_PRESETS[quality];
  const out = { ...preset, frameIndex: 0, maxDistance: maxDistanceDefault, ...m, macrocells: { ...MACROCELL_DEFAULTS, ...(m.macrocells ?? {}) } };
  const keys = ['primarySteps', 'lightSteps', 'subpixel', 'offset', 'frameIndex', 'adaptive', 'maxStepStretch', 'emptyDensity', 'earlyExit',
    'radianceBudget', 'emptySpaceSkipping', 'maxLightDistance', 'maxDistance', 'macrocells'];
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

/** Rules between sections, after each section normalized. */
export function crossRules(R, { medium: med, march: mar, shadow: sh, sun: s, lighting: lit, quality }) {
  const slabWeather = med && med.density.kind === 'weather' && med.density.shell.kind === 'slab';
  if (med && mar && mar.emptySpaceSkipping === 'macrocells' && !slabWeather) {
    R.error('march.emptySpaceSkipping', 'unsupported', '"macrocells" needs a weather density in a slab shell (the grid is built over the weather map and altitude bands)');
  }
  if (sh && sh.mode === 'map' && quality === 'reference') {
    R.error('shadow.mode', 'approximation-in-reference', '"map" must not be used in reference quality: the shadow product is a discretization of the sun ray (reference marches the sun)');
  }
  if (med && s && sh && sh.mode === 'map' && slabWeather && Array.isArray(s.directionToSun)) {
    const up = med.density.shell.up === 'y' ? 1 : 2;
    if (s.directionToSun[up] < 0.05) {
      R.error('sun.directionToSun', 'out-of-range', `the sun must be at least 0.05 above the slab's horizon (up component ${s.directionToSun[up].toFixed(3)}) for shadow.mode "map": its columns shear by 1/up`);
    }
  }
  // The radiance target is rgba16float (max 65504). Single scattering is bounded by E·max p (T ≤ 1,
  // albedo ≤ 1): refuse inputs that could overflow rather than write Inf. Scale E and the exposure instead.
  if (med && s) {
    const bound = irradianceBound(med.phase, lit, s.irradiance);
    if (bound > 60000) R.error('sun.irradiance', 'out-of-range', `E·max p = ${bound.toExponential(2)} W m⁻² sr⁻¹ could overflow the rgba16float radiance target (max 65504); scale irradiance down and the exposure up by the same factor`);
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

/** Params of the clouds() node: the app's sections over NODE_DEFAULTS, section by section. */
export function withNodeDefaults(p) {
  const med = p.medium ?? {};
  return {
    ...p,
    quality: p.quality ?? NODE_DEFAULTS.quality,
    sun: p.sun ?? clone(NODE_DEFAULTS.sun),
    medium: { density: med.density ?? clone(NODE_DEFAULTS.medium.density), betaS: med.betaS ?? NODE_DEFAULTS.medium.betaS,
      betaA: med.betaA ?? NODE_DEFAULTS.medium.betaA, phase: med.phase ?? clone(NODE_DEFAULTS.medium.phase) },
  };
}
