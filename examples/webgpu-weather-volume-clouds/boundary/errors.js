// Typed errors of the environment/lighting boundary (lesson 11): every refusal names the field.

/** A snapshot, publication or transition the boundary refuses; `field` names what is wrong. */
export class CloudBoundaryError extends Error {
  /** @param {string} field dotted path, e.g. "forcing.channels.airVelocity.unit" @param {string} code @param {string} text */
  constructor(field, code, text) {
    super(`${field}: ${text}`);
    this.name = 'CloudBoundaryError';
    this.field = field;
    this.code = code;
  }
}

/** Throw unless `ok`, naming the field. */
export function require_(ok, field, code, text) {
  if (!ok) throw new CloudBoundaryError(field, code, text);
}

/** Deep-freeze a plain object tree (arrays and typed arrays included): snapshots are immutable. */
export function deepFreeze(o) {
  if (o && typeof o === 'object' && !Object.isFrozen(o)) {
    if (ArrayBuffer.isView(o)) return o;               // typed arrays cannot be frozen; owners never write them after publishing
    Object.freeze(o);
    for (const v of Object.values(o)) deepFreeze(v);
  }
  return o;
}

export const isFiniteVec = (v, n) => Array.isArray(v) && v.length === n && v.every((x) => typeof x === 'number' && Number.isFinite(x));
