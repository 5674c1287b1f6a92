// The environment/lighting boundary (issue 12, lesson 11): contracts of the snapshots, the scheduler,
// the precipitation books, the presentation closure and QualityTransition. CPU only.
import { describe, it, expect } from 'vitest';
import { physicsContext } from '../examples/webgpu-weather-volume-clouds/boundary/context.js';
import { physicsInstant } from '../examples/webgpu-weather-volume-clouds/boundary/time.js';
import { environmentForcingSnapshot, readForcing } from '../examples/webgpu-weather-volume-clouds/boundary/forcing.js';
import { lightingTransportSnapshot, readLighting, AttenuationLedger } from '../examples/webgpu-weather-volume-clouds/boundary/lighting.js';
import { CloudBoundaryScheduler } from '../examples/webgpu-weather-volume-clouds/boundary/scheduler.js';
import { CloudBoundaryError } from '../examples/webgpu-weather-volume-clouds/boundary/errors.js';
import { conservationGroup, checkConservation, CAUSAL_DEFAULTS } from '../examples/webgpu-weather-volume-clouds/boundary/precipitation.js';
import { qualityTransition } from '../examples/webgpu-weather-volume-clouds/boundary/qualityTransition.js';
import { sealPresentationSnapshot, verifyClosure, viewPreparationPublication, CameraViewPublisher, checkCandidate } from '../examples/webgpu-weather-volume-clouds/boundary/presentation.js';
import { NODE_DEFAULTS } from '../examples/webgpu-weather-volume-clouds/config/index.js';

const ctx = physicsContext({ contextId: 'world', version: 2, clockId: 'sim' });
const at = (s) => physicsInstant('sim', s);
const params = () => ({ medium: { density: { ...structuredClone(NODE_DEFAULTS.medium.density), weatherMap: { procedural: { seed: 3, octaves: 3, cellsPerTile: 4, coverage: [0.5, 0, 0, 0] }, size: [64, 64], extent: [16000, 16000] } } } });
const wind = (t, v = [10, 0, 0], rev = 0, extra = {}) => environmentForcingSnapshot({ context: ctx, snapshotId: 'wind', revision: rev, sampleInstant: at(t), airVelocity: v, ...extra });
const light = (t, rev = 0, extra = {}) => lightingTransportSnapshot({ context: ctx, snapshotId: 'sky', revision: rev, sampleInstant: at(t), directionToSun: [0, 0.6, 0.8], solarIrradiance: [3, 3, 3], ...extra });
const fieldOf = (fn) => { try { fn(); } catch (e) { if (e instanceof CloudBoundaryError) return e.field; throw e; } return null; };

describe('snapshots are immutable and consumed, never mutated', () => {
  it('forcing and lighting are deep-frozen; the scheduler leaves them as they were', () => {
    const f = wind(0), l = light(0), before = JSON.stringify([f, l]);
    expect(Object.isFrozen(f) && Object.isFrozen(f.channels.airVelocity) && Object.isFrozen(f.channels.airVelocity.value)).toBe(true);
    expect(() => { 'use strict'; f.channels.airVelocity.value[0] = 99; }).toThrow(TypeError);
    const s = new CloudBoundaryScheduler({ context: ctx, params: params(), mode: 'causal' });
    s.step({ instant: at(0), forcing: f, lighting: l }); s.step({ instant: at(10), forcing: f, lighting: l });
    expect(JSON.stringify([f, l])).toBe(before);
    expect(Object.isFrozen(s.committed) && Object.isFrozen(s.committed.density.airDisplacement)).toBe(true);
  });
  it('an unfrozen snapshot is refused', () => {
    const f = JSON.parse(JSON.stringify(wind(0)));
    expect(fieldOf(() => readForcing(f, ctx, [0, 1000]))).toBe('forcing');
  });
});

describe('typed errors name the field', () => {
  const cases = [
    ['forcing on another clock', () => readForcing(environmentForcingSnapshot({ context: ctx, snapshotId: 'w', revision: 0, sampleInstant: physicsInstant('wall', 0), airVelocity: [1, 0, 0] }), ctx, [0, 1000]), 'forcing.sampleInstant.clockId'],
    ['forcing in km/h', () => { const f = wind(0); const g = structuredClone(f); g.channels.airVelocity.unit = 'km h-1'; return readForcing(Object.freeze({ ...g, channels: Object.freeze({ airVelocity: Object.freeze({ ...g.channels.airVelocity, actualPhysicsTime: f.sampleInstant, value: Object.freeze([1, 0, 0]) }) }) }), ctx, [0, 1000]); }, 'forcing.channels.airVelocity.unit'],
    ['forcing of another context version', () => readForcing(environmentForcingSnapshot({ context: { ...ctx, version: 1, frame: ctx.frame }, snapshotId: 'w', revision: 0, sampleInstant: at(0), airVelocity: [1, 0, 0] }), ctx, [0, 1000]), 'forcing.contextVersion'],
    ['forcing that does not cover the layers', () => readForcing(wind(0, [1, 0, 0], 0, { altitudeRange: [0, 800] }), ctx, [750, 1650]), 'forcing.supportDomain'],
    ['a non-finite wind', () => readForcing(wind(0, [NaN, 0, 0]), ctx, [0, 1000]), 'forcing.channels.airVelocity.value'],
    ['lighting channel sampled at another time', () => readLighting(Object.freeze({ ...light(0), channels: Object.freeze({ ...light(0).channels, sunDirection: light(5).channels.sunDirection }) }), ctx), 'lighting.channels.sunDirection.actualPhysicsTime'],
    ['a world not in metres', () => new CloudBoundaryScheduler({ context: physicsContext({ contextId: 'w', version: 0, clockId: 'sim', metresPerWorldUnit: 0.01 }), params: params(), mode: 'appearance' }), 'context.metresPerWorldUnit'],
    ['a mode left implicit', () => new CloudBoundaryScheduler({ context: ctx, params: params() }), 'mode'],
    ['a step back in time', () => { const s = new CloudBoundaryScheduler({ context: ctx, params: params(), mode: 'appearance' }); s.step({ instant: at(5), forcing: wind(5), lighting: light(5) }); s.step({ instant: at(4), forcing: wind(4), lighting: light(4) }); }, 'instant'],
    ['a forcing sampled in the future', () => new CloudBoundaryScheduler({ context: ctx, params: params(), mode: 'appearance' }).step({ instant: at(1), forcing: wind(2), lighting: light(1) }), 'forcing.sampleInstant'],
    ['causal precipitation from a texture map', () => new CloudBoundaryScheduler({ context: ctx, params: { medium: { density: { ...params().medium.density, weatherMap: { texture: { isTexture: true, image: { width: 64, height: 64 } }, size: [64, 64], extent: [16000, 16000] } } } }, mode: 'causal' }), null],
  ];
  for (const [name, fn, field] of cases) it(name, () => {
    if (field === null) { expect(() => fn()).toThrow(); return; }
    expect(fieldOf(fn)).toBe(field);
  });
});

describe('atmospheric attenuation is applied exactly once, by id', () => {
  const T = [0.8, 0.7, 0.6];
  it('a factor not yet in the channel is applied once', () => {
    const r = readLighting(light(0, 0, { factors: [{ factorId: 'atmosphere.transmittance', version: 3, transmittance: T }] }), ctx);
    expect(r.irradiance).toEqual([3 * 0.8, 3 * 0.7, 3 * 0.6].map((x) => expect.closeTo(x, 12)));
    expect(r.appliedFactorIds).toEqual(['atmosphere.transmittance@3']);
  });
  it('a factor the channel already contains is not applied again (E, not E·T)', () => {
    const r = readLighting(light(0, 0, { factors: [{ factorId: 'atmosphere.transmittance', version: 3, transmittance: T }], applied: ['atmosphere.transmittance@3'] }), ctx);
    expect(r.irradiance).toEqual([3, 3, 3]);
  });
  it('a second application of one id throws (the double-attenuation variant fails)', () => {
    const ledger = new AttenuationLedger();
    ledger.apply('atmosphere.transmittance@3', 'x');
    expect(() => ledger.apply('atmosphere.transmittance@3', 'x')).toThrow(/exactly once/);
    expect(() => new AttenuationLedger(['atmosphere.transmittance@3']).apply('atmosphere.transmittance@3', 'x')).toThrow(CloudBoundaryError);
  });
  it('a cloud factor offered as atmosphere is refused (self-shadowing is the clouds\' own)', () => {
    expect(fieldOf(() => readLighting(light(0, 0, { factors: [{ factorId: 'cloud.shadow', version: 1, transmittance: T }] }), ctx))).toBe('lighting.attenuationFactors[0].factorId');
  });
  it('the shadow output excludes the atmospheric factors and versions on its own inputs', () => {
    const s = new CloudBoundaryScheduler({ context: ctx, params: params(), mode: 'appearance' });
    const l = light(0, 0, { factors: [{ factorId: 'atmosphere.transmittance', version: 3, transmittance: T }] });
    s.step({ instant: at(0), forcing: wind(0), lighting: l });
    const a = s.noteShadowOutput(), b = s.noteShadowOutput();
    expect(a.version).toBe(b.version);
    expect(a.factorId.startsWith('cloud.')).toBe(true);
    expect(a.excludesFactorIds).toEqual(['atmosphere.transmittance@3']);
    s.step({ instant: at(1), forcing: wind(1), lighting: l });
    expect(s.noteShadowOutput().version).toBe(a.version + 1);
  });
});

describe('independent versions and atomic commits', () => {
  it('density, emission and lighting input advance independently', () => {
    const s = new CloudBoundaryScheduler({ context: ctx, params: params(), mode: 'causal' });
    const l0 = light(0, 0);
    s.step({ instant: at(0), forcing: wind(0), lighting: l0 });
    expect(s.committed.versions).toMatchObject({ density: 1, emission: 0, lightingInput: 1 });
    expect(s.committedEmission()).toBe(null);                      // no interval yet
    s.step({ instant: at(10), forcing: wind(10), lighting: l0 });
    expect(s.committed.versions).toMatchObject({ density: 2, emission: 1, lightingInput: 1 });
    s.step({ instant: at(10), forcing: wind(10), lighting: light(10, 1) });   // no time: a new density generation, same emission, new lighting
    expect(s.committed.versions).toMatchObject({ density: 3, emission: 1, lightingInput: 2 });
    expect(s.committedEmission().generation).toBe(1);
  });
  it('a step that fails validation commits nothing', () => {
    const s = new CloudBoundaryScheduler({ context: ctx, params: params(), mode: 'causal' });
    s.step({ instant: at(0), forcing: wind(0), lighting: light(0) });
    const before = s.committed;
    expect(() => s.step({ instant: at(10), forcing: wind(10), lighting: light(10, 0, { solarIrradiance: [3, -1, 3] }) })).toThrow(CloudBoundaryError);
    expect(s.committed).toBe(before);
  });
  it('appearance-only mode publishes no emission channel', () => {
    const s = new CloudBoundaryScheduler({ context: ctx, params: params(), mode: 'appearance' });
    s.step({ instant: at(0), forcing: wind(0), lighting: light(0) }); s.step({ instant: at(60), forcing: wind(60), lighting: light(60) });
    expect(s.committed.emission).toBe(null);
  });
  it('the air displacement is ∫v dt under the forcing\'s hold policy', () => {
    const s = new CloudBoundaryScheduler({ context: ctx, params: params(), mode: 'appearance' });
    s.step({ instant: at(0), forcing: wind(0, [10, 0, 0]), lighting: light(0) });
    s.step({ instant: at(30), forcing: wind(30, [0, 0, -5], 1), lighting: light(0) });    // [0, 30] held the first wind
    s.step({ instant: at(50), forcing: wind(50, [0, 0, -5], 2), lighting: light(0) });
    expect(s.committed.density.airDisplacement).toEqual([300, 0, -100]);
    expect(s.present(at(60)).render.airDisplacement).toEqual([300, 0, -150]);   // carried analytically at the latched wind
  });
});

describe('causal precipitation: the water books close', () => {
  const run = (steps, dt, coverage = (k) => 1) => {
    const s = new CloudBoundaryScheduler({ context: ctx, params: params(), mode: 'causal' });
    let residual = 0, through = 0, emitted = 0;
    for (let k = 0; k <= steps; k++) {
      s.coverageScale = coverage(k);
      s.step({ instant: at(k * dt), forcing: wind(k * dt), lighting: light(0) });
      const e = s.committed.emission;
      if (k > 0) { residual += e.conservation.residual; through += e.conservation.boundaryFluxes.reduce((a, f) => a + f.amount, 0); emitted += e.totalMass; }
    }
    return { s, residual, through, emitted };
  };
  it('the conservation residual over 2 h with coverage changes stays below 1e-9 of the mass moved', () => {
    const { residual, through, emitted } = run(720, 10, (k) => (k < 240 ? 1 : k < 480 ? 1.6 : 0.7));
    expect(emitted).toBeGreaterThan(0);
    expect(Math.abs(residual)).toBeLessThan(1e-9 * through);
  });
  it('channels: interval times, units, phases, flux ≥ 0 and their sum equals the emitted mass', () => {
    const { s } = run(6, 60, () => 1.5);
    const e = s.committed.emission, iv = e.emissionInterval;
    for (const ch of Object.values(e.channels)) {
      expect(ch.unit).toBe('kg m-2 s-1');
      expect(ch.actualPhysicsTime).toEqual(iv);
      expect(ch.value.every((x) => x >= 0)).toBe(true);
    }
    expect(e.phaseFractions.liquid + e.phaseFractions.ice).toBe(1);
    const area = (16000 * 16000) / 256, dt = iv.end - iv.start;
    const total = e.channels.liquidMassFlux.value.reduce((a, b) => a + b, 0) * area * dt + e.channels.iceMassFlux.value.reduce((a, b) => a + b, 0) * area * dt;
    expect(total).toBeCloseTo(e.totalMass, 6);
    expect(e.fallModel.delayS.liquid).toBeCloseTo(s.density.layers[0].base / 5, 9);
    expect(e.errorLedger.entries.map((x) => x.source)).toContain('forcing.channels.airVelocity.error');
  });
  it('a steady column rains at the closed-form rate (W_eq − W_crit)/τr', () => {
    const { s } = run(400, 60);
    const c = CAUSAL_DEFAULTS, e = s.committed.emission, W = s.committed.density.columns;
    // The capacity is what W relaxes to without rain; recover it from the state: cap = W + τc·rain(W)/τr.
    let worst = 0;
    W.forEach((w, i) => {
      const flux = e.channels.liquidMassFlux.value[i] + e.channels.iceMassFlux.value[i];
      const expected = Math.max(w - c.autoconversionThreshold, 0) / c.rainTimescale;
      worst = Math.max(worst, Math.abs(flux - expected) / Math.max(expected, 1e-12) * (expected > 1e-9 ? 1 : 0));
    });
    expect(worst).toBeLessThan(0.01);
  });
  it('books that lose the emission fail (the wrong variant)', () => {
    const before = new Float64Array([1, 1]), after = new Float64Array([0.5, 1]);
    const g = conservationGroup({ groupId: 'x', before, after, evolved: { condensed: 0, evaporated: 0, emitted: new Float64Array([0, 0]) }, cellArea: 1, tolerance: 1e-9 });
    expect(g.closed).toBe(false);
    expect(() => checkConservation(g)).toThrow(/exceeds the tolerance/);
  });
});

describe('QualityTransition', () => {
  it('a physics-authoritative change without one is rejected, the params unchanged', () => {
    const s = new CloudBoundaryScheduler({ context: ctx, params: params(), mode: 'causal' });
    const p2 = { ...params(), medium: { ...params().medium, betaS: 0.06 } };
    expect(fieldOf(() => s.setParams(p2))).toBe('transition');
    expect(s.params.medium.betaS[0]).toBe(0.04);
    expect(fieldOf(() => s.setParams(p2, { transition: qualityTransition({ transitionId: 't1', reason: 'denser', fields: ['medium.density'], effectiveInstant: at(0) }) }))).toBe('transition.fields');
    const ch = s.setParams(p2, { transition: qualityTransition({ transitionId: 't1', reason: 'denser cloud', fields: ['medium.betaS'], effectiveInstant: at(0) }) });
    expect(ch.physics).toEqual(['medium.betaS']);
    expect(s.transitions.map((t) => t.transitionId)).toEqual(['t1']);
  });
  it('a rendering-only change (tier, march, temporal scale, shadow resolution) stays local', () => {
    const s = new CloudBoundaryScheduler({ context: ctx, params: params(), mode: 'appearance' });
    const ch = s.setParams({ ...params(), quality: 'high', temporal: { route: 'sparse', scale: 2 }, shadow: { mode: 'map', resolution: 128 } });
    expect(ch.physics).toEqual([]);
    expect(ch.local.length).toBeGreaterThan(0);
  });
  it('params holding a DirectionalLight and HemisphereLight (as a viewer passes them) classify without walking the scene graph', async () => {
    const { DirectionalLight, HemisphereLight } = await import('three');
    const withLights = () => ({ ...params(), sun: new DirectionalLight(), sky: new HemisphereLight() });
    const s = new CloudBoundaryScheduler({ context: ctx, params: withLights(), mode: 'causal' });
    expect(s.setParams({ ...withLights(), quality: 'high' }).physics).toEqual([]);
  });
  it('a change of the emission model or cadence is physics-authoritative', () => {
    const s = new CloudBoundaryScheduler({ context: ctx, params: params(), mode: 'causal' });
    expect(fieldOf(() => s.setParams(params(), { precipitation: { rainTimescale: 300 } }))).toBe('transition');
    expect(fieldOf(() => s.setParams(params(), { cadenceS: 1 }))).toBe('transition');
  });
});

describe('presentation: candidate, camera view, seal and closure', () => {
  const setup = () => {
    const s = new CloudBoundaryScheduler({ context: ctx, params: params(), mode: 'causal' });
    s.step({ instant: at(0), forcing: wind(0), lighting: light(0) }); s.step({ instant: at(1), forcing: wind(1), lighting: light(1) });
    const { candidate } = s.present(at(1.02));
    const cam = { matrixWorld: { elements: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 5, 6, 7, 1] }, matrixWorldInverse: { elements: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, -5, -6, -7, 1] }, projectionMatrix: { elements: Array.from({ length: 16 }, (_, i) => (i % 5 === 0 ? 1 : 0)) } };
    const view = new CameraViewPublisher().publish(cam, at(1.02));
    const prep = viewPreparationPublication({ viewPreparationId: 'prep/1', cameraPublicationId: view.publicationId, resourceLeases: [{ leaseId: 'history/1' }], resourceLeaseRefs: ['shadow/3'] });
    return { candidate, view, prep };
  };
  it('pairs for density and emission, each arm with its own provenance and instant; no view state', () => {
    const { candidate } = setup();
    expect(candidate.presentedStatePairs.map((p) => p.stream)).toEqual(['cloudDensity', 'precipitationEmission']);
    for (const p of candidate.presentedStatePairs) {
      expect(p.previousPresented.provenance).not.toBe(p.currentPresented.provenance);
      expect(p.currentPresented.presentedInstant.seconds).toBe(1.02);
      expect(p.currentPresented.provenance.policy).toBe('analytic');
    }
    expect(fieldOf(() => checkCandidate({ ...candidate, camera: {} }))).toBe('candidate.camera');
  });
  it('the sealed snapshot holds ids and refs only, and its closure is exact', () => {
    const { candidate, view, prep } = setup();
    const snap = sealPresentationSnapshot({ snapshotId: 's1', candidate, cameraView: view, viewPreparation: prep });
    expect(Object.keys(snap).sort()).toEqual(['candidateId', 'cameraPublicationId', 'closureManifest', 'eventSequenceRanges', 'kind', 'presentationTargetId', 'presentedStatePairRefs', 'resourceLeaseRefs', 'sealVersion', 'snapshotId', 'viewId', 'viewPreparationId'].sort());
    expect(verifyClosure(snap, { candidate, viewPreparation: prep })).toBe(true);
    const m = snap.closureManifest;
    const broken = (manifest) => ({ ...snap, closureManifest: { ...m, ...manifest } });
    expect(() => verifyClosure(broken({ exactRequiredLeaseIds: m.exactRequiredLeaseIds.slice(1) }), { candidate, viewPreparation: prep })).toThrow(/lacks lease/);
    expect(() => verifyClosure(broken({ exactRequiredLeaseIds: [...m.exactRequiredLeaseIds, 'extra/9'] }), { candidate, viewPreparation: prep })).toThrow(/no binding holds/);
    expect(() => verifyClosure(broken({ exactEventRangeIds: m.exactEventRangeIds.slice(1) }), { candidate, viewPreparation: prep })).toThrow(/lacks event range/);
    expect(() => verifyClosure(broken({ exactEventRangeIds: [...m.exactEventRangeIds, 'x'] }), { candidate, viewPreparation: prep })).toThrow(/no pair holds/);
  });
  it('the camera publication carries previous and current views; a cut makes them equal', () => {
    const p = new CameraViewPublisher();
    const cam = (x) => ({ matrixWorld: { elements: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, x, 0, 0, 1] }, matrixWorldInverse: { elements: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, -x, 0, 0, 1] }, projectionMatrix: { elements: new Array(16).fill(0).map((_, i) => (i % 5 ? 0 : 1)) } });
    p.publish(cam(0), at(0));
    const v = p.publish(cam(3), at(0.1));
    expect(v.globalToRenderPrevious.matrix[12]).toBe(-0); expect(v.globalToRenderCurrent.matrix[12]).toBe(-3);
    expect(v.previousRenderSampleInstant.seconds).toBe(0);
    p.cut();
    const w = p.publish(cam(9), at(0.2));
    expect(w.globalToRenderPrevious).toEqual(w.globalToRenderCurrent);
  });
});

describe('the clouds() node at the boundary (no GPU)', () => {
  it('bound, a physics change through sky.setParams needs a QualityTransition; the node and the scheduler move together', async () => {
    const { PerspectiveCamera } = await import('three/webgpu');
    const { clouds } = await import('../examples/webgpu-weather-volume-clouds/CloudsNode.js');
    const sky = clouds(null, new PerspectiveCamera(60, 16 / 9, 1, 2e4), params());
    const s = new CloudBoundaryScheduler({ context: ctx, params: sky.rawParams, mode: 'causal' });
    sky.bindBoundary(s);
    const denser = { ...params(), medium: { ...params().medium, betaS: 0.08 } };
    expect(fieldOf(() => sky.setParams(denser))).toBe('transition');
    expect(sky.params.medium.betaS[0]).toBe(0.04);
    expect(s.params.medium.betaS[0]).toBe(0.04);
    sky.setParams(denser, { transition: qualityTransition({ transitionId: 'storm', reason: 'denser cloud', fields: ['medium.betaS'], effectiveInstant: at(0) }) });
    expect(sky.params.medium.betaS[0]).toBe(0.08);
    expect(s.params.medium.betaS[0]).toBe(0.08);
    sky.setParams({ ...denser, quality: 'high' });                 // a tier change stays local
    expect(sky.params.quality).toBe('high');
    sky.dispose();
  });
  it('standaloneSnapshots: the wind is the params\' advection, the sun the node\'s, no atmospheric factor', async () => {
    const { PerspectiveCamera } = await import('three/webgpu');
    const { clouds } = await import('../examples/webgpu-weather-volume-clouds/CloudsNode.js');
    const sky = clouds(null, new PerspectiveCamera(60, 16 / 9, 1, 2e4), { ...params(), sun: { directionToSun: [0, 0.6, 0.8], irradiance: [2, 3, 4] } });
    sky.time.value = 42;
    const { forcing, lighting } = sky.standaloneSnapshots(ctx);
    expect(readForcing(forcing, ctx, [1000, 2400]).airVelocity).toEqual(NODE_DEFAULTS.medium.density.advection);
    expect(forcing.sampleInstant.seconds).toBe(42);
    const l = readLighting(lighting, ctx);
    expect(l.irradiance).toEqual([2, 3, 4]);
    expect(l.appliedFactorIds).toEqual([]);
    sky.dispose();
  });
});

describe('review fixes', () => {
  it('a refused model option restores every scheduler field', () => {
    const s = new CloudBoundaryScheduler({ context: ctx, params: params(), mode: 'causal' });
    const before = { cells: s.precipitationOptions.cells, key: JSON.stringify(s.physicsKey.precipitation) };
    expect(fieldOf(() => s.setParams(params(), { precipitation: { cells: 3 } }))).toBe('precipitation.cells');
    expect(s.precipitationOptions.cells).toBe(before.cells);
    expect(JSON.stringify(s.physicsKey.precipitation)).toBe(before.key);
  });
  it('a partial relativeUncertainty merges with the defaults; a NaN one is refused', () => {
    const s = new CloudBoundaryScheduler({ context: ctx, params: params(), mode: 'causal', precipitation: { relativeUncertainty: { fill: 0.2 } } });
    s.step({ instant: at(0), forcing: wind(0), lighting: light(0) }); s.step({ instant: at(60), forcing: wind(60), lighting: light(60) });
    expect(s.committed.emission.uncertainty.relative).toBeCloseTo(Math.hypot(0.3, 0.2, 0.5, s.committed.emission.errorLedger.entries[3].value), 12);
    expect(fieldOf(() => new CloudBoundaryScheduler({ context: ctx, params: params(), mode: 'causal', precipitation: { relativeUncertainty: { fill: NaN } } }))).toBe('precipitation.relativeUncertainty.fill');
  });
  it('a factor listed twice throws (not applied once silently); an undeclared applied id is refused', () => {
    const f = { factorId: 'atmosphere.transmittance', version: 3, transmittance: [0.8, 0.7, 0.6] };
    expect(() => readLighting(light(0, 0, { factors: [f, f] }), ctx)).toThrow(/exactly once/);
    expect(fieldOf(() => readLighting(light(0, 0, { factors: [f], applied: ['nonexistent@9'] }), ctx))).toBe('lighting.channels.solarIrradiance.appliedAttenuationFactorIds');
  });
  it('present() refuses an instant before the commit and returns a frozen presentation', () => {
    const s = new CloudBoundaryScheduler({ context: ctx, params: params(), mode: 'appearance' });
    s.step({ instant: at(10), forcing: wind(10), lighting: light(10) });
    expect(fieldOf(() => s.present(at(-100)))).toBe('instant');
    expect(Object.isFrozen(s.present(at(11)).render)).toBe(true);
  });
  it('binding a scheduler built from other physics is refused', async () => {
    const { PerspectiveCamera } = await import('three/webgpu');
    const { clouds } = await import('../examples/webgpu-weather-volume-clouds/CloudsNode.js');
    const sky = clouds(null, new PerspectiveCamera(60, 16 / 9, 1, 2e4), params());
    const other = new CloudBoundaryScheduler({ context: ctx, params: { ...params(), medium: { ...params().medium, betaS: 0.09 } }, mode: 'appearance' });
    expect(fieldOf(() => sky.bindBoundary(other))).toBe('boundary');
    const windy = new CloudBoundaryScheduler({ context: ctx, params: { ...params(), medium: { ...params().medium, density: { ...params().medium.density, advection: [30, 0, 0] } } }, mode: 'appearance' });
    expect(sky.bindBoundary(windy).boundary).toBe(windy);             // the wind is the forcing's: not a physics difference
    sky.dispose();
  });
});
