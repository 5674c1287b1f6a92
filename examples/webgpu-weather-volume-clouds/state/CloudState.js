// The one physical state every cloud kernel reads: camera, sun, clock, medium coefficients, phase
// lobes and march numbers, as TSL uniforms. The march, the shadow product and the macrocell
// (majorant) kernels all take their uniforms from here, so there is one `time`, one sun, one βt.
//
// Camera-relative maths: every kernel works in a frame whose origin is the camera. Positions far
// from the world origin (a planet surface 6.37e6 m out, a weather clock at t = 1e6 s) never reach
// float32: `update()` computes in float64 on the CPU the camera's position inside each periodic
// texture (weather map, shape/detail/turbulence volumes), the camera's altitude and the sphere
// quantities, and hands the kernels only small numbers.
import { Vector2, Vector3 } from 'three/webgpu';
import { uniform } from 'three/tsl';
import { phaseLobes } from '../medium/phase.js';
import { phaseMeanCosine, groundRadiance } from '../medium/skyLight.js';
import { shellAxes } from '../majorant/axes.js';
import { subpixelOffset, subpixelPeriod } from '../temporal/jitter.js';

export const GOLDEN = 0.6180339887498949;
/** Second Kronecker step (1/g², g the plastic number: Roberts' R2): with GOLDEN rationally independent, so (frameOffset, lightOffset) fill the unit square over frames. */
export const PLASTIC2 = 0.5698402909980532;
const fract = (v) => v - Math.floor(v);

/** The global majorant of a weather density: no sample exceeds densityScale·(1 + precipitation) (shape ≤ 1, erosion only lowers ρ). */
export const weatherGlobalMajorant = (density) => Math.max(...density.layers.map((l) => l.densityScale * (1 + l.precipitation)));

export class CloudState {
  /** @param {object} params normalized cloud params (config/index.js#validateCloudParams) */
  constructor(params) {
    const density = params.medium.density;
    this.params = params;
    /** Uniforms shared by every kernel. Public ones (time, coverageScale) are also exposed on the node. */
    this.uniforms = {
      // Camera, in the camera-relative frame (origin = eye): basis, ray scale/offset from the projection.
      forward: uniform(new Vector3(0, 0, -1)), right: uniform(new Vector3(1, 0, 0)), up: uniform(new Vector3(0, 1, 0)),
      rayScale: uniform(new Vector2(1, 1)), rayOffset: uniform(new Vector2(0, 0)),
      near: uniform(0.1), maxDistance: uniform(1e5), cameraFar: uniform(1e5),
      size: uniform(new Vector2(1, 1)), depthSize: uniform(new Vector2(1, 1)),
      cameraPosition: uniform(new Vector3()),          // float32 copy, only to turn world receivers into camera-relative
      // Sun: unit direction towards it and collimated irradiance E (W m⁻² normal to the beam).
      directionToSun: uniform(new Vector3(0, 0, 1)), irradiance: uniform(new Vector3(1, 1, 1)),
      // Medium at ρ = 1 (m⁻¹) and the phase lobes (w1·HG(g1) + w2·HG(g2), or Cornette–Shanks g in g1).
      betaS: uniform(new Vector3()), betaT: uniform(0), betaSMax: uniform(0), boxValue: uniform(1),
      g1: uniform(0), g2: uniform(0), w1: uniform(1), w2: uniform(0),
      // March numbers that change no structure.
      primarySteps: uniform(128, 'int'), lightSteps: uniform(32, 'int'), subpixel: uniform(1, 'int'),
      radianceBudget: uniform(1e-4), emptyDensity: uniform(1e-3), maxStepStretch: uniform(4),
      maxStepOpticalDepth: uniform(0.1), maxSubsteps: uniform(32, 'int'),
      frameOffset: uniform(0), lightOffset: uniform(0.5), pixelOffset: uniform(new Vector2(0.5, 0.5)),   // one ray per pixel goes through pixelOffset (temporal.pixelJitter)
      // Clock (s) and the coverage multiplier of every layer.
      time: uniform(0), coverageScale: uniform(1),
      // Sky light (medium/skyLight.js): radiances (W m⁻² sr⁻¹), k, γ·ḡ, whether any light comes, the largest radiance.
      skyRadiance: uniform(new Vector3()), groundRadiance: uniform(new Vector3()), skyDiffusion: uniform(1), skyG: uniform(0), skyOn: uniform(0), skyMax: uniform(0),
    };
    this.cameraWorld = [0, 0, 0];
    /**
     * Air displacement not carried by `advection·time` (m, world): 0 standalone; bound to the
     * environment boundary, D(t) − v·t of the committed generation (boundary/scheduler.js), so the
     * textures sit where ∫v dt put them while `advection` holds the latched velocity.
     */
    this.displacementOffset = [0, 0, 0];
    this.setStructure(params);
    // The clock and coverage start from the params; after that they belong to the app (sky.time, sky.coverage).
    if (density.kind === 'weather') { this.uniforms.time.value = density.time; this.uniforms.coverageScale.value = density.coverageScale; }
  }

  /** (Re)create the structure-dependent uniforms (shell edges, per-layer phases) for new params; shared uniforms stay. */
  setStructure(params) {
    const density = params.medium.density;
    /** Shell geometry relative to the camera (see medium/shellNode.js); the uniforms outlive rebuilds (receivers hold them). */
    this.geometry ??= { cameraAltitude: uniform(0), centreToCamera: uniform(new Vector3()), k0: uniform(0),
      edgeC: [], boxMin: uniform(new Vector3()), boxMax: uniform(new Vector3()) };
    this.geometry.edgeC = [];
    this.sphereEdges = [];
    if (density.kind === 'weather' && density.shell.kind === 'sphere') {
      // One c-term per distinct band edge radius (the outermost top serves sun exits too).
      this.sphereEdges = [...new Set(density.bands.flat())].sort((a, b) => a - b);
      this.geometry.edgeC = this.sphereEdges.map(() => uniform(0));
    }
    /** Per-layer phases of the periodic textures at the camera (float64-reduced, then uploaded). */
    this.layers = density.kind === 'weather' ? density.layers.map(() => ({
      weather: uniform(new Vector2()), shape: uniform(new Vector3()), detail: uniform(new Vector3()), turbulence: uniform(new Vector3()),
    })) : [];
    /** The camera's position in the weather tile (uv, no time): where macrocell cells sit. */
    this.tilePhase ??= uniform(new Vector2());
    this.setParams(params);
    this.updatePhases();
    return this;
  }

  /** Copy the numbers of normalized params into the uniforms (their structure is the kernels'). */
  setParams(params) {
    this.params = params;
    const u = this.uniforms, m = params.medium, march = params.march;
    if (params.sun && Array.isArray(params.sun.directionToSun)) this.setSun(params.sun.directionToSun, params.sun.irradiance);
    u.betaS.value.fromArray(m.betaS); u.betaT.value = m.betaS[0] + m.betaA[0]; u.betaSMax.value = Math.max(...m.betaS);
    u.boxValue.value = m.density.kind === 'box' ? m.density.value : 0;
    if (m.phase.kind !== 'cornetteShanks') {
      const l = phaseLobes(m.phase);
      u.g1.value = l.g1; u.g2.value = l.g2; u.w1.value = l.w1; u.w2.value = l.w2;
    } else { u.g1.value = m.phase.g; u.g2.value = 0; u.w1.value = 1; u.w2.value = 0; }
    u.primarySteps.value = march.primarySteps; u.lightSteps.value = march.lightSteps; u.subpixel.value = march.subpixel;
    u.radianceBudget.value = march.radianceBudget; u.emptyDensity.value = march.emptyDensity; u.maxStepStretch.value = march.maxStepStretch;
    u.maxStepOpticalDepth.value = march.maxStepOpticalDepth; u.maxSubsteps.value = march.maxSubsteps;
    u.maxDistance.value = march.maxDistance;
    this.setRoute(params);
    const sl = params.lighting.skyLight;
    u.skyDiffusion.value = sl.diffusion; u.skyG.value = sl.anisotropy * phaseMeanCosine(m.phase);
    if (params.sky) this.setSky(params.sky);
    return this;
  }

  /**
   * The temporal route's part of the params: where this frame's one ray per pixel goes (the sub-pixel
   * cycle of temporal.pixelJitter). Alone on a route swap (CloudsNode, "auto"), which changes nothing else.
   */
  setRoute(params) {
    this.params = params;
    this.subpixelPeriod = subpixelPeriod(params.temporal);
    this.setFrameIndex(this.frameIndex ?? params.march.frameIndex ?? 0);
  }

  /** The sky: { radiance, groundAlbedo | groundRadiance } (normalized); the ground follows the sun each frame (updateSky). */
  setSky(sky) { this.sky = sky; this.updateSky(); }

  /**
   * Sky uniforms for the current sun: a ground given by albedo is lit by the unshadowed sun at the
   * camera's up (the slab axis; the radial direction on a planet; +z for boxes and grids) and the sky.
   */
  updateSky() {
    const u = this.uniforms, sky = this.sky, sl = this.params.lighting.skyLight;
    if (!sky || !sl.enabled) { u.skyOn.value = 0; u.skyMax.value = 0; return; }
    const d = this.params.medium.density, s = u.directionToSun.value, E = u.irradiance.value.toArray();
    let up = [0, 0, 1];
    if (d.kind === 'weather') {
      if (d.shell.kind === 'sphere') { const w = this.geometry.centreToCamera.value, n = w.length() || 1; up = [w.x / n, w.y / n, w.z / n]; }
      else up = d.shell.up === 'y' ? [0, 1, 0] : [0, 0, 1];
    }
    const ground = sky.groundRadiance ?? groundRadiance(sky.groundAlbedo, E, s.x * up[0] + s.y * up[1] + s.z * up[2], sky.radiance);
    u.skyRadiance.value.fromArray(sky.radiance); u.groundRadiance.value.fromArray(ground);
    u.skyMax.value = Math.max(...sky.radiance, ...ground);
    u.skyOn.value = u.skyMax.value > 0 ? 1 : 0;
  }

  /** The air displacement at the current time (m, world): offset + advection·time (the history's cloud shift is its difference). */
  airDisplacement() {
    const d = this.params.medium.density, t = this.uniforms.time.value;
    return d.kind === 'weather' ? d.advection.map((a, i) => this.displacementOffset[i] + a * t) : [0, 0, 0];
  }

  /** @param {number[]} directionToSun unit vector @param {number[]} irradiance rgb, W m⁻² */
  setSun(directionToSun, irradiance) {
    this.uniforms.directionToSun.value.fromArray(directionToSun);
    this.uniforms.irradiance.value.fromArray(irradiance);
  }

  /**
   * Blue-noise offsets of frame k: fract(k·φ⁻¹) for the primary samples and fract(k/g²) for the sun and
   * column samples (an independent sequence: one offset for both would correlate the two estimates), in
   * float64 so large frame ids stay exact; with pixel jitter, the sub-pixel ray position.
   */
  setFrameIndex(k) {
    const u = this.uniforms;
    u.frameOffset.value = fract(k * GOLDEN); u.lightOffset.value = fract(k * PLASTIC2); this.frameIndex = k;
    const [sx, sy] = this.subpixelPeriod ? subpixelOffset(k, this.subpixelPeriod) : [0.5, 0.5];
    u.pixelOffset.value.set(sx, sy);
  }

  /**
   * Follow a three camera: basis, projection (ray scale and offset, so view offsets are honoured; the
   * node passes a host TAA's jittered camera without its jitter, state/hostJitter.js), near, and the
   * camera-relative geometry and texture phases (float64).
   * @param {import('three/webgpu').PerspectiveCamera} camera world matrix and projection up to date
   */
  setCamera(camera) {
    const u = this.uniforms, e = camera.matrixWorld.elements, p = camera.projectionMatrix.elements;
    const col = (i) => new Vector3(e[4 * i], e[4 * i + 1], e[4 * i + 2]).normalize();
    u.right.value.copy(col(0)); u.up.value.copy(col(1)); u.forward.value.copy(col(2)).negate();
    // x_ndc = P00·(x/−z) − P02  ⇒  x/−z = (x_ndc + P02)/P00 (column-major: P02 is element 8).
    u.rayScale.value.set(1 / p[0], 1 / p[5]); u.rayOffset.value.set(p[8], p[9]);
    u.near.value = camera.near; u.cameraFar.value = camera.far;
    this.cameraWorld = [e[12], e[13], e[14]];
    u.cameraPosition.value.fromArray(this.cameraWorld);
    this.updatePhases();
  }

  /** Recompute every camera- and time-dependent phase in float64 (call after time or camera changes). */
  updatePhases() {
    const d = this.params.medium.density, c = this.cameraWorld, g = this.geometry, t = this.uniforms.time.value;
    if (d.kind !== 'weather') {
      g.boxMin.value.set(d.boundsMin[0] - c[0], d.boundsMin[1] - c[1], d.boundsMin[2] - c[2]);
      g.boxMax.value.set(d.boundsMax[0] - c[0], d.boundsMax[1] - c[1], d.boundsMax[2] - c[2]);
      return;
    }
    const ax = shellAxes(d.shell), A = d.advection, ext = d.weatherMap.extent, off = this.displacementOffset;
    // The offset enters as a shift of the weather origin (tile phase and weather alike, so the macrocell cells stay aligned) and of the noise phases.
    const o = [d.weatherMap.origin[0] + off[ax.h[0]], d.weatherMap.origin[1] + off[ax.h[1]]];
    if (d.shell.kind === 'sphere') {
      const { planetRadius: R, planetCenter: C } = d.shell;
      const w = [c[0] - C[0], c[1] - C[1], c[2] - C[2]], hCam = Math.hypot(...w) - R;
      g.centreToCamera.value.fromArray(w);
      g.k0.value = hCam * (2 * R + hCam);                                 // |w|² − R², without cancellation
      this.sphereEdges.forEach((a, i) => { g.edgeC[i].value = (hCam - a) * (2 * R + hCam + a); });   // |w|² − (R + a)²
      g.cameraAltitude.value = hCam;
    } else {
      g.cameraAltitude.value = c[ax.up];
    }
    this.tilePhase.value.set(fract((c[ax.h[0]] - o[0]) / ext[0]), fract((c[ax.h[1]] - o[1]) / ext[1]));
    d.layers.forEach((L, k) => {
      const ph = this.layers[k], mw = L.motion.weather;
      ph.weather.value.set(fract((c[ax.h[0]] - o[0] - (A[ax.h[0]] + mw[0]) * t) / ext[0]), fract((c[ax.h[1]] - o[1] - (A[ax.h[1]] + mw[1]) * t) / ext[1]));
      const vec = (motion, scale) => [0, 1, 2].map((i) => fract((c[i] - off[i] - (A[i] + motion[i]) * t) / scale));
      ph.shape.value.fromArray(vec(L.motion.shape, L.shapeScale));
      ph.detail.value.fromArray(vec(L.motion.detail, L.detailScale));
      ph.turbulence.value.fromArray(vec(L.motion.turbulence, L.turbulence.scale));
    });
  }
}
