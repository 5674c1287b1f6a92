// @ts-check
/**
 * Who owns each GPU resource / colour-pipeline stage. One owner per resource:
 * if two modules both tone-map, or both write the cloud radiance target, the
 * image is wrong in a way no single unit test sees. The table is the resource
 * registry's (resources.js); `checkOwnership` checks the table and
 * `checkLiveResources` checks what a built node really allocated. Both run in
 * `validation.js` and in the unit tests. Browser-safe.
 * @module ownership
 */

/**
 * @typedef {{ resource: string, owner: string, module: string | null, note: string }} OwnershipDescriptor
 * @typedef {{ path: string, code: string, message: string }} OwnershipIssue
 */

import { RESOURCES, BYTES_PER_TEXEL } from './resources.js';

/** Owner string for resources that exist in the design but no module allocates yet. */
export const UNALLOCATED = 'unallocated';

/** The ownership table, read from the resource registry (resources.js) — not typed a second time. */
export const OWNERSHIP = Object.freeze(Object.entries(RESOURCES).map(([resource, d]) => Object.freeze({ resource, owner: d.owner, module: d.module, note: d.note })));

/** Resources every ownership table must describe. */
export const REQUIRED_RESOURCES = Object.freeze(['toneMapping', 'outputColorTransform', 'cloudRadiance', 'cloudRadianceReference', 'cloudCounters', 'history', 'historyAux', 'cloudSampleDepth',
  'shadowCascade', 'sceneDepth', 'shapeNoise', 'detailNoise', 'macrocellGrid', 'weatherMap', 'blueNoise', 'densityGrid', 'densityGridMajorant', 'debugSlice']);

/**
 * Check live resources (a component's `resources()`) against the registry: every texture was made by
 * createResource() under a declared name, by its declared owner, in its declared format.
 * @param {Array<{ name: string, owner: string, format: string, size: number[], bytes: number }>} live
 * @returns {{ ok: boolean, errors: OwnershipIssue[] }}
 */
export function checkLiveResources(live) {
  const errors = [];
  live.forEach((r, i) => {
    const p = `[${i}]`, decl = RESOURCES[r?.name];
    if (!decl) { errors.push({ path: `${p}.name`, code: 'unregistered', message: `${p}.name: "${r?.name}" (${r?.label}) is not in the resource registry (allocate textures with createResource)` }); return; }
    if (r.owner !== decl.owner) errors.push({ path: `${p}.owner`, code: 'wrong-owner', message: `${p}.owner: ${r.name} is allocated by ${r.owner}, the registry says ${decl.owner}` });
    if (r.format !== decl.format) errors.push({ path: `${p}.format`, code: 'wrong-format', message: `${p}.format: ${r.name} is ${r.format}, the registry says ${decl.format}` });
    if (r.bytes !== r.size.reduce((a, b) => a * b, 1) * BYTES_PER_TEXEL[decl.format]) errors.push({ path: `${p}.bytes`, code: 'size-mismatch', message: `${p}.bytes: ${r.bytes} does not follow from ${r.size.join('×')} ${decl.format}` });
  });
  return { ok: errors.length === 0, errors };
}

/** @param {unknown} v */
function isNonEmptyString(v) {
  return typeof v === 'string' && v.trim().length > 0;
}

/**
 * Each resource appears exactly once with a non-empty owner; every required
 * resource is present. Never throws.
 * @param {unknown} descriptors
 * @returns {{ ok: boolean, errors: OwnershipIssue[] }}
 */
export function checkOwnership(descriptors) {
  /** @type {OwnershipIssue[]} */
  const errors = [];
  /** @param {string} path @param {string} code @param {string} what */
  const err = (path, code, what) => errors.push({ path, code, message: `${path || '(ownership)'}: ${what}` });

  if (!Array.isArray(descriptors)) {
    err('', 'not-array', 'ownership descriptors must be an array of { resource, owner, module, note }');
    return { ok: false, errors };
  }
  /** @type {Map<string, number>} */
  const seen = new Map();
  descriptors.forEach((d, i) => {
    const p = `[${i}]`;
    if (d === null || typeof d !== 'object' || Array.isArray(d)) {
      err(p, 'not-object', 'must be an object { resource, owner, module, note }');
      return;
    }
    const resource = /** @type {any} */ (d).resource;
    const owner = /** @type {any} */ (d).owner;
    const mod = /** @type {any} */ (d).module;
    const note = /** @type {any} */ (d).note;
    if (!isNonEmptyString(resource)) {
      err(`${p}.resource`, 'required', 'must be a non-empty resource name');
    } else if (seen.has(resource)) {
      const first = seen.get(resource);
      err(`${p}.resource`, 'duplicate-owner', `resource "${resource}" already has an owner at [${first}]; each resource must have exactly one owner`);
    } else {
      seen.set(resource, i);
    }
    if (!isNonEmptyString(owner)) err(`${p}.owner`, 'required', 'must be a non-empty owner name (use "unallocated" when nothing owns it yet)');
    if (mod !== undefined && mod !== null && typeof mod !== 'string') err(`${p}.module`, 'not-string', 'must be a module path string or null');
    if (note !== undefined && typeof note !== 'string') err(`${p}.note`, 'not-string', 'must be a string');
  });
  for (const r of REQUIRED_RESOURCES) {
    if (!seen.has(r)) err(r, 'missing', `required resource "${r}" has no ownership entry`);
  }
  return { ok: errors.length === 0, errors };
}
