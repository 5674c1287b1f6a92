// Physics time at the boundary: an instant or an interval on a named clock, in seconds. Clouds never
// own the clock: the coordinator's PhysicsContext names it, and every snapshot samples on it.
import { CloudBoundaryError, require_, deepFreeze } from './errors.js';

/**
 * @typedef {{ kind: 'PhysicsInstant', clockId: string, seconds: number }} PhysicsInstant
 * @typedef {{ kind: 'PhysicsTimeInterval', clockId: string, start: number, end: number }} PhysicsTimeInterval
 */

/** @returns {PhysicsInstant} */
export function physicsInstant(clockId, seconds) {
  require_(typeof clockId === 'string' && clockId.length > 0, 'clockId', 'missing', 'must name the clock (a non-empty string)');
  require_(typeof seconds === 'number' && Number.isFinite(seconds), 'seconds', 'not-finite', `must be a finite number of seconds, got ${seconds}`);
  return deepFreeze({ kind: 'PhysicsInstant', clockId, seconds });
}

/** @returns {PhysicsTimeInterval} [start, end] in seconds, end ≥ start */
export function physicsTimeInterval(clockId, start, end) {
  physicsInstant(clockId, start); physicsInstant(clockId, end);
  require_(end >= start, 'end', 'reversed', `interval end ${end} s is before its start ${start} s`);
  return deepFreeze({ kind: 'PhysicsTimeInterval', clockId, start, end });
}

/** Check an instant read from a snapshot: kind, the context's clock, seconds. */
export function checkInstant(x, field, clockId) {
  if (!x || x.kind !== 'PhysicsInstant') throw new CloudBoundaryError(field, 'not-instant', 'must be a PhysicsInstant (physicsInstant(clockId, seconds))');
  require_(x.clockId === clockId, `${field}.clockId`, 'clock-mismatch', `is on clock "${x.clockId}", the physics context runs "${clockId}"`);
  require_(Number.isFinite(x.seconds), `${field}.seconds`, 'not-finite', `must be finite, got ${x.seconds}`);
  return x;
}

/** Check an interval read from a snapshot. */
export function checkInterval(x, field, clockId) {
  if (!x || x.kind !== 'PhysicsTimeInterval') throw new CloudBoundaryError(field, 'not-interval', 'must be a PhysicsTimeInterval');
  require_(x.clockId === clockId, `${field}.clockId`, 'clock-mismatch', `is on clock "${x.clockId}", the physics context runs "${clockId}"`);
  require_(Number.isFinite(x.start) && Number.isFinite(x.end) && x.end >= x.start, field, 'reversed', `must have finite start ≤ end, got [${x.start}, ${x.end}]`);
  return x;
}

export const sameInterval = (a, b) => a.clockId === b.clockId && a.start === b.start && a.end === b.end;
