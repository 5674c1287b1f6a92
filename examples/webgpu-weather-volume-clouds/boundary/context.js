// The coordinator's PhysicsContext and the SampledChannel every snapshot channel is made of. The
// clouds consume both; they invent no world scale, clock, frame or unit of their own.
import { CloudBoundaryError, require_, deepFreeze } from './errors.js';
import { checkInstant, checkInterval } from './time.js';

/**
 * A versioned physics context: the clock, the units and the world frame every snapshot is stated in.
 * @param {{ contextId: string, version: number, clockId: string, up?: 'x'|'y'|'z', metresPerWorldUnit?: number }} o
 */
export function physicsContext({ contextId, version, clockId, up = 'y', metresPerWorldUnit = 1 }) {
  require_(typeof contextId === 'string' && contextId.length > 0, 'context.contextId', 'missing', 'must be a non-empty string');
  require_(Number.isInteger(version) && version >= 0, 'context.version', 'not-version', `must be an integer ≥ 0, got ${version}`);
  require_(typeof clockId === 'string' && clockId.length > 0, 'context.clockId', 'missing', 'must name the clock');
  require_(['x', 'y', 'z'].includes(up), 'context.up', 'not-axis', `must be "x", "y" or "z", got ${up}`);
  return deepFreeze({ kind: 'PhysicsContext', contextId, version, clockId, units: { length: 'm', time: 's' }, frame: { id: 'world', up, handedness: 'right' }, metresPerWorldUnit });
}

/**
 * Check a context for the clouds: they are authored in metres, so the world must be in metres.
 * @returns the context
 */
export function checkContext(ctx) {
  if (!ctx || ctx.kind !== 'PhysicsContext') throw new CloudBoundaryError('context', 'not-context', 'must be a PhysicsContext (physicsContext({...}))');
  require_(Object.isFrozen(ctx), 'context', 'mutable', 'must be frozen: the coordinator publishes immutable snapshots');
  require_(ctx.units?.length === 'm' && ctx.units?.time === 's', 'context.units', 'unit', `the clouds read metres and seconds, got ${ctx.units?.length} / ${ctx.units?.time}`);
  require_(ctx.metresPerWorldUnit === 1, 'context.metresPerWorldUnit', 'unsupported-scale',
    `is ${ctx.metresPerWorldUnit}; the cloud shell, layers and coefficients are in metres, so the world must be too (scale the scene, not the clouds)`);
  return ctx;
}

/**
 * One sampled channel of a snapshot.
 * @param {object} o
 * @param {string} o.quantity what it is (e.g. "airVelocity", "irradiance")
 * @param {string} o.unit e.g. "m s-1", "W m-2"
 * @param {number[]} o.value
 * @param {object} o.actualPhysicsTime the PhysicsInstant (forcing, lighting) or PhysicsTimeInterval (emission) it is valid at
 * @param {{ kind: 'absolute'|'relative', value: number }} o.error one standard uncertainty
 * @param {object} [o.filter] spatial/temporal filter or band
 * @param {string} [o.basis] e.g. "world" for vectors, "linear-srgb" for colours
 * @param {string[]} [o.appliedAttenuationFactorIds] lighting: versioned attenuation factors already in `value`
 */
export function sampledChannel(o) {
  return deepFreeze({ kind: 'SampledChannel', filter: null, basis: null, ...o, value: [...o.value] });
}

/**
 * Check a channel: kind, quantity, unit, finite value of length n, time on the context's clock, error.
 * @param {object} ch @param {string} field @param {{ quantity: string, unit: string, n: number, clockId: string, time: 'instant'|'interval' }} want
 */
export function checkChannel(ch, field, want) {
  if (!ch || ch.kind !== 'SampledChannel') throw new CloudBoundaryError(field, 'not-channel', 'must be a SampledChannel');
  require_(ch.quantity === want.quantity, `${field}.quantity`, 'quantity', `must be "${want.quantity}", got "${ch.quantity}"`);
  require_(ch.unit === want.unit, `${field}.unit`, 'unit', `must be "${want.unit}", got "${ch.unit}"`);
  require_(Array.isArray(ch.value) && ch.value.length === want.n && ch.value.every(Number.isFinite), `${field}.value`, 'not-finite', `must be ${want.n} finite numbers, got ${JSON.stringify(ch.value)}`);
  if (want.time === 'interval') checkInterval(ch.actualPhysicsTime, `${field}.actualPhysicsTime`, want.clockId);
  else checkInstant(ch.actualPhysicsTime, `${field}.actualPhysicsTime`, want.clockId);
  require_(ch.error && ['absolute', 'relative'].includes(ch.error.kind) && Number.isFinite(ch.error.value) && ch.error.value >= 0,
    `${field}.error`, 'missing-error', 'must declare { kind: "absolute" | "relative", value ≥ 0 }');
  return ch;
}
