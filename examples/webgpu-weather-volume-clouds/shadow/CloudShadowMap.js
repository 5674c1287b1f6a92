// The cloud shadow product (lesson 06): its own compute kernel marches each sun-space column of each
// cascade and stores cumulative cloud optical depth (r32float Storage3DTexture per cascade, linear,
// clamp, no mips). It never reuses the beauty march. Cadence (config shadow.update): "all" refreshes
// every cascade each frame; "roundRobin" refreshes cascade (frame mod count), amortizing the cost.
import { Storage3DTexture, RedFormat, FloatType, LinearFilter, ClampToEdgeWrapping, Vector3 } from 'three/webgpu';
import { Fn, instanceIndex, textureStore, texture3D, uvec3, vec3, vec4, float, int, uint, uniform, Loop, If, Return, exp, max, min, select, abs } from 'three/tsl';
import { shadowLayout } from './shadowLayout.js';

export class CloudShadowMap {
  /**
   * @param {object} config normalized config (weather density in a slab shell)
   * @param {(p: import('three/tsl').Node) => import('three/tsl').Node} density TSL density sampler
   */
  constructor(config, density) {
    this.config = config;
    this.layout = shadowLayout(config);
    const { res, slices } = this.layout;
    this.sun = uniform(new Vector3().fromArray(config.sun.directionToSun));
    this.cascades = this.layout.cascades.map((c, index) => {
      const texture = new Storage3DTexture(res, res, slices);
      Object.assign(texture, { format: RedFormat, type: FloatType, minFilter: LinearFilter, magFilter: LinearFilter,
        wrapS: ClampToEdgeWrapping, wrapT: ClampToEdgeWrapping, wrapR: ClampToEdgeWrapping, generateMipmaps: false, mipmapsAutoUpdate: false,
        name: `cloudShadowCascade${index}` });
      return { ...c, texture, kernel: null };
    });
    for (const [i, c] of this.cascades.entries()) c.kernel = this._buildKernel(i, density);
    this.updates = 0;
    this.frame = 0;
  }

  /** Refresh cascades per the configured cadence; returns the indices refreshed. */
  update(renderer) {
    const n = this.cascades.length;
    const which = this.config.shadow.update === 'roundRobin' && this.updates > 0 ? [this.frame % n] : [...Array(n).keys()];
    for (const i of which) renderer.compute(this.cascades[i].kernel);
    this.updates++; this.frame++;
    return which;
  }

  /** Density fetches one cascade refresh costs (Derived): res² × (slices − 1) × substeps. */
  get fetchesPerCascade() { return this.layout.res ** 2 * (this.layout.slices - 1) * this.layout.substeps; }

  _buildKernel(index, density) {
    const L = this.layout, { res, slices, substeps } = L, ax = ['x', 'y', 'z'];
    const up = ax[L.axes.up], h0 = ax[L.axes.h[0]], h1 = ax[L.axes.h[1]];
    const { centre, halfWidth } = L.cascades[index], tex = this.cascades[index].texture;
    const betaT = this.config.medium.betaS[0] + this.config.medium.betaA[0];
    const sliceLength = (L.top - L.bottom) / (slices - 1) / L.sunUp;   // metres along the sun ray per slice
    return Fn(() => {
      If(instanceIndex.greaterThanEqual(uint(res * res)), () => { Return(); });
      const a = instanceIndex.mod(res), b = instanceIndex.div(res);
      const top = {};
      top[h0] = float(centre[0] - halfWidth).add(float(a).add(0.5).mul((2 * halfWidth) / res));
      top[h1] = float(centre[1] - halfWidth).add(float(b).add(0.5).mul((2 * halfWidth) / res));
      top[up] = float(L.top);
      const origin = vec3(top.x, top.y, top.z).toVar();
      const tau = float(0).toVar();
      textureStore(tex, uvec3(a, b, uint(0)), vec4(0, 0, 0, 1)).toWriteOnly();
      Loop({ start: int(1), end: int(slices), type: 'int' }, ({ i: k }) => {
        Loop({ start: int(0), end: int(substeps), type: 'int', name: 'm' }, ({ m }) => {
          const t = float(k).sub(1).add(float(m).add(0.5).div(substeps)).mul(sliceLength);
          tau.addAssign(float(density(origin.sub(this.sun.mul(t)))).mul(sliceLength / substeps * betaT));
        });
        textureStore(tex, uvec3(a, b, uint(k)), vec4(tau, 0, 0, 1)).toWriteOnly();
      });
    })().compute(res * res, [64]);
  }

  /**
   * TSL: cloud optical depth from world point p to the sun, read from the finest cascade that holds
   * its column (−1 when no cascade does: the caller marches instead).
   */
  opticalDepthNode(p) {
    const L = this.layout, ax = ['x', 'y', 'z'], up = ax[L.axes.up], h0 = ax[L.axes.h[0]], h1 = ax[L.axes.h[1]];
    const s = this.sun;
    const along = float(L.top).sub(p[up]).div(L.sunUp);
    const x0 = p[h0].add(s[h0].mul(along)), x1 = p[h1].add(s[h1].mul(along));
    const w = float(L.top).sub(p[up]).div(L.top - L.bottom).clamp(0, 1);
    const zTex = w.mul(L.slices - 1).add(0.5).div(L.slices);
    let tau = float(-1);
    // Coarsest first, so finer cascades that also hold the point take precedence. Pure expressions
    // (select, no control flow), so receivers' materials can use it outside a compute Fn.
    for (let i = this.cascades.length - 1; i >= 0; i--) {
      const c = this.cascades[i], margin = (2 * c.halfWidth) / L.res;    // one texel inside the edge
      const u = x0.sub(c.centre[0] - c.halfWidth).div(2 * c.halfWidth), v = x1.sub(c.centre[1] - c.halfWidth).div(2 * c.halfWidth);
      const inside = abs(x0.sub(c.centre[0])).lessThan(c.halfWidth - margin).and(abs(x1.sub(c.centre[1])).lessThan(c.halfWidth - margin));
      tau = select(inside, texture3D(c.texture, vec3(u, v, zTex)).level(0).r, tau);
    }
    return tau;
  }

  /** TSL: cloud-shadow transmittance at a scene receiver (1 outside every cascade: unknown, unshadowed). */
  transmittanceNode(p) {
    const tau = this.opticalDepthNode(p);
    return select(tau.lessThan(0), float(1), exp(tau.negate()));
  }

  dispose() { for (const c of this.cascades) c.texture.dispose(); }
}
