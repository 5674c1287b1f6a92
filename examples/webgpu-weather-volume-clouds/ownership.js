// @ts-check
/**
 * Who owns each GPU resource / colour-pipeline stage. One owner per resource:
 * if two modules both tone-map, or both write the cloud radiance target, the
 * image is wrong in a way no single unit test sees. `checkOwnership` is run by
 * `validation.js` and by the unit tests. Browser-safe.
 * @module ownership
 */

/**
 * @typedef {{ resource: string, owner: string, module: string | null, note: string }} OwnershipDescriptor
 * @typedef {{ path: string, code: string, message: string }} OwnershipIssue
 */

/** Owner string for resources that exist in the design but no module allocates yet. */
export const UNALLOCATED = 'unallocated';

/** @type {readonly Readonly<OwnershipDescriptor>[]} */
export const OWNERSHIP = Object.freeze(
  [
    {
      resource: 'toneMapping',
      owner: 'RenderPipeline.renderOutput',
      module: 'frame.js',
      note: 'Tone mapping happens exactly once, in RenderPipeline.renderOutput(); cloud nodes output linear scene-referred radiance.',
    },
    {
      resource: 'outputColorTransform',
      owner: 'RenderPipeline.renderOutput',
      module: 'frame.js',
      note: 'pipeline.outputColorTransform = false because renderOutput() is called explicitly; otherwise the sRGB transform would be applied twice.',
    },
    {
      resource: 'cloudRadianceTarget',
      owner: 'CloudMarchNode',
      module: 'march/CloudMarchNode.js',
      note: 'Linear in-scattered radiance (rgb) and transmittance (a) written by the primary march.',
    },
    {
      resource: 'cloudCounterTarget',
      owner: 'CloudMarchNode',
      module: 'march/CloudMarchNode.js',
      note: 'rgba32float per pixel: r = density-field evaluations (light steps included), g = occupancy probes, b = occupied samples skipped (debug), a = samples skipped by macrocells.',
    },
    {
      resource: 'history',
      owner: UNALLOCATED,
      module: null,
      note: 'None yet: temporal reprojection lands in a later lesson.',
    },
    {
      resource: 'shadowProduct',
      owner: 'CloudShadowMap',
      module: 'shadow/CloudShadowMap.js',
      note: 'r32float sun-space cascades of cumulative cloud optical depth (no atmospheric attenuation), marched by their own kernel on shadow.update cadence.',
    },
    {
      resource: 'sceneDepth',
      owner: 'CloudFrame.hostTarget',
      module: 'frame.js',
      note: 'Opaque scene depth comes from the host render target owned by CloudFrame; the march only reads it.',
    },
    {
      resource: 'macrocellGrid',
      owner: 'MacrocellGrid',
      module: 'accel/MacrocellGrid.js',
      note: 'r32float conservative max-density bounds per cell; rebuilt on the GPU when the weather state changes.',
    },
    {
      resource: 'noiseVolumes',
      owner: 'NoiseVolumeCache',
      module: 'noise/noiseVolumes.js',
      note: 'Shape and detail Storage3DTextures (r32float, repeat, linear, no mips), one cache per renderer; regenerated only when the recipe changes.',
    },
    {
      resource: 'weatherMapTexture',
      owner: 'CloudFrame',
      module: 'frame.js',
      note: 'rgba32float DataTexture, one layer per channel, repeat wrap, linear, no mips; created from config data and disposed with the frame.',
    },
    {
      resource: 'blueNoiseTexture',
      owner: 'CloudFrame',
      module: 'frame.js',
      note: 'r32float 64×64 void-and-cluster tile read with textureLoad (nearest, no mips); the per-frame offset is a uniform, not a new texture.',
    },
  ].map((d) => Object.freeze(d)),
);

/** Resources every ownership table must describe. */
export const REQUIRED_RESOURCES = Object.freeze([
  'toneMapping',
  'outputColorTransform',
  'cloudRadianceTarget',
  'cloudCounterTarget',
  'history',
  'shadowProduct',
  'sceneDepth',
  'noiseVolumes',
  'macrocellGrid',
  'weatherMapTexture',
  'blueNoiseTexture',
]);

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
