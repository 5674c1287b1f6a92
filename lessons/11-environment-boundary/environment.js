// A minimal environment coordinator for lesson 11 (app code, not the library): it owns the clock, the
// wind and the sun, and publishes immutable EnvironmentForcingSnapshot / LightingTransportSnapshot on
// its cadence. The sun's atmospheric attenuation is a versioned factor the clouds apply once.
import * as THREE from 'three/webgpu';
import { physicsContext, physicsInstant, environmentForcingSnapshot, lightingTransportSnapshot } from 'webgpu-volumetric-clouds';

const DEG = Math.PI / 180;
/** Relative optical depth of the air per channel (r, g, b): blue is scattered most (a declared toy model, not an atmosphere). */
const SPECTRAL = [0.55, 1, 1.75];

export class EnvironmentCoordinator {
  /**
   * @param {object} o
   * @param {import('three/webgpu').DirectionalLight} o.sun the app's sun (direction; colour × intensity = irradiance above the air)
   * @param {{ speed: number, direction: number }} o.wind m/s, degrees from +x toward +z
   */
  constructor({ sun, wind, cadenceS = 0.25, gust = 0.3, atmosphereOpticalDepth = 0.25 }) {
    this.context = physicsContext({ contextId: 'lesson-11', version: 1, clockId: 'sim', up: 'y' });
    Object.assign(this, { sun, wind, cadenceS, gust, atmosphereOpticalDepth, time: 0, nextStep: 0, revisions: { forcing: 0, lighting: 0, factor: 0 } });
    this._lightKey = null; this._lighting = null;
  }

  /** The air velocity at time t: the panel's wind with a slow gust (±gust, period 90 s). */
  airVelocity(t) {
    const s = this.wind.speed * (1 + this.gust * Math.sin((2 * Math.PI * t) / 90)), a = this.wind.direction * DEG;
    return [s * Math.cos(a), 0, s * Math.sin(a)];
  }

  /** Advance the clock; on the cadence, publish new snapshots. @returns {null | { instant, forcing, lighting }} */
  tick(dt) {
    this.time += Math.max(0, dt);                 // the clock never runs backwards (a frame's first dt can be < 0)
    if (this.time < this.nextStep) return null;
    this.nextStep = this.time + this.cadenceS;
    const instant = physicsInstant('sim', this.time);
    const forcing = environmentForcingSnapshot({ context: this.context, snapshotId: 'lesson-11/wind', revision: ++this.revisions.forcing, sampleInstant: instant,
      airVelocity: this.airVelocity(this.time), altitudeRange: [0, 12000], cadenceS: this.cadenceS });
    return { instant, forcing, lighting: this.lighting(instant) };
  }

  /** A new lighting revision only when the sun or the air changed; otherwise the latest snapshot, re-sampled now. */
  lighting(instant) {
    const s = this.sun; s.updateMatrixWorld(); s.target.updateMatrixWorld();
    const d = s.getWorldPosition(new THREE.Vector3()).sub(s.target.getWorldPosition(new THREE.Vector3())).normalize();
    const E = s.color.toArray().map((c) => c * s.intensity);
    const key = JSON.stringify([d.toArray().map((x) => x.toFixed(5)), E, this.atmosphereOpticalDepth]);
    if (key !== this._lightKey) { this._lightKey = key; this.revisions.lighting++; this.revisions.factor++; }
    // Beer–Lambert through the air mass m = 1/μ (plane-parallel, μ clamped near the horizon).
    const m = 1 / Math.max(d.y, 0.05), T = SPECTRAL.map((k) => Math.exp(-this.atmosphereOpticalDepth * k * m));
    return lightingTransportSnapshot({ context: this.context, snapshotId: 'lesson-11/sun', revision: this.revisions.lighting, sampleInstant: instant,
      directionToSun: d.toArray(), solarIrradiance: E, factors: [{ factorId: 'atmosphere.transmittance', version: this.revisions.factor, transmittance: T }] });
  }
}
