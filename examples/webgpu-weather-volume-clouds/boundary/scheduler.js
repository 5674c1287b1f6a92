// The clouds' side of the boundary, one step per coordinator tick:
//   latch forcing + lighting (checked, never mutated) → evolve a provisional cloud state (air
//   displacement ∫v dt, the precipitation columns) → derive and validate the emission from it →
//   commit the density and emission generations in one assignment.
// Density, emission, lighting input and shadow output are versioned independently. Consumers read only
// `committed` (and `committedEmission()`); a step that fails validation commits nothing.
import { validateCloudParams, CloudParamsError } from '../config/index.js';
import { proceduralWeatherMap } from '../noise/weatherMap.js';
import { CloudBoundaryError, require_, deepFreeze } from './errors.js';
import { checkInstant, physicsInstant, physicsTimeInterval } from './time.js';
import { checkContext, sampledChannel } from './context.js';
import { readForcing } from './forcing.js';
import { readLighting } from './lighting.js';
import { causalOptions, waterCapacity, evolveColumns, iceFraction, conservationGroup, checkConservation } from './precipitation.js';
import { classifyChange, checkTransition } from './qualityTransition.js';
import { presentationCandidate } from './presentation.js';
import { boundaryPhysics } from './nodeBinding.js';

const MODES = ['appearance', 'causal'];

export class CloudBoundaryScheduler {
  /**
   * @param {object} o
   * @param {object} o.context PhysicsContext
   * @param {object} o.params clouds() params (validateCloudParams); the wind, clock and sun in them are ignored: they come from the snapshots
   * @param {'appearance'|'causal'} o.mode appearance-only (no emission channel) or causal precipitation
   * @param {object} [o.precipitation] causal-mode model options (precipitation.js CAUSAL_DEFAULTS)
   * @param {number} [o.cadenceS] seconds between steps the coordinator promises (declared in the emission)
   */
  constructor({ context, params, mode, precipitation = {}, cadenceS = 0.1 }) {
    this.context = checkContext(context);
    require_(MODES.includes(mode), 'mode', 'not-mode', `must be chosen explicitly: "appearance" or "causal", got ${mode}`);
    require_(Number.isFinite(cadenceS) && cadenceS > 0, 'cadenceS', 'not-positive', 'must be > 0 s');
    this.mode = mode;
    this._setParams(params, precipitation, cadenceS);
    /** The latest committed publication (frozen), or null before the first step. */
    this.committed = null;
    this.previousCommitted = null;
    /** Independent versions; `transitions` logs every accepted QualityTransition. */
    this.versions = { density: 0, emission: 0, lightingInput: 0, shadowOutput: 0 };
    this.transitions = [];
    /** The last present() result: what a bound clouds() node renders this frame. */
    this.lastPresentation = null;
    this._shadowInputs = null;
    this.coverageScale = this.density.coverageScale;
  }

  _setParams(params, precipitation, cadenceS) {
    const r = validateCloudParams(params);
    if (!r.ok) throw new CloudParamsError(r.errors);
    const d = r.normalized.medium.density;
    require_(d.kind === 'weather', 'params.medium.density.kind', 'unsupported', 'the boundary drives a weather density (wind and clock); box and grid media have neither');
    this.params = r.normalized; this.density = d; this.cadenceS = cadenceS;
    this.layerRange = [Math.min(...d.layers.map((L) => L.base)), Math.max(...d.layers.map((L) => L.top))];
    this.precipitationOptions = this.mode === 'causal' ? causalOptions(precipitation, d.layers) : null;
    // The wind, clock and coverage scale in params are not the boundary's physics (they come from the snapshots and the coordinator).
    const { sun, sky, ...rest } = r.normalized;              // the sun and sky light are the lighting snapshot's / the app's
    this.physicsKey = { ...rest, ...boundaryPhysics(r.normalized), precipitation: this.mode === 'causal' ? { mode: 'causal', ...this.precipitationOptions } : { mode: 'appearance' }, cadence: cadenceS };
    if (this.mode === 'causal') {
      const wm = d.weatherMap;
      require_(!wm.texture, 'params.medium.density.weatherMap', 'needs-data', 'causal precipitation reads the weather map on the CPU: give `data` or `procedural`, not a texture');
      require_(wm.size[0] === wm.size[1] && wm.size[0] % this.precipitationOptions.cells === 0, 'precipitation.cells', 'not-divisor', `must divide the weather map size ${wm.size[0]}`);
      this.map = wm.data ?? proceduralWeatherMap(wm.procedural, wm.size);
      this.cellArea = (wm.extent[0] * wm.extent[1]) / this.precipitationOptions.cells ** 2;
    }
  }

  /**
   * Change the params. A physics-authoritative change (medium, precipitation model, cadence) needs a
   * QualityTransition covering every changed field; rendering-only changes pass without one.
   */
  setParams(params, { precipitation = this.precipitationOptions ?? {}, cadenceS = this.cadenceS, transition = null } = {}) {
    const KEYS = ['params', 'density', 'cadenceS', 'layerRange', 'precipitationOptions', 'physicsKey', 'map', 'cellArea'];
    const saved = Object.fromEntries(KEYS.map((k) => [k, this[k]]));
    let change;
    try {                                          // any refusal (params, model options, transition) restores everything
      this._setParams(params, precipitation, cadenceS);
      change = classifyChange(saved.physicsKey, this.physicsKey);
      checkTransition(change, transition);
    } catch (e) { Object.assign(this, saved); throw e; }
    if (transition) this.transitions.push(transition);
    return change;
  }

  /**
   * One step to `instant`: latch, evolve, derive, validate, commit.
   * @param {{ instant: object, forcing: object, lighting: object }} o
   * @returns the committed publication
   */
  step({ instant, forcing, lighting }) {
    const ctx = this.context;
    checkInstant(instant, 'instant', ctx.clockId);
    // 1. Latch (checked; the snapshots are frozen and only referenced).
    const wind = readForcing(forcing, ctx, this.layerRange), sun = readLighting(lighting, ctx);
    require_(wind.instant.seconds <= instant.seconds, 'forcing.sampleInstant', 'future', `samples at ${wind.instant.seconds} s, after the step's ${instant.seconds} s`);
    require_(sun.instant.seconds <= instant.seconds, 'lighting.sampleInstant', 'future', `samples at ${sun.instant.seconds} s, after the step's ${instant.seconds} s`);
    const prev = this.committed, t0 = prev ? prev.density.instant.seconds : instant.seconds, dt = instant.seconds - t0;
    require_(dt >= 0, 'instant', 'backwards', `${instant.seconds} s is before the last committed ${t0} s`);
    // #region lesson-11-evolve
    // 2. Evolve a provisional state. The air displacement over [t0, t1] holds the previous latch's
    //    velocity ("hold") or averages the two ("linear"), as the forcing declares.
    const vPrev = prev?.density.airVelocity ?? wind.airVelocity;
    const vStep = forcing.interpolation === 'linear' ? vPrev.map((x, i) => 0.5 * (x + wind.airVelocity[i])) : vPrev;
    const D0 = prev?.density.airDisplacement ?? [0, 0, 0];
    const airDisplacement = D0.map((x, i) => x + vStep[i] * dt);
    let columns = prev?.density.columns ?? null, emission = prev?.emission ?? null;
    if (this.mode === 'causal') {
      const c = this.precipitationOptions, betaT = this.params.medium.betaS[0] + this.params.medium.betaA[0];
      const cap = waterCapacity(this.density, this.map, betaT, this.coverageScale, c);
      const W0 = columns ?? cap;                                  // a first step starts at equilibrium capacity
      if (dt > 0) {
        const ev = evolveColumns(W0, cap, dt, c);
        // 3. Derive and validate the emission from the provisional state.
        emission = this._emission({ interval: physicsTimeInterval(ctx.clockId, t0, instant.seconds), ev, W0, wind, airDisplacement });
        columns = ev.W;
      } else columns = W0;
    }
    // #endregion
    // 4. Commit, atomically: one assignment of one frozen publication.
    const lightingVersion = sun.version;
    if (!prev || prev.lightingInput.version !== lightingVersion) this.versions.lightingInput++;
    this.versions.density++;
    if (emission && emission !== prev?.emission) this.versions.emission = emission.generation;
    const density = { generation: this.versions.density, instant, airVelocity: wind.airVelocity, airVelocityError: wind.error, airDisplacement, coverageScale: this.coverageScale,
      forcingRef: { snapshotId: forcing.snapshotId, revision: forcing.revision }, columns: columns ? Float64Array.from(columns) : null };
    const next = deepFreeze({ kind: 'CloudCommittedPublication', density, emission: this.mode === 'causal' ? emission : null,
      lightingInput: { generation: this.versions.lightingInput, version: lightingVersion, directionToSun: sun.directionToSun, irradiance: sun.irradiance, appliedFactorIds: sun.appliedFactorIds },
      versions: { ...this.versions } });
    this.previousCommitted = prev ?? next;
    this.committed = next;
    return next;
  }

  _emission({ interval, ev, W0, wind, airDisplacement }) {
    const c = this.precipitationOptions, ctx = this.context, dt = interval.end - interval.start, L = this.density.layers[c.layer];
    const total = ev.emitted.reduce((a, b) => a + b, 0) * this.cellArea;
    const tolerance = 1e-9 * Math.max(1, W0.reduce((a, b) => a + b, 0) * this.cellArea);
    const conservation = checkConservation(conservationGroup({ groupId: `cloud-water/${this.versions.emission + 1}`, before: W0, after: ev.W, evolved: ev, cellArea: this.cellArea, tolerance }));
    const fIce = iceFraction(L, c.freezingLevel), flux = Array.from(ev.emitted, (m) => m / dt);
    for (const [i, f] of flux.entries()) require_(Number.isFinite(f) && f >= 0, `emission.flux[${i}]`, 'not-finite', `must be finite and ≥ 0 kg m⁻² s⁻¹, got ${f}`);
    const u = c.relativeUncertainty, rel = Math.hypot(u.effectiveRadius, u.fill, u.timescales, ev.h / (2 * Math.min(c.rainTimescale, c.condensationTimescale)));
    const channel = (phase, share) => sampledChannel({ channelId: `precipitation/${phase}`, quantity: 'precipitationMassFlux', unit: 'kg m-2 s-1', phase,
      value: flux.map((f) => f * share), actualPhysicsTime: interval, error: { kind: 'relative', value: rel }, filter: { spatialM: Math.sqrt(this.cellArea), temporalS: dt, band: 'interval mean' } });
    const delay = { liquid: L.base / c.fallSpeed.liquid, ice: L.base / c.fallSpeed.ice };
    const wm = this.density.weatherMap, ax = this.density.shell.up === 'z' ? [0, 1] : [0, 2];
    const generation = this.versions.emission + 1;
    return {
      kind: 'PrecipitationEmissionSnapshot', snapshotId: `precipitation/${generation}`, generation, producer: 'clouds', contextId: ctx.contextId, contextVersion: ctx.version,
      emissionInterval: interval, densityGeneration: this.versions.density + 1, representation: 'column-flux-grid',
      // The columns ride with the layer's weather: the air displacement plus its own weather motion relative to the air.
      grid: { cells: [c.cells, c.cells], tileOrigin: [wm.origin[0] + airDisplacement[ax[0]] + L.motion.weather[0] * interval.end, wm.origin[1] + airDisplacement[ax[1]] + L.motion.weather[1] * interval.end], tileExtent: [...wm.extent], periodic: true,
        orientation: 'downward through the layer base (normal −up)', baseAltitude: L.base },
      channels: { liquidMassFlux: channel('liquid', 1 - fIce), iceMassFlux: channel('ice', fIce) },
      phaseFractions: { liquid: 1 - fIce, ice: fIce }, totalMass: total,
      fallModel: { kind: 'terminal-velocity column fall', fallSpeed: { ...c.fallSpeed }, fallHeight: L.base, delayS: delay,
        horizontalDrift: { liquid: wind.airVelocity.map((v) => v * delay.liquid), ice: wind.airVelocity.map((v) => v * delay.ice) } },
      cadence: { periodS: this.cadenceS }, uncertainty: { relative: rel },
      conservation,
      errorLedger: { kind: 'ErrorPropagationLedger', stateVersion: generation, entries: [
        { source: 'model.effectiveRadius', kind: 'relative', value: u.effectiveRadius, propagatesTo: 'channels.*.value', contribution: u.effectiveRadius },
        { source: 'model.fill', kind: 'relative', value: u.fill, propagatesTo: 'channels.*.value', contribution: u.fill },
        { source: 'model.timescales', kind: 'relative', value: u.timescales, propagatesTo: 'channels.*.value', contribution: u.timescales },
        { source: 'discretization.substeps', kind: 'relative', value: ev.h / (2 * Math.min(c.rainTimescale, c.condensationTimescale)), propagatesTo: 'channels.*.value', contribution: ev.h / (2 * Math.min(c.rainTimescale, c.condensationTimescale)) },
        { source: 'forcing.channels.airVelocity.error', kind: 'absolute', unit: 'm s-1', value: wind.error, propagatesTo: 'fallModel.horizontalDrift', contribution: { liquidM: wind.error * delay.liquid, iceM: wind.error * delay.ice } },
        { source: 'conservation.residual', kind: 'absolute', unit: 'kg', value: Math.abs(conservation.residual), propagatesTo: 'totalMass', contribution: Math.abs(conservation.residual) },
      ], combined: { relative: rel } },
    };
  }

  /** The committed emission (downstream rain reads only this), or null (appearance mode, or before the first interval). */
  committedEmission() { return this.committed?.emission ?? null; }

  /**
   * Record the shadow product the renderer built from a committed density and lighting generation;
   * its version advances only when either input does. Its factor id is the clouds' own.
   */
  noteShadowOutput() {
    if (!this.committed) return null;
    const key = `${this.committed.density.generation}/${this.committed.lightingInput.generation}`;
    if (key !== this._shadowInputs) { this._shadowInputs = key; this.versions.shadowOutput++; }
    return deepFreeze({ factorId: `cloud.shadow@${this.versions.shadowOutput}`, version: this.versions.shadowOutput, densityGeneration: this.committed.density.generation,
      lightingInputGeneration: this.committed.lightingInput.generation, excludesFactorIds: this.committed.lightingInput.appliedFactorIds });
  }

  /**
   * What to render at `instant` (not before the commit): the committed state carried analytically to
   * it (the air displacement at the latched velocity; the columns held), with the candidate that says
   * so. Under a "linear" forcing the next commit averages the old and new velocity over its step, so
   * the presented displacement moves by ½(v₁ − v₀)·Δt at that commit; "hold" has no such step.
   */
  present(instant) {
    require_(this.committed, 'boundary', 'not-committed', 'step() the scheduler once before presenting');
    checkInstant(instant, 'instant', this.context.clockId);
    const cur = this.committed, d = cur.density, dt = instant.seconds - d.instant.seconds;
    require_(dt >= 0, 'instant', 'before-commit', `${instant.seconds} s is before the committed state's ${d.instant.seconds} s (present the committed state forward, never back)`);
    const displacement = d.airDisplacement.map((x, i) => x + d.airVelocity[i] * dt);
    const leases = [{ leaseId: `density/${d.generation}`, resource: 'cloud density generation', generation: d.generation }];
    if (cur.emission) leases.push({ leaseId: `emission/${cur.emission.generation}`, resource: 'precipitation emission generation', generation: cur.emission.generation });
    const candidate = presentationCandidate({ candidateId: `candidate/${d.generation}@${instant.seconds}`, requestedPresentationInstant: instant,
      previous: this.previousCommitted, current: cur, policy: 'analytic', leases });
    this.lastPresentation = deepFreeze({ candidate, render: { time: instant.seconds, airVelocity: d.airVelocity, airDisplacement: displacement, directionToSun: cur.lightingInput.directionToSun,
      irradiance: cur.lightingInput.irradiance, coverageScale: d.coverageScale, densityGeneration: d.generation } });
    return this.lastPresentation;
  }
}

export { physicsInstant };
