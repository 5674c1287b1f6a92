// The cloud shadow product (lesson 06): its own compute kernel marches each sun-space column of each
// cascade and stores cumulative cloud optical depth (r32float Storage3DTexture per cascade, linear,
// clamp, no mips). It never reuses the beauty march. Cadence (shadow.update): "roundRobin" (default)
// refreshes all cascades once, then at most one per update — the out-of-date one built longest ago
// (cascadeLag: a cascade is out of date when the clouds, the sun's footprint or the coverage moved it
// by more than shadow.refreshTexels of its texels, or the camera left its centre quarter) — and none
// while nothing moved; "all" refreshes every cascade every update. A refreshed cascade re-centres on
// the camera and takes the current sun and time; it keeps them until its next refresh, and every
// lookup uses the sun it was built with.
import { Vector2, Vector3 } from 'three/webgpu';
import { Fn, instanceIndex, textureStore, texture3D, uvec3, vec3, vec4, float, int, uint, uniform, Loop, If, Return, exp, select, abs } from 'three/tsl';
import { shadowGeometry, cascadeCentres, sunUpOf, cascadeLag, SHADOW_MIN_SUN_UP } from './shadowLayout.js';
import { altitudeNode } from '../medium/shellNode.js';
import { axisNames } from '../majorant/axes.js';
import { createResource, describeTexture } from '../resources.js';

export { SHADOW_MIN_SUN_UP } from './shadowLayout.js';

export class CloudShadowMap {
  /**
   * @param {object} params normalized params (weather density in a slab shell)
   * @param {{ sample: (x: import('three/tsl').Node) => import('three/tsl').Node }} field density of a camera-relative position
   * @param {import('../state/CloudState.js').CloudState} state the shared physical state
   * @param {import('three/webgpu').Texture | null} [weatherMap] the weather map the field reads: new data (its version) puts every cascade out of date
   */
  constructor(params, field, state, weatherMap = null) {
    this.params = params; this.state = state; this.weatherMap = weatherMap;
    this.settings = params.shadow;
    this.geometry = shadowGeometry(params);
    const { res, slices } = this.geometry;
    this.cascades = this.geometry.extents.map((halfWidth, index) => ({
      halfWidth, texture: createResource('shadowCascade', [res, res, slices], null, `cloudShadowCascade${index}`),
      centre: [0, 0], centreRel: uniform(new Vector2()), sun: uniform(new Vector3(0, 0, 1)), sunUp: uniform(1), valid: uniform(0),
      builtAt: null, builtFrame: -1, inputs: null, kernel: null,
    }));
    for (const [i, c] of this.cascades.entries()) c.kernel = this._buildKernel(i, field);
    this.layoutKey = CloudShadowMap.layoutKey(params);
    this.updates = 0; this.frame = 0;
  }

  /** What the product's textures and per-cascade uniforms depend on: equal keys can share them. */
  static layoutKey(params) {
    const d = params.medium.density;
    return JSON.stringify({ g: shadowGeometry(params), shell: d.shell });
  }

  /** New kernels for new params and density (same layout): textures and uniforms stay, so receivers keep working. */
  rebuild(params, field, weatherMap = this.weatherMap) {
    this.params = params; this.settings = params.shadow; this.weatherMap = weatherMap;
    for (const [i, c] of this.cascades.entries()) { c.kernel.dispose(); c.kernel = this._buildKernel(i, field); }
    this.refreshAll();
    return this;
  }

  /** The next update refreshes every cascade (after a change of coefficients or density). */
  refreshAll() { this.updates = 0; for (const c of this.cascades) c.inputs = null; }

  /** What a cascade is built from (float64, world metres): sun, coverage, the weather map's version, and each moving pattern's displacement. */
  _inputs(sun) {
    const st = this.state, d = this.params.medium.density, t = st.uniforms.time.value, off = st.displacementOffset, A = d.advection, h = this.geometry.axes.h;
    const drift = [], moved = (m, axes = [0, 1, 2]) => [0, 1, 2].map((i) => axes.includes(i) ? off[i] + (A[i] + m[i]) * t : 0);
    for (const L of d.layers) {
      const w = [0, 0, 0]; w[h[0]] = L.motion.weather[0]; w[h[1]] = L.motion.weather[1];
      drift.push(moved(w, h), moved(L.motion.shape), moved(L.motion.detail), moved(L.motion.turbulence));   // the weather map moves only across
    }
    return { sun, coverage: st.uniforms.coverageScale.value, map: this.weatherMap?.version ?? 0, drift };
  }

  /** Refresh cascades per the cadence (re-centred on the camera, current sun and time); returns the indices refreshed. */
  update(renderer) {
    const n = this.cascades.length, st = this.state;
    const sun = st.uniforms.directionToSun.value.toArray(), sunUp = sun[this.geometry.axes.up];
    const centres = cascadeCentres(this.geometry, st.cameraWorld, sun), inputs = this._inputs(sun);
    /** Per cascade, how far it lags the current state (in its texels; Infinity: never built or must rebuild). */
    this.lag = this.cascades.map((c, i) => c.inputs ? cascadeLag(this.geometry, c, centres[i].centre, inputs, (sunUp >= SHADOW_MIN_SUN_UP ? 1 : 0) !== c.valid.value) : Infinity);
    let which = [...Array(n).keys()];
    if (this.settings.update === 'roundRobin' && this.updates > 0) {
      const stale = which.filter((i) => this.lag[i] > this.settings.refreshTexels);
      // The one built longest ago first: round robin while every cascade is out of date.
      which = stale.sort((a, b) => this.cascades[a].builtFrame - this.cascades[b].builtFrame || a - b).slice(0, 1);
    }
    for (const i of which) {
      const c = this.cascades[i];
      c.centre = centres[i].centre; c.sun.value.fromArray(sun); c.sunUp.value = sunUpOf(this.geometry, sun);
      c.valid.value = sunUp >= SHADOW_MIN_SUN_UP ? 1 : 0; c.builtAt = st.uniforms.time.value;
      c.builtFrame = this.frame; c.inputs = inputs;
    }
    this.follow();
    const built = which.filter((i) => this.cascades[i].valid.value);
    for (const i of built) renderer.compute(this.cascades[i].kernel);
    /** Cascades refreshed by the last update (their density fetches: lastRefreshed × fetchesPerCascade). */
    this.lastRefreshed = built.length;
    this.updates++; this.frame++;
    return which;
  }

  /** Move every cascade's camera-relative centre to the current camera (float64; every frame). */
  follow() {
    const ax = this.geometry.axes, cam = this.state.cameraWorld;
    for (const c of this.cascades) c.centreRel.value.set(c.centre[0] - cam[ax.h[0]], c.centre[1] - cam[ax.h[1]]);
  }

  /** Density fetches one cascade refresh costs (Derived): res² × (slices − 1) × substeps. */
  get fetchesPerCascade() { return this.geometry.res ** 2 * (this.geometry.slices - 1) * this.geometry.substeps; }

  _buildKernel(index, field) {
    const G = this.geometry, { res, slices, substeps } = G, ax = axisNames(this.params.medium.density.shell);
    const c = this.cascades[index], hw = c.halfWidth, betaT = this.state.uniforms.betaT, alt = this.state.geometry.cameraAltitude;
    const sliceLength = float((G.top - G.bottom) / (slices - 1)).div(c.sunUp);   // metres along the sun ray per slice
    return Fn(() => {
      If(instanceIndex.greaterThanEqual(uint(res * res)), () => { Return(); });
      const a = instanceIndex.mod(res), b = instanceIndex.div(res);
      const top = {};
      top[ax.h[0]] = c.centreRel.x.sub(hw).add(float(a).add(0.5).mul((2 * hw) / res));
      top[ax.h[1]] = c.centreRel.y.sub(hw).add(float(b).add(0.5).mul((2 * hw) / res));
      top[ax.up] = float(G.top).sub(alt);
      // #region lesson-06-shadow-kernel
      const origin = vec3(top.x, top.y, top.z).toVar();
      const tau = float(0).toVar();
      textureStore(c.texture, uvec3(a, b, uint(0)), vec4(0, 0, 0, 1)).toWriteOnly();
      Loop({ start: int(1), end: int(slices), type: 'int' }, ({ i: k }) => {
        Loop({ start: int(0), end: int(substeps), type: 'int', name: 'm' }, ({ m }) => {
          const t = float(k).sub(1).add(float(m).add(0.5).div(substeps)).mul(sliceLength);
          tau.addAssign(float(field.sample(origin.sub(c.sun.mul(t)))).mul(sliceLength.div(substeps)).mul(betaT));
        });
        textureStore(c.texture, uvec3(a, b, uint(k)), vec4(tau, 0, 0, 1)).toWriteOnly();
      });
      // #endregion
    })().compute(res * res, [64]);
  }

  /**
   * TSL: cloud optical depth from camera-relative x to the sun, read from the finest cascade that
   * holds its column (−1 when no valid cascade does: the caller marches instead).
   */
  opticalDepthNode(x) {
    const G = this.geometry, ax = axisNames(this.params.medium.density.shell);
    const h = altitudeNode(this.params.medium.density.shell, this.state.geometry)(x);
    const w = float(G.top).sub(h).div(G.top - G.bottom).clamp(0, 1);
    const zTex = w.mul(G.slices - 1).add(0.5).div(G.slices);
    let tau = float(-1);
    // Coarsest first, so finer cascades that also hold the point take precedence. Pure expressions
    // (select, no control flow), so receivers' materials can use it outside a compute Fn.
    // #region lesson-06-lookup
    for (let i = this.cascades.length - 1; i >= 0; i--) {
      const c = this.cascades[i], hw = c.halfWidth, margin = (2 * hw) / G.res;    // one texel inside the edge
      const along = float(G.top).sub(h).div(c.sunUp);
      const x0 = x[ax.h[0]].add(c.sun[ax.h[0]].mul(along)), x1 = x[ax.h[1]].add(c.sun[ax.h[1]].mul(along));
      const u = x0.sub(c.centreRel.x.sub(hw)).div(2 * hw), v = x1.sub(c.centreRel.y.sub(hw)).div(2 * hw);
      const inside = abs(x0.sub(c.centreRel.x)).lessThan(hw - margin).and(abs(x1.sub(c.centreRel.y)).lessThan(hw - margin)).and(c.valid.greaterThan(0));
      tau = select(inside, texture3D(c.texture, vec3(u, v, zTex)).level(0).r, tau);
    }
    // #endregion
    return tau;
  }

  /** TSL: cloud-shadow transmittance at a world-space receiver (1 outside every cascade: unknown, unshadowed). */
  transmittanceNode(positionWorld) {
    const tau = this.opticalDepthNode(positionWorld.sub(this.state.uniforms.cameraPosition));
    return select(tau.lessThan(0), float(1), exp(tau.negate()));
  }

  resources() { return this.cascades.map((c) => describeTexture(c.texture, 'CloudShadowMap')); }
  dispose() { for (const c of this.cascades) { c.texture.dispose(); c.kernel.dispose(); } }
}
