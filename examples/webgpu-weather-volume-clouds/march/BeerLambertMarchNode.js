// Lesson 01 — the Beer–Lambert march: a TSL compute kernel that marches every pixel's ray through
// (medium bounds) ∩ [near plane, opaque scene depth, far plane] and writes linear HDR radiance and
// transmittance into an explicitly formatted rgba16float StorageTexture, plus a per-pixel count
// of density-field evaluations (r32float) so cost is measured by a hardware-independent counter.
//
// Integration (energy-conserving, exact for piecewise-constant σt and source over a step):
//   L += T · (j/σt) · (1 − e^{−σt Δs})     (→ j Δs as σt → 0)
//   T *= e^{−σt Δs}
// with σs = ρ βs, σt = ρ (βs + βa) in m⁻¹, j = σs p(cosθ) E T_sun for a collimated sun of
// irradiance E (W m⁻² normal to the beam) and T_sun marched toward the sun to the bounds' exit.
// Single scattering only: no multiple-scattering, powder or ambient terms (reference mode).
import {
  TempNode, NodeUpdateType, StorageTexture, Data3DTexture, Vector3, RedFormat, RGBAFormat, FloatType,
  HalfFloatType, LinearFilter, NearestFilter, ClampToEdgeWrapping,
} from 'three/webgpu';
import {
  Fn, uniform, instanceIndex, textureStore, texture3D, textureLoad, texture, screenUV, vec3, vec4, float, int,
  uvec2, ivec2, Loop, If, Return, exp, max, min, normalize, dot, select,
} from 'three/tsl';
import { cameraBasis } from '../camera-model.js';
import { phaseLobes } from '../medium/phase.js';
import { phaseDualLobeNode } from '../medium/phaseNode.js';
import { rayBoxNode } from './rayBoxNode.js';

/**
 * Density volume as a GPU texture: r32float, linear filter (needs 'float32-filterable'),
 * clamp-to-edge (= edge value over the outer half voxel), no mipmaps.
 * @param {Float32Array} data x fastest, then y, then z
 * @param {[number, number, number]} dims
 */
export function createDensityTexture(data, dims) {
  const tex = new Data3DTexture(data, dims[0], dims[1], dims[2]);
  tex.format = RedFormat; tex.type = FloatType;
  tex.minFilter = LinearFilter; tex.magFilter = LinearFilter;
  tex.wrapS = tex.wrapT = tex.wrapR = ClampToEdgeWrapping;
  tex.generateMipmaps = false; tex.unpackAlignment = 1;
  tex.needsUpdate = true;
  return tex;
}

/** (1 − e^{−x})/x, by series below 1e-3 where float32 1 − e^{−x} loses its digits. */
const oneMinusExpOverX = (x) =>
  select(x.lessThan(1e-3), float(1).sub(x.mul(0.5)).add(x.mul(x).div(6)), float(1).sub(exp(x.negate())).div(x));

export class BeerLambertMarchNode extends TempNode {
  static get type() { return 'BeerLambertMarchNode'; }

  /**
   * @param {object} options
   * @param {number} options.width  target width in pixels
   * @param {number} options.height target height in pixels
   * @param {'grid'|'box'} options.densityKind
   * @param {import('three/webgpu').Texture} [options.densityTexture] for kind 'grid' (see createDensityTexture)
   * @param {import('three/webgpu').DepthTexture} [options.sceneDepth] opaque host depth (perspective, WebGPU 0..1), same size
   */
  constructor({ width, height, densityKind, densityTexture = null, sceneDepth = null }) {
    super('vec4');
    this.updateBeforeType = NodeUpdateType.FRAME;
    this.width = width; this.height = height;
    this.densityKind = densityKind; this.densityTexture = densityTexture; this.sceneDepth = sceneDepth;

    /** rgb = linear radiance (W m⁻² sr⁻¹ for E in W m⁻²), a = transmittance. */
    this.radianceTarget = new StorageTexture(width, height);
    Object.assign(this.radianceTarget, { format: RGBAFormat, type: HalfFloatType, minFilter: NearestFilter,
      magFilter: NearestFilter, generateMipmaps: false, mipmapsAutoUpdate: false, name: 'cloudRadiance' });
    /** r = density-field evaluations for this pixel (all sub-pixel rays, light steps included). */
    this.counterTarget = new StorageTexture(width, height);
    Object.assign(this.counterTarget, { format: RedFormat, type: FloatType, minFilter: NearestFilter,
      magFilter: NearestFilter, generateMipmaps: false, mipmapsAutoUpdate: false, name: 'cloudCounters' });

    this.uniforms = {
      origin: uniform(new Vector3()), forward: uniform(new Vector3()), right: uniform(new Vector3()), up: uniform(new Vector3()),
      tanHalfX: uniform(1), tanHalfY: uniform(1), near: uniform(0.1), far: uniform(1e6),
      boundsMin: uniform(new Vector3()), boundsMax: uniform(new Vector3(1, 1, 1)), boxValue: uniform(1),
      directionToSun: uniform(new Vector3(0, 0, 1)), irradiance: uniform(new Vector3(1, 1, 1)),
      betaS: uniform(new Vector3()), betaT: uniform(0),
      g1: uniform(0), g2: uniform(0), w1: uniform(1), w2: uniform(0),
      primarySteps: uniform(128, 'int'), lightSteps: uniform(32, 'int'), subpixel: uniform(4, 'int'),
    };
    this.marchKernel = this._buildKernel();
    this.dispatches = 0;
  }

  /**
   * Copy a normalized config (see config.js) into the uniforms. Extinction is grey (validated).
   * @param {object} config normalized render config
   */
  setConfig(config) {
    const u = this.uniforms, cam = config.camera, m = config.medium;
    const b = cameraBasis(cam);
    u.origin.value.fromArray(b.origin); u.forward.value.fromArray(b.forward);
    u.right.value.fromArray(b.right); u.up.value.fromArray(b.up);
    u.tanHalfX.value = b.tanHalfX; u.tanHalfY.value = b.tanHalfY;
    u.near.value = cam.near; u.far.value = cam.far;
    u.boundsMin.value.fromArray(m.density.boundsMin); u.boundsMax.value.fromArray(m.density.boundsMax);
    u.boxValue.value = m.density.kind === 'box' ? m.density.value : 0;
    u.directionToSun.value.fromArray(config.sun.directionToSun); u.irradiance.value.fromArray(config.sun.irradiance);
    u.betaS.value.fromArray(m.betaS); u.betaT.value = m.betaS[0] + m.betaA[0];
    const lobes = phaseLobes(m.phase);
    u.g1.value = lobes.g1; u.g2.value = lobes.g2; u.w1.value = lobes.w1; u.w2.value = lobes.w2;
    u.primarySteps.value = config.march.primarySteps; u.lightSteps.value = config.march.lightSteps;
    u.subpixel.value = config.march.subpixel;
    return this;
  }

  _buildKernel() {
    const W = this.width, H = this.height, u = this.uniforms;
    const density = this.densityKind === 'grid'
      ? (p) => texture3D(this.densityTexture, p.sub(u.boundsMin).div(u.boundsMax.sub(u.boundsMin))).level(0).r
      : () => u.boxValue;
    const sceneDepth = this.sceneDepth;

    return Fn(() => {
      // The dispatch is rounded up to whole workgroups; surplus invocations must not store.
      If(instanceIndex.greaterThanEqual(W * H), () => { Return(); });
      const x = instanceIndex.mod(W), y = instanceIndex.div(W);
      // Opaque host depth → distance along the ray (metres); depth 1 means nothing was drawn.
      let viewDepth = u.far;
      if (sceneDepth) {
        const d = textureLoad(sceneDepth, ivec2(int(x), int(y))).x;
        const z = u.near.mul(u.far).div(u.far.sub(d.mul(u.far.sub(u.near))));   // −viewZ for WebGPU [0,1] depth
        viewDepth = select(d.greaterThanEqual(1), u.far, min(z, u.far));
      }
      const L = vec3(0).toVar(), Tsum = float(0).toVar(), fetches = float(0).toVar();
      const n = u.subpixel, nf = float(n);
      Loop({ start: int(0), end: n.mul(n), type: 'int' }, ({ i: k }) => {
        const sx = float(k.mod(n)).add(0.5).div(nf), sy = float(k.div(n)).add(0.5).div(nf);
        const ndcX = float(x).add(sx).mul(2 / W).sub(1), ndcY = float(1).sub(float(y).add(sy).mul(2 / H));
        const dir = normalize(u.forward.add(u.right.mul(ndcX.mul(u.tanHalfX))).add(u.up.mul(ndcY.mul(u.tanHalfY)))).toVar();
        const cosF = dot(dir, u.forward);
        const hit = rayBoxNode(u.origin, dir, u.boundsMin, u.boundsMax);
        const t0 = max(hit.x, u.near.div(cosF)).toVar();
        const t1 = min(hit.y, viewDepth.div(cosF)).toVar();
        const T = float(1).toVar();
        If(t1.greaterThan(t0), () => {
          const ds = t1.sub(t0).div(float(u.primarySteps));
          const phase = phaseDualLobeNode(dot(dir, u.directionToSun), u.g1, u.g2, u.w1, u.w2);
          const sourceScale = u.betaS.mul(u.irradiance).mul(phase);            // βs p E per unit ρ
          Loop({ start: int(0), end: u.primarySteps, type: 'int' }, ({ i }) => {
            const p = u.origin.add(dir.mul(t0.add(float(i).add(0.5).mul(ds)))).toVar();
            const rho = float(density(p)).toVar();
            fetches.addAssign(1);
            If(rho.greaterThan(0), () => {
              // Sun transmittance: midpoint march to where the sun ray leaves the bounds.
              const exitSun = max(rayBoxNode(p, u.directionToSun, u.boundsMin, u.boundsMax).y, 0);
              const dl = exitSun.div(float(u.lightSteps));
              const tauSun = float(0).toVar();
              Loop({ start: int(0), end: u.lightSteps, type: 'int' }, ({ i: j }) => {
                const q = p.add(u.directionToSun.mul(float(j).add(0.5).mul(dl)));
                tauSun.addAssign(float(density(q)));
              });
              fetches.addAssign(float(u.lightSteps));
              const Tsun = exp(tauSun.mul(dl).mul(u.betaT).negate());
              const sigmaT = rho.mul(u.betaT);
              const weight = T.mul(ds).mul(oneMinusExpOverX(sigmaT.mul(ds)));   // T (1 − e^{−σtΔs})/σt
              L.addAssign(sourceScale.mul(rho.mul(Tsun).mul(weight)));
              T.mulAssign(exp(sigmaT.mul(ds).negate()));
            });
          });
        });
        Tsum.addAssign(T);
      });
      const inv = float(1).div(float(n.mul(n)));
      const coord = uvec2(x, y);
      textureStore(this.radianceTarget, coord, vec4(L.mul(inv), Tsum.mul(inv))).toWriteOnly();
      textureStore(this.counterTarget, coord, vec4(fetches, 0, 0, 1)).toWriteOnly();
    })().compute(W * H, [64]);
  }

  updateBefore({ renderer }) {
    renderer.compute(this.marchKernel);
    this.dispatches++;
  }

  /** The composited lookup: premultiplied cloud radiance and transmittance at this screen position. */
  setup() {
    return texture(this.radianceTarget, screenUV);
  }

  dispose() {
    this.radianceTarget.dispose(); this.counterTarget.dispose();
    super.dispose();
  }
}

/** Factory in the style of three's display nodes. */
export const beerLambertMarch = (options) => new BeerLambertMarchNode(options);
