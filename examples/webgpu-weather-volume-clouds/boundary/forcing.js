// EnvironmentForcingSnapshot: the coordinator's wind, sampled at one PhysicsInstant. The clouds read
// the air velocity (m/s, world frame) from it; their own `motion` per layer is a separate velocity
// relative to the air. They never write, copy under their own revision, or re-clock a forcing snapshot.
import { CloudBoundaryError, require_, deepFreeze, isFiniteVec } from './errors.js';
import { checkInstant } from './time.js';
import { sampledChannel, checkChannel } from './context.js';

const INTERPOLATION = ['hold', 'linear'];
const footprint = (f, field) => {
  require_(f && isFiniteVec(f.centre, 2) && isFiniteVec(f.halfExtents, 2) && f.halfExtents.every((h) => h > 0) && Array.isArray(f.axes) && f.axes.length === 2 && f.axes.every((a) => isFiniteVec(a, 2)),
    field, 'footprint', 'must be an oriented rectangle { centre: [x, y], axes: [[ax, ay], [bx, by]], halfExtents: [a, b] } in metres');
};

/**
 * The coordinator's side: build a forcing snapshot (frozen).
 * @param {object} o
 * @param {object} o.context the PhysicsContext
 * @param {string} o.snapshotId @param {number} o.revision @param {string} [o.publisher]
 * @param {object} o.sampleInstant PhysicsInstant
 * @param {number[]} o.airVelocity m/s in the world frame
 * @param {number} [o.airVelocityError] m/s, one standard uncertainty
 * @param {[number, number]} [o.altitudeRange] the support domain in altitude (m)
 * @param {number} [o.cadenceS] how often the coordinator publishes
 */
export function environmentForcingSnapshot({ context, snapshotId, revision, publisher = 'environment', sampleInstant, airVelocity, airVelocityError = 0.5,
  altitudeRange = [0, 20000], cadenceS = 0.1, interpolation = 'hold', footprint: fp = null, filter = { spatialM: 1000, temporalS: 1, band: 'mesoscale mean' } }) {
  const box = fp ?? { centre: [0, 0], axes: [[1, 0], [0, 1]], halfExtents: [50000, 50000] };
  return deepFreeze({
    kind: 'EnvironmentForcingSnapshot', snapshotId, revision, publisher, contextId: context.contextId, contextVersion: context.version,
    sampleInstant, frame: context.frame.id, supportDomain: { altitudeMin: altitudeRange[0], altitudeMax: altitudeRange[1] },
    cadence: { periodS: cadenceS }, interpolation, footprint: { requested: box, actual: box }, filter,
    channels: { airVelocity: sampledChannel({ channelId: `${snapshotId}/airVelocity`, quantity: 'airVelocity', unit: 'm s-1', basis: context.frame.id, value: airVelocity,
      actualPhysicsTime: sampleInstant, error: { kind: 'absolute', value: airVelocityError }, filter }) },
  });
}

/**
 * The clouds' side: check a forcing snapshot against the context and the layers it must cover.
 * @param {object} f @param {object} context @param {[number, number]} layerRange altitude span of the cloud layers (m)
 * @returns {{ airVelocity: number[], error: number, instant: object }}
 */
export function readForcing(f, context, layerRange) {
  if (!f || f.kind !== 'EnvironmentForcingSnapshot') throw new CloudBoundaryError('forcing', 'not-forcing', 'must be an EnvironmentForcingSnapshot');
  require_(Object.isFrozen(f), 'forcing', 'mutable', 'must be frozen (the coordinator publishes immutable snapshots)');
  require_(f.contextId === context.contextId && f.contextVersion === context.version, 'forcing.contextVersion', 'context-mismatch',
    `is for context ${f.contextId}@${f.contextVersion}, the clouds run ${context.contextId}@${context.version}`);
  require_(typeof f.snapshotId === 'string' && Number.isInteger(f.revision), 'forcing.revision', 'not-version', 'needs a snapshotId and an integer revision');
  require_(f.frame === context.frame.id, 'forcing.frame', 'frame-mismatch', `is "${f.frame}", the context's frame is "${context.frame.id}"`);
  checkInstant(f.sampleInstant, 'forcing.sampleInstant', context.clockId);
  require_(INTERPOLATION.includes(f.interpolation), 'forcing.interpolation', 'policy', `must be one of ${INTERPOLATION.join(', ')}`);
  require_(Number.isFinite(f.cadence?.periodS) && f.cadence.periodS > 0, 'forcing.cadence.periodS', 'not-positive', 'must be > 0 s');
  footprint(f.footprint?.requested, 'forcing.footprint.requested'); footprint(f.footprint?.actual, 'forcing.footprint.actual');
  require_(f.filter && typeof f.filter === 'object', 'forcing.filter', 'missing', 'must declare its spatial/temporal filter or band');
  const d = f.supportDomain;
  require_(d && d.altitudeMin <= layerRange[0] && d.altitudeMax >= layerRange[1], 'forcing.supportDomain', 'does-not-cover',
    `altitude ${d?.altitudeMin}–${d?.altitudeMax} m does not cover the cloud layers ${layerRange[0]}–${layerRange[1]} m`);
  const ch = checkChannel(f.channels?.airVelocity, 'forcing.channels.airVelocity', { quantity: 'airVelocity', unit: 'm s-1', n: 3, clockId: context.clockId, time: 'instant' });
  require_(ch.actualPhysicsTime.seconds === f.sampleInstant.seconds, 'forcing.channels.airVelocity.actualPhysicsTime', 'clock-mismatch',
    `is ${ch.actualPhysicsTime.seconds} s; the snapshot samples at ${f.sampleInstant.seconds} s (a hold policy states that in the provenance, not here)`);
  return { airVelocity: [...ch.value], error: ch.error.value, instant: f.sampleInstant };
}
