// LightingTransportSnapshot: the sky/atmosphere owner's sun. Atmospheric attenuation reaches the
// clouds as versioned factors (attenuationFactorIds); each is applied exactly once, by id, and a
// channel says which factors its value already contains. Cloud self-shadowing is the clouds' own
// factor (the march's τ☉, the shadow product): it never contains atmospheric attenuation.
import { CloudBoundaryError, require_, deepFreeze } from './errors.js';
import { checkInstant } from './time.js';
import { sampledChannel, checkChannel } from './context.js';

/** Factor ids the clouds own; a lighting snapshot that lists one would make the clouds apply it twice. */
export const CLOUD_FACTOR_PREFIX = 'cloud.';

/**
 * The sky owner's side: build a lighting snapshot (frozen).
 * @param {object} o
 * @param {number[]} o.directionToSun unit vector, world frame
 * @param {number[]} o.solarIrradiance rgb W m⁻² (linear sRGB working basis), before the factors not in `applied`
 * @param {{ factorId: string, version: number, transmittance: number[] }[]} [o.factors] atmospheric attenuation, by id
 * @param {string[]} [o.applied] versioned factor ids ("id@version") already contained in solarIrradiance
 */
export function lightingTransportSnapshot({ context, snapshotId, revision, publisher = 'sky', sampleInstant, directionToSun, solarIrradiance, irradianceError = { kind: 'relative', value: 0.05 },
  factors = [], applied = [] }) {
  const t = sampleInstant;
  return deepFreeze({
    kind: 'LightingTransportSnapshot', snapshotId, revision, publisher, contextId: context.contextId, contextVersion: context.version, sampleInstant: t,
    channels: {
      sunDirection: sampledChannel({ channelId: `${snapshotId}/sunDirection`, quantity: 'directionToSun', unit: '1', basis: context.frame.id, value: directionToSun, actualPhysicsTime: t, error: { kind: 'absolute', value: 1e-4 } }),
      solarIrradiance: sampledChannel({ channelId: `${snapshotId}/solarIrradiance`, quantity: 'irradiance', unit: 'W m-2', basis: 'linear-srgb', filter: { band: 'rgb' }, value: solarIrradiance,
        actualPhysicsTime: t, error: irradianceError, appliedAttenuationFactorIds: [...applied] }),
    },
    attenuationFactors: factors.map((f) => ({ factorId: f.factorId, version: f.version, kind: 'atmosphericTransmittance', value: [...f.transmittance], appliesTo: ['solarIrradiance'] })),
    attenuationFactorIds: factors.map((f) => `${f.factorId}@${f.version}`),
  });
}

/** Records which versioned factors a quantity has received; a second application of one id throws. */
export class AttenuationLedger {
  constructor(already = []) { this.applied = new Set(already); }
  apply(id, field) {
    if (this.applied.has(id)) throw new CloudBoundaryError(field, 'double-attenuation', `factor ${id} is already applied to this quantity (attenuation is applied exactly once, by id)`);
    this.applied.add(id);
  }
  get ids() { return [...this.applied].sort(); }
}

/**
 * The clouds' side: the sun at the cloud layer, each listed factor applied once.
 * @returns {{ directionToSun: number[], irradiance: number[], appliedFactorIds: string[], instant: object, version: string }}
 */
export function readLighting(s, context) {
  if (!s || s.kind !== 'LightingTransportSnapshot') throw new CloudBoundaryError('lighting', 'not-lighting', 'must be a LightingTransportSnapshot');
  require_(Object.isFrozen(s), 'lighting', 'mutable', 'must be frozen (the sky owner publishes immutable snapshots)');
  require_(s.contextId === context.contextId && s.contextVersion === context.version, 'lighting.contextVersion', 'context-mismatch',
    `is for context ${s.contextId}@${s.contextVersion}, the clouds run ${context.contextId}@${context.version}`);
  checkInstant(s.sampleInstant, 'lighting.sampleInstant', context.clockId);
  const opt = { clockId: context.clockId, time: 'instant', n: 3 };
  const dir = checkChannel(s.channels?.sunDirection, 'lighting.channels.sunDirection', { ...opt, quantity: 'directionToSun', unit: '1' });
  const E = checkChannel(s.channels?.solarIrradiance, 'lighting.channels.solarIrradiance', { ...opt, quantity: 'irradiance', unit: 'W m-2' });
  for (const [k, ch] of Object.entries(s.channels)) {
    require_(ch.actualPhysicsTime.seconds === s.sampleInstant.seconds, `lighting.channels.${k}.actualPhysicsTime`, 'clock-mismatch', `is ${ch.actualPhysicsTime.seconds} s; the snapshot samples at ${s.sampleInstant.seconds} s`);
  }
  require_(E.basis === 'linear-srgb', 'lighting.channels.solarIrradiance.basis', 'basis', `must be "linear-srgb" (the cloud kernels' working basis), got "${E.basis}"`);
  require_(E.value.every((x) => x >= 0), 'lighting.channels.solarIrradiance.value', 'negative', 'must be ≥ 0');
  const n = Math.hypot(...dir.value);
  require_(Math.abs(n - 1) < 1e-3, 'lighting.channels.sunDirection.value', 'not-unit', `must be a unit vector, |d| = ${n}`);
  const ids = s.attenuationFactors.map((f) => `${f.factorId}@${f.version}`);
  require_(JSON.stringify(ids) === JSON.stringify(s.attenuationFactorIds), 'lighting.attenuationFactorIds', 'mismatch', 'must list exactly the versioned ids of attenuationFactors');
  // #region lesson-11-attenuation
  const contained = new Set(E.appliedAttenuationFactorIds ?? []);
  for (const id of contained) require_(ids.includes(id), 'lighting.channels.solarIrradiance.appliedAttenuationFactorIds', 'undeclared-factor', `${id} is not one of the snapshot's attenuationFactors`);
  const ledger = new AttenuationLedger();
  const irradiance = [...E.value];
  s.attenuationFactors.forEach((f, i) => {
    const id = ids[i];
    require_(!f.factorId.startsWith(CLOUD_FACTOR_PREFIX), `lighting.attenuationFactors[${i}].factorId`, 'cloud-factor', `"${f.factorId}" is a cloud factor; cloud self-shadowing is the clouds' own, never an atmospheric input`);
    require_(f.value.length === 3 && f.value.every((x) => x >= 0 && x <= 1), `lighting.attenuationFactors[${i}].value`, 'out-of-range', 'a transmittance must be 3 numbers in [0, 1]');
    if (contained.has(id)) return;                          // already in the channel's value: not again
    ledger.apply(id, `lighting.attenuationFactors[${i}]`);  // a factor listed twice throws here
    for (let c = 0; c < 3; c++) irradiance[c] *= f.value[c];
  });
  // #endregion
  return { directionToSun: dir.value.map((x) => x / n), irradiance, appliedFactorIds: [...new Set([...contained, ...ledger.ids])].sort(), instant: s.sampleInstant, version: `${s.snapshotId}@${s.revision}` };
}
