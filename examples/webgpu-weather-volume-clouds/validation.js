#!/usr/bin/env node
// @ts-check
/**
 * Static validation of everything the example ships: render-CLI configs,
 * their referenced density grids, the asset manifest, the ownership table and
 * what a built node really allocates — or, given files, of your own configs:
 *
 *   node examples/webgpu-weather-volume-clouds/validation.js
 *   node examples/webgpu-weather-volume-clouds/validation.js my-clouds.json [more.json]
 *
 * A file with a "camera" is a render-CLI config; one without is clouds() params.
 * Prints one line per item and `validation: N checked, M failed`; exits 1 on
 * any failure. Runs in well under a second (no GPU, no browser).
 * @module validation
 */
import { createHash } from 'node:crypto';
import { existsSync, readdirSync, readFileSync, statSync } from 'node:fs';
import { dirname, join, relative, resolve, sep } from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

import { validateCloudConfig, validateCloudParams } from './config/index.js';
import { checkAssetManifest } from './manifest.js';
import { OWNERSHIP, checkOwnership, checkLiveResources } from './ownership.js';

const HERE = dirname(fileURLToPath(import.meta.url));
/** Repo root: this file lives in examples/webgpu-weather-volume-clouds/. */
export const REPO_ROOT = resolve(HERE, '..', '..');
const EXAMPLE_REL = relative(REPO_ROOT, HERE).split(sep).join('/');

/** @param {string} dir @returns {string[]} absolute paths of *.json, recursively */
function jsonFilesRecursive(dir) {
  if (!isDir(dir)) return [];
  /** @type {string[]} */
  const out = [];
  for (const ent of readdirSync(dir, { withFileTypes: true })) {
    const p = join(dir, ent.name);
    if (ent.isDirectory()) out.push(...jsonFilesRecursive(p));
    else if (ent.isFile() && ent.name.endsWith('.json')) out.push(p);
  }
  return out;
}

/** @param {string} dir @returns {string[]} *.json directly inside each subfolder of dir */
function jsonFilesInSubdirs(dir) {
  if (!isDir(dir)) return [];
  /** @type {string[]} */
  const out = [];
  for (const ent of readdirSync(dir, { withFileTypes: true })) {
    if (!ent.isDirectory()) continue;
    const sub = join(dir, ent.name);
    for (const f of readdirSync(sub, { withFileTypes: true })) {
      if (f.isFile() && f.name.endsWith('.json')) out.push(join(sub, f.name));
    }
  }
  return out;
}

/** @param {string} p */
function isDir(p) {
  try {
    return statSync(p).isDirectory();
  } catch {
    return false;
  }
}

/** @param {string} p @returns {number | null} */
function fileSize(p) {
  try {
    const s = statSync(p);
    return s.isFile() ? s.size : null;
  } catch {
    return null;
  }
}

/**
 * Runs every check under `root`.
 * @param {{ root?: string }} [opts]
 * @returns {{ checked: number, failed: number, lines: string[] }}
 */
export function runValidation({ root = REPO_ROOT, liveNodes = null } = {}) {
  /** @type {string[]} */
  const lines = [];
  let checked = 0;
  let failed = 0;
  /** @param {string} name @param {string[]} problems @param {string[]} [notes] */
  const report = (name, problems, notes = []) => {
    checked++;
    if (problems.length) failed++;
    lines.push(`${problems.length ? 'FAIL' : 'ok  '} ${name}`);
    for (const p of problems) lines.push(`       error: ${p}`);
    for (const n of notes) lines.push(`       warning: ${n}`);
  };
  /** @param {string} abs */
  const rel = (abs) => relative(root, abs).split(sep).join('/');

  // 1. shipped render configs
  const candidates = new Set([
    ...jsonFilesRecursive(join(root, 'validation', 'fixtures')),
    ...jsonFilesInSubdirs(join(root, 'lessons')),
    ...jsonFilesRecursive(join(root, EXAMPLE_REL, 'validation', 'fixtures')),
    ...jsonFilesInSubdirs(join(root, EXAMPLE_REL, 'lessons')),
  ]);
  for (const file of [...candidates].sort()) {
    let data;
    try {
      data = JSON.parse(readFileSync(file, 'utf8'));
    } catch (e) {
      // A broken JSON file in a config folder is a failure only if it looks like a config.
      const text = safeRead(file);
      if (text !== null && /"camera"\s*:/.test(text)) report(rel(file), [`invalid JSON: ${e instanceof Error ? e.message : e}`]);
      continue;
    }
    if (data === null || typeof data !== 'object' || Array.isArray(data) || !Object.prototype.hasOwnProperty.call(data, 'camera')) continue;
    const res = validateCloudConfig(data, { baseDir: dirname(file) });
    const problems = res.errors.map((e) => e.message);
    const density = res.normalized?.medium.density;
    if (density && density.kind === 'grid') {
      const size = fileSize(density.file);
      const expected = 4 * density.dims[0] * density.dims[1] * density.dims[2];
      if (size === null) problems.push(`medium.density.file: grid file not found: ${rel(density.file)}`);
      else if (size !== expected) {
        problems.push(`medium.density.file: ${rel(density.file)} is ${size} bytes, expected 4 x ${density.dims.join('x')} = ${expected} (float32 little-endian)`);
      }
    }
    report(rel(file), problems, res.warnings.map((w) => w.message));
  }

  // 2. asset manifest
  const manifestPath = join(root, EXAMPLE_REL, 'assets.manifest.json');
  if (existsSync(manifestPath)) {
    const text = safeRead(manifestPath);
    let manifest;
    /** @type {string[]} */
    let problems = [];
    /** @type {string[]} */
    let notes = [];
    try {
      manifest = JSON.parse(text ?? '');
    } catch (e) {
      problems = [`invalid JSON: ${e instanceof Error ? e.message : e}`];
    }
    if (!problems.length) {
      const res = checkAssetManifest(manifest, {
        // Asset paths are repo-relative; fall back to manifest-relative.
        readFile: (f) => readBytes(resolve(root, f)) ?? readBytes(resolve(dirname(manifestPath), f)),
        sha256: (bytes) => createHash('sha256').update(bytes).digest('hex'),
      });
      problems = res.errors.map((e) => e.message);
      notes = res.warnings.map((w) => w.message);
    }
    report(rel(manifestPath), problems, notes);
  } else {
    lines.push(`skip ${rel(manifestPath)} (not present)`);
  }

  // 3. ownership table, and what built nodes allocate (every route the library has)
  const own = checkOwnership(OWNERSHIP);
  report(`${EXAMPLE_REL}/ownership.js (OWNERSHIP)`, own.errors.map((e) => e.message));
  if (liveNodes) {
    const problems = [];
    for (const params of [{}, { quality: 'high', shadow: { mode: 'map' }, march: { emptySpaceSkipping: 'macrocells' }, debug: { counters: true } }]) {
      const sky = liveNodes(params);
      problems.push(...checkLiveResources(sky.resources()).errors.map((e) => `${JSON.stringify(params)}: ${e.message}`));
      sky.dispose();
    }
    report(`${EXAMPLE_REL}/CloudsNode.js (resources() of built nodes vs the registry)`, problems);
  }

  lines.push(`validation: ${checked} checked, ${failed} failed`);
  return { checked, failed, lines };
}

/** @param {string} p */
function safeRead(p) {
  try {
    return readFileSync(p, 'utf8');
  } catch {
    return null;
  }
}

/** @param {string} p @returns {Uint8Array | null} */
function readBytes(p) {
  try {
    return statSync(p).isFile() ? new Uint8Array(readFileSync(p)) : null;
  } catch {
    return null;
  }
}

/**
 * Check the user's own files: a render-CLI config (has "camera") or clouds() params (no camera).
 * @param {string[]} files
 * @returns {{ checked: number, failed: number, lines: string[] }}
 */
export function validateFiles(files) {
  const lines = [];
  let failed = 0;
  for (const file of files) {
    let data;
    try { data = JSON.parse(readFileSync(file, 'utf8')); } catch (e) {
      failed++; lines.push(`FAIL ${file}`, `       error: cannot read it as JSON: ${e instanceof Error ? e.message : e}`); continue;
    }
    const asConfig = data !== null && typeof data === 'object' && Object.prototype.hasOwnProperty.call(data, 'camera');
    const res = asConfig ? validateCloudConfig(data, { baseDir: dirname(resolve(file)) }) : validateCloudParams(data);
    if (!res.ok) failed++;
    lines.push(`${res.ok ? 'ok  ' : 'FAIL'} ${file} (${asConfig ? 'render config' : 'clouds() params'})`);
    for (const e of res.errors) lines.push(`       error: ${e.message}`);
    for (const w of res.warnings) lines.push(`       warning: ${w.message}`);
  }
  lines.push(`validation: ${files.length} checked, ${failed} failed`);
  return { checked: files.length, failed, lines };
}

/** A clouds() node for live resource checks (imported lazily: three is only needed here). */
async function liveNodeFactory() {
  const [{ PerspectiveCamera }, { CloudsNode }] = await Promise.all([import('three/webgpu'), import('./CloudsNode.js')]);
  return (params) => new CloudsNode(null, new PerspectiveCamera(60, 2, 1, 1e4), params);
}

if (process.argv[1] && import.meta.url === pathToFileURL(resolve(process.argv[1])).href) {
  const files = process.argv.slice(2);
  const { failed, lines } = files.length ? validateFiles(files) : runValidation({ liveNodes: await liveNodeFactory() });
  for (const l of lines) console.log(l);
  process.exitCode = failed > 0 ? 1 : 0;
}

export { liveNodeFactory };
