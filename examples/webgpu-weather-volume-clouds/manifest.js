// @ts-check
/**
 * Asset manifest checks for generated volume textures. Browser-safe: hashing
 * and file access are injected (`readFile`, `sha256`), so Node-only code lives
 * in validation.js.
 * @module manifest
 */

/**
 * @typedef {{ path: string, code: string, message: string }} ManifestIssue
 * @typedef {{
 *   readFile?: (file: string) => Uint8Array | null | undefined,
 *   sha256?: (bytes: Uint8Array) => string,
 * }} ManifestCheckOptions
 */

/** Bytes per texel for the supported texture formats. */
export const BYTES_PER_TEXEL = Object.freeze({ r32float: 4, rgba16float: 8, rgba32float: 16, rgba8unorm: 4 });

/** Expected element type for each format (mismatch is a warning). */
export const FORMAT_TYPES = Object.freeze({ r32float: 'float32-le', rgba16float: 'float16-le', rgba32float: 'float32-le', rgba8unorm: 'uint8' });

const FORMAT_CHANNELS = Object.freeze({ r32float: ['r'], rgba16float: ['r', 'g', 'b', 'a'], rgba32float: ['r', 'g', 'b', 'a'], rgba8unorm: ['r', 'g', 'b', 'a'] });

export const WRAP_MODES = Object.freeze(['clamp-to-edge', 'repeat', 'mirror-repeat']);
export const FILTER_MODES = Object.freeze(['linear', 'nearest']);

const ASSET_KEYS = ['id', 'file', 'recipe', 'seed', 'dims', 'format', 'type', 'channels', 'layout', 'wrap', 'filter', 'mipmaps', 'bytes', 'sha256'];
const ROOT_KEYS = ['schemaVersion', 'assets'];

/** @param {unknown} v @returns {v is Record<string, unknown>} */
function isObject(v) {
  return v !== null && typeof v === 'object' && !Array.isArray(v);
}

/** @param {unknown} v */
function describe(v) {
  if (v === null) return 'null';
  if (Array.isArray(v)) return `an array of length ${v.length}`;
  if (typeof v === 'string') return v.length > 40 ? `a string of length ${v.length}` : JSON.stringify(v);
  if (typeof v === 'number' || typeof v === 'boolean') return String(v);
  return `a value of type ${typeof v}`;
}

/**
 * Checks an assets manifest. When `readFile` is given, each file is read and
 * its byte size checked; when `sha256` is also given, its hash is checked.
 * Never throws (except from injected callbacks, which are caught).
 * @param {unknown} manifest
 * @param {ManifestCheckOptions} [options]
 * @returns {{ ok: boolean, errors: ManifestIssue[], warnings: ManifestIssue[] }}
 */
export function checkAssetManifest(manifest, options = {}) {
  /** @type {ManifestIssue[]} */
  const errors = [];
  /** @type {ManifestIssue[]} */
  const warnings = [];
  /** @param {string} path @param {string} code @param {string} what */
  const err = (path, code, what) => errors.push({ path, code, message: `${path || '(manifest)'}: ${what}` });
  /** @param {string} path @param {string} code @param {string} what */
  const warn = (path, code, what) => warnings.push({ path, code, message: `${path || '(manifest)'}: ${what}` });
  const done = () => ({ ok: errors.length === 0, errors, warnings });

  const { readFile, sha256 } = isObject(options) ? /** @type {ManifestCheckOptions} */ (options) : {};

  if (!isObject(manifest)) {
    err('', 'not-object', `manifest must be an object { schemaVersion: 1, assets: [...] }, got ${describe(manifest)}`);
    return done();
  }
  for (const k of Object.keys(manifest)) if (!ROOT_KEYS.includes(k)) warn(k, 'unknown-key', `unknown key "${k}" is ignored`);
  if (manifest.schemaVersion !== 1) err('schemaVersion', 'bad-version', `must be 1, got ${describe(manifest.schemaVersion)}`);
  const assets = manifest.assets;
  if (!Array.isArray(assets)) {
    err('assets', assets === undefined ? 'required' : 'not-array', `must be an array of asset entries, got ${describe(assets)}`);
    return done();
  }

  /** @type {Map<string, number>} */
  const ids = new Map();
  assets.forEach((a, i) => {
    const P = `assets[${i}]`;
    if (!isObject(a)) {
      err(P, 'not-object', `must be an asset object, got ${describe(a)}`);
      return;
    }
    for (const k of Object.keys(a)) if (!ASSET_KEYS.includes(k)) warn(`${P}.${k}`, 'unknown-key', `unknown key "${k}" is ignored`);

    /** @param {string} key @param {string} what @returns {string | null} */
    const str = (key, what) => {
      const v = a[key];
      if (v === undefined) err(`${P}.${key}`, 'required', `is required and must be ${what}`);
      else if (typeof v !== 'string' || v.length === 0) err(`${P}.${key}`, 'not-string', `must be ${what}, got ${describe(v)}`);
      else return v;
      return null;
    };
    /** @param {string} key @param {readonly string[]} allowed @returns {string | null} */
    const oneOf = (key, allowed) => {
      const v = a[key];
      const what = `one of ${allowed.map((s) => JSON.stringify(s)).join(', ')}`;
      if (v === undefined) err(`${P}.${key}`, 'required', `is required and must be ${what}`);
      else if (typeof v !== 'string' || !allowed.includes(v)) err(`${P}.${key}`, 'bad-enum', `must be ${what}, got ${describe(v)}`);
      else return v;
      return null;
    };

    const id = str('id', 'a non-empty asset id');
    if (id !== null) {
      if (ids.has(id)) err(`${P}.id`, 'duplicate-id', `id "${id}" is already used by assets[${ids.get(id)}]`);
      else ids.set(id, i);
    }
    const file = str('file', 'a non-empty repo-relative file path');
    str('recipe', 'a non-empty description of how the asset is generated');
    str('layout', 'a non-empty description of the texel order (e.g. "x fastest, then y, then z")');

    const seed = a.seed;
    if (seed === undefined) err(`${P}.seed`, 'required', 'is required and must be a non-negative integer');
    else if (typeof seed !== 'number' || !Number.isInteger(seed) || seed < 0) err(`${P}.seed`, 'not-integer', `must be a non-negative integer, got ${describe(seed)}`);

    /** @type {number[] | null} */
    let dims = null;
    const d = a.dims;
    if (d === undefined) err(`${P}.dims`, 'required', 'is required and must be an array of 3 positive integers');
    else if (!Array.isArray(d) || d.length !== 3) err(`${P}.dims`, 'bad-length', `must be an array of 3 positive integers, got ${describe(d)}`);
    else {
      let ok = true;
      d.forEach((n, k) => {
        if (typeof n !== 'number' || !Number.isInteger(n) || n < 1) {
          err(`${P}.dims[${k}]`, 'not-positive-integer', `must be a positive integer, got ${describe(n)}`);
          ok = false;
        }
      });
      if (ok) dims = d;
    }

    const format = oneOf('format', Object.keys(BYTES_PER_TEXEL));
    const type = str('type', 'a non-empty element type (e.g. "float32-le")');
    if (format !== null && type !== null && FORMAT_TYPES[/** @type {keyof FORMAT_TYPES} */ (format)] !== type) {
      warn(`${P}.type`, 'format-mismatch', `"${type}" is unusual for format ${format} (expected "${FORMAT_TYPES[/** @type {keyof FORMAT_TYPES} */ (format)]}")`);
    }

    const ch = a.channels;
    if (ch === undefined) err(`${P}.channels`, 'required', 'is required and must map channel names (r, g, b, a) to their meaning');
    else if (!isObject(ch) || Object.keys(ch).length === 0) err(`${P}.channels`, 'not-object', `must be a non-empty object mapping channel names to their meaning, got ${describe(ch)}`);
    else {
      const allowed = format !== null ? FORMAT_CHANNELS[/** @type {keyof FORMAT_CHANNELS} */ (format)] : ['r', 'g', 'b', 'a'];
      for (const [k, v] of Object.entries(ch)) {
        if (!allowed.includes(k)) err(`${P}.channels.${k}`, 'bad-channel', `channel "${k}" does not exist in format ${format ?? '(unknown)'} (allowed: ${allowed.join(', ')})`);
        if (typeof v !== 'string' || v.length === 0) err(`${P}.channels.${k}`, 'not-string', 'must be a non-empty description of the channel (quantity and unit)');
      }
    }

    oneOf('wrap', WRAP_MODES);
    oneOf('filter', FILTER_MODES);
    const mip = a.mipmaps;
    if (mip === undefined) err(`${P}.mipmaps`, 'required', 'is required and must be "none" (generated volumes carry no mip chain)');
    else if (mip !== 'none') err(`${P}.mipmaps`, 'bad-enum', `must be "none" (generated volumes carry no mip chain), got ${describe(mip)}`);

    /** @type {number | null} */
    let bytes = null;
    const b = a.bytes;
    if (b === undefined) err(`${P}.bytes`, 'required', 'is required and must be the file size in bytes');
    else if (typeof b !== 'number' || !Number.isInteger(b) || b < 0) err(`${P}.bytes`, 'not-integer', `must be a non-negative integer byte count, got ${describe(b)}`);
    else {
      bytes = b;
      if (dims && format !== null) {
        const bpt = BYTES_PER_TEXEL[/** @type {keyof BYTES_PER_TEXEL} */ (format)];
        const expected = dims[0] * dims[1] * dims[2] * bpt;
        if (b !== expected) err(`${P}.bytes`, 'bytes-mismatch', `must equal dims product ${dims.join('x')} x ${bpt} bytes/texel (${format}) = ${expected}, got ${b}`);
      }
    }

    /** @type {string | null} */
    let hash = null;
    const h = a.sha256;
    if (h === undefined) err(`${P}.sha256`, 'required', 'is required and must be 64 hex digits');
    else if (typeof h !== 'string' || !/^[0-9a-fA-F]{64}$/.test(h)) err(`${P}.sha256`, 'bad-sha256', `must be 64 hex digits, got ${describe(h)}`);
    else hash = h.toLowerCase();

    if (typeof readFile === 'function' && file !== null) {
      /** @type {Uint8Array | null | undefined} */
      let data = null;
      try {
        data = readFile(file);
      } catch (e) {
        data = null;
      }
      if (!data) {
        err(`${P}.file`, 'missing-file', `file "${file}" could not be read`);
      } else {
        if (bytes !== null && data.byteLength !== bytes) err(`${P}.bytes`, 'size-mismatch', `file "${file}" is ${data.byteLength} bytes, manifest says ${bytes}`);
        if (typeof sha256 === 'function' && hash !== null) {
          let actual = '';
          try {
            actual = String(sha256(data)).toLowerCase();
          } catch (e) {
            actual = '(hash failed)';
          }
          if (actual !== hash) err(`${P}.sha256`, 'sha256-mismatch', `file "${file}" hashes to ${actual}, manifest says ${hash}`);
        }
      }
    }
  });
  return done();
}
