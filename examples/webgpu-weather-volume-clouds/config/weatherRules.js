// Normalization and rules of a weather density (medium.density kind "weather"): layers with their
// presets and defaults, disjoint altitudes, unique channels and indices, bounded motion, the merged
// altitude bands, exactly one weather-map source, noise sizes. Called from rules.js#density.
import { LAYER_DEFAULTS, LAYER_PRESETS, profileColumn, NODE_SHAPE_NOISE_SIZE } from './presets.js';
import { LIMITS } from './schema.js';
import { describe } from './structure.js';
import { filePath } from './paths.js';
import { firstBadValue, isCoverage } from './dataValues.js';

const idx = (base, i) => `${base}[${i}]`;
const clone = (v) => (v && typeof v === 'object' && !ArrayBuffer.isView(v) && !v.isTexture ? structuredClone(v) : v);

/** A layer with its preset (if named) underneath and every default filled. */
function resolvedLayer(L) {
  const base = L.preset ? LAYER_PRESETS[L.preset] : LAYER_DEFAULTS, out = {};
  for (const key of ['channel', 'base', 'top', 'cloudType', 'coverage', 'precipitation', 'anvilBias', 'densityScale', 'shapeScale', 'detailScale', 'erosion']) {
    out[key] = L[key] ?? base[key] ?? LAYER_DEFAULTS[key];
  }
  const typeChannel = L.typeChannel ?? (L.cloudType === undefined ? base.typeChannel : undefined);
  if (typeChannel !== undefined) out.typeChannel = typeChannel;
  if (L.opticalDepth !== undefined) out.opticalDepth = L.opticalDepth;   // the layer's own: densityScale follows the medium's βt
  out.profile = { ...LAYER_DEFAULTS.profile, ...base.profile, ...L.profile };
  out.motion = Object.fromEntries(Object.keys(LAYER_DEFAULTS.motion).map((k) => [k, [...(L.motion?.[k] ?? base.motion?.[k] ?? LAYER_DEFAULTS.motion[k])]]));
  out.turbulence = { ...LAYER_DEFAULTS.turbulence, ...base.turbulence, ...L.turbulence };
  return out;
}

function layers(R, list, P, shell, betaT) {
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
    // Both given is a conflict unless densityScale is the one opticalDepth derives (a normalized layer re-validating).
    const derived = L.opticalDepth !== undefined && betaT > 0 ? L.opticalDepth / (betaT * (L.top - L.base) * profileColumn(L)) : NaN;
    if (raw.opticalDepth !== undefined && raw.densityScale !== undefined && !(Math.abs(raw.densityScale - derived) <= 1e-9 * derived)) { R.error(`${Pi}.opticalDepth`, 'conflict', 'give densityScale or opticalDepth, not both (opticalDepth derives densityScale)'); ok = false; }
    if (raw.typeChannel !== undefined && raw.cloudType !== undefined) { R.error(`${Pi}.typeChannel`, 'conflict', 'give cloudType or typeChannel, not both (the channel supplies the cloud type per texel)'); ok = false; }
    if (L.typeChannel !== undefined && L.typeChannel === L.channel) { R.error(`${Pi}.typeChannel`, 'duplicate', `is the layer's own coverage channel "${L.channel}"; the cloud type needs another channel`); ok = false; }
    if (L.opticalDepth !== undefined && ok) {
      if (!(betaT > 0)) { R.error(`${Pi}.opticalDepth`, 'needs-extinction', 'needs medium.betaS + medium.betaA > 0 to derive densityScale'); ok = false; }
      else L.densityScale = L.opticalDepth / (betaT * (L.top - L.base) * profileColumn(L));
    }
    if (L.typeChannel !== undefined) delete L.cloudType;   // the channel supplies it (and the normalized layer re-validates)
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

function weatherMap(R, wm, P, options, mode) {
  const sources = ['file', 'procedural', 'data', 'texture'].filter((k) => wm[k] !== undefined);
  if (sources.length !== 1) {
    R.error(sources.length ? `${P}.${sources[1]}` : `${P}.file`, sources.length ? 'conflict' : 'required',
      sources.length ? `give exactly one weather-map source (file, procedural, data or texture), got ${sources.join(' and ')}` : 'is required (or one of procedural, data, texture): the weather map needs a source');
    return null;
  }
  const out = {};
  if (wm.file !== undefined && mode === 'params') {
    R.error(`${P}.file`, 'unsupported', 'clouds() takes the map as procedural, data (a Float32Array) or texture; files are read by the render CLI');
    return null;
  }
  if (wm.file !== undefined) { out.file = filePath(R, wm.file, `${P}.file`, options.baseDir); if (out.file === null) return null; }
  if (wm.procedural !== undefined) {
    // The generator tiles a square of noise cells (noise/weatherMap.js): a non-square size has no map.
    if (wm.size[0] !== wm.size[1]) { R.error(`${P}.size`, 'not-square', `a procedural map is square: give size [n, n], got ${wm.size.join('×')}`); return null; }
    out.procedural = { seed: 1, octaves: 4, cellsPerTile: 4, coverage: [0.45, 0.35, 0, 0], algorithm: 'pw-v2', ...clone(wm.procedural) };
  }
  if (wm.data !== undefined) {
    const need = 4 * wm.size[0] * wm.size[1];
    if (!(wm.data instanceof Float32Array) || wm.data.length !== need) { R.error(`${P}.data`, 'bad-length', `must be a Float32Array of ${need} values (size ${wm.size.join('×')} × rgba), got ${describe(wm.data)}${wm.data?.length !== undefined ? ` of length ${wm.data.length}` : ''}`); return null; }
    const bad = firstBadValue(wm.data, 'coverage', isCoverage);
    if (bad >= 0) { R.error(`${P}.data`, 'bad-value', `value ${wm.data[bad]} at texel ${bad >> 2} channel ${'rgba'[bad & 3]} is not a coverage in [0, 1]`); return null; }
    out.data = wm.data;
  }
  if (wm.texture !== undefined) {
    if (wm.texture.isTexture !== true) { R.error(`${P}.texture`, 'not-texture', `must be a THREE.Texture (rgba float, repeat wrap, linear filter), got ${describe(wm.texture)}`); return null; }
    out.texture = wm.texture;
  }
  return { ...out, size: [...wm.size], format: wm.format ?? 'rgba32float', origin: [...(wm.origin ?? [0, 0])], extent: [...wm.extent] };
}

export function weatherDensity(R, d, P, options, mode, betaT) {
  const shellOk = R.ok(`${P}.shell`);
  let shell = null;
  if (shellOk) {
    shell = d.shell ?? { kind: 'slab', up: mode === 'params' ? 'y' : 'z' };
    if (shell.kind === 'slab') shell = { kind: 'slab', up: shell.up ?? (mode === 'params' ? 'y' : 'z') };
    else {
      const up = shell.up ?? (mode === 'params' ? 'y' : 'z'), R = shell.planetRadius;
      shell = { kind: 'sphere', planetRadius: R, planetCenter: [...(shell.planetCenter ?? (up === 'y' ? [0, -R, 0] : [0, 0, -R]))], up };
    }
  }
  const map = R.ok(`${P}.weatherMap`) ? weatherMap(R, d.weatherMap, `${P}.weatherMap`, options, mode) : null;
  const list = R.okHere(`${P}.layers`) && Array.isArray(d.layers) ? layers(R, d.layers, `${P}.layers`, shellOk ? shell : null, betaT) : null;
  const advection = R.ok(`${P}.advection`) ? [...(d.advection ?? [0, 0, 0])] : [0, 0, 0];
  let ok = shellOk && map !== null && list !== null && R.ok(`${P}.advection`) && R.ok(`${P}.time`) && R.ok(`${P}.noise`) && R.ok(`${P}.coverageScale`);
  if (R.ok(`${P}.advection`) && !(Math.hypot(...advection) <= LIMITS.maxAdvection)) {
    R.error(`${P}.advection`, 'out-of-range', `must have magnitude <= ${LIMITS.maxAdvection} m/s (common macro advection of every layer), got |v| = ${describe(Math.hypot(...advection))}`); ok = false;
  }
  const noise = {};
  // clouds() gets a 128³ shape volume (8 MiB, measured in the memory table); the CLI and its fixtures keep 64³.
  for (const [key, dflt] of [['shape', { size: mode === 'params' ? NODE_SHAPE_NOISE_SIZE : 64, seed: 17, octaves: 3 }], ['detail', { size: 32, seed: 29, octaves: 3 }]]) {
    noise[key] = { ...dflt, ...(R.ok(`${P}.noise`) ? d.noise?.[key] : {}) };
    const s = noise[key].size;
    if (R.ok(`${P}.noise.${key}.size`) && (s & (s - 1)) !== 0) {
      R.error(`${P}.noise.${key}.size`, 'not-power-of-two', `must be a power of two in ${LIMITS.noiseSize[0]}..${LIMITS.noiseSize[1]} (texels per edge of the tiling noise volume), got ${s}`); ok = false;
    }
  }
  // A layer reading its type from a channel: the map must hold one there (a procedural map generates it).
  if (ok && list) list.forEach((L, j) => {
    if (L.typeChannel === undefined) return;
    const proc = map.procedural;
    if (proc && proc.typeChannel !== L.typeChannel) { R.error(`${idx(`${P}.layers`, j)}.typeChannel`, 'no-type-field', `the procedural map generates coverage in channel "${L.typeChannel}"; set ${P}.weatherMap.procedural.typeChannel to "${L.typeChannel}"`); ok = false; }
    if (list.some((o) => o.channel === L.typeChannel)) { R.error(`${idx(`${P}.layers`, j)}.typeChannel`, 'duplicate', `channel "${L.typeChannel}" holds another layer's coverage`); ok = false; }
  });
  if (!ok) return null;
  const sorted = [...list].sort((a, b) => a.base - b.base || a.index - b.index);
  return { kind: 'weather', shell, weatherMap: map, layers: sorted, advection, time: d.time ?? 0, coverageScale: d.coverageScale ?? 1, noise, bands: mergeBands(sorted) };
}

