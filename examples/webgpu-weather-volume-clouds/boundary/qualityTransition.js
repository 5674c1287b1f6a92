// QualityTransition: a change of the clouds' physical description goes through one, named and timed;
// a rendering-only change stays local. Physics-authoritative (they change physical state, the emission
// integral, a provider's filter, an id or a cadence): the medium (coefficients, phase, density field:
// layers, weather map, noise, shell), the precipitation mode and model, the scheduler's cadence.
// Local: the quality tier and what it sets (march steps, scale and reconstruction, shadow resolution,
// the declared lighting approximations), the output transform, debug views.
import { canonicalJSON } from '../config/index.js';
import { CloudBoundaryError, require_, deepFreeze } from './errors.js';

/** Roots of the params whose change is physics-authoritative. */
export const PHYSICS_ROOTS = Object.freeze(['medium', 'precipitation', 'cadence']);

/** Dotted paths that differ between two plain trees (leaves and arrays compared whole). */
export function changedPaths(a, b, prefix = '') {
  const isObj = (v) => v && typeof v === 'object' && !Array.isArray(v) && !ArrayBuffer.isView(v) && !v.isTexture;
  if (ArrayBuffer.isView(a) || ArrayBuffer.isView(b) || a?.isTexture || b?.isTexture) return a === b ? [] : [prefix || '(root)'];   // data by identity
  if (!isObj(a) || !isObj(b)) return canonicalJSON(a ?? null) === canonicalJSON(b ?? null) ? [] : [prefix || '(root)'];
  const out = [];
  for (const k of new Set([...Object.keys(a), ...Object.keys(b)])) out.push(...changedPaths(a[k], b[k], prefix ? `${prefix}.${k}` : k));
  return out;
}

/**
 * Split a change into its physics-authoritative and local parts.
 * @returns {{ physics: string[], local: string[] }}
 */
export function classifyChange(before, after) {
  const paths = changedPaths(before, after);
  const physics = paths.filter((p) => PHYSICS_ROOTS.includes(p.split('.')[0]));
  return { physics, local: paths.filter((p) => !physics.includes(p)) };
}

/**
 * A transition the coordinator (or the app) declares for a physics-authoritative change.
 * @param {{ transitionId: string, reason: string, fields: string[], effectiveInstant: object }} o
 */
export function qualityTransition({ transitionId, reason, fields, effectiveInstant }) {
  require_(typeof transitionId === 'string' && transitionId.length > 0, 'transition.transitionId', 'missing', 'must be a non-empty string');
  require_(typeof reason === 'string' && reason.length > 0, 'transition.reason', 'missing', 'must say why');
  require_(Array.isArray(fields) && fields.length > 0, 'transition.fields', 'missing', 'must list the physics-authoritative fields it changes');
  return deepFreeze({ kind: 'QualityTransition', transitionId, reason, fields: [...fields], effectiveInstant });
}

/**
 * Refuse a physics-authoritative change that no transition covers (every changed physics path must
 * sit under one of the transition's fields).
 */
export function checkTransition(change, transition) {
  if (change.physics.length === 0) return null;
  if (!transition) throw new CloudBoundaryError('transition', 'required', `a physics-authoritative change (${change.physics.join(', ')}) needs a QualityTransition`);
  require_(transition.kind === 'QualityTransition', 'transition', 'not-transition', 'must be a QualityTransition (qualityTransition({...}))');
  const covered = (p) => transition.fields.some((f) => p === f || p.startsWith(`${f}.`));
  const missing = change.physics.filter((p) => !covered(p));
  require_(missing.length === 0, 'transition.fields', 'incomplete', `does not cover ${missing.join(', ')}`);
  return transition;
}
