// The cloud march: a TSL compute kernel that marches every pixel's ray through its segments —
// medium bounds or the shell's occupied altitude bands — clipped to [near plane, opaque scene depth,
// far plane], and writes linear HDR radiance and transmittance into an explicitly formatted
// rgba16float StorageTexture, plus a per-pixel count of density-field evaluations (r32float), a
// hardware-independent cost measure.
//
// Lesson 01 — integration (energy-conserving, exact for σt and source constant over a step):
//   L += T · (j/σt) · (1 − e^{−σt Δs})     (→ j Δs as σt → 0),      T *= e^{−σt Δs}
// with σs = ρ βs, σt = ρ (βs + βa) in m⁻¹, j = σs p(cosθ) E T_sun for a collimated sun of
// irradiance E (W m⁻² normal to the beam), T_sun marched toward the sun to where it leaves the medium.
// Lesson 03 — weather density and shell segments (medium/weatherDensityNode.js, march/intervals.js).
// Lesson 04 — blue-noise first-sample offset, adaptive step growth through empty space, and early exit
// on a bounded remaining contribution (see march options below).
// Reference quality: single scattering, fixed steps, no approximations.
import {
  TempNode, NodeUpdateType, StorageTexture, Data3DTexture, DataTexture, Vector3, RedFormat, RGBAFormat, FloatType,
  HalfFloatType, RGFormat, LinearFilter, NearestFilter, ClampToEdgeWrapping, RepeatWrapping,
} from 'three/webgpu';
import {
  Fn, uniform, instanceIndex, textureStore, texture3D, textureLoad, texture, screenUV, vec3, vec4, float, int,
  uvec2, ivec2, Loop, If, Return, Break, exp, max, min, normalize, dot, select, fract, ceil, floor,
} from 'three/tsl';
import { cameraBasis } from '../camera-model.js';
import { phaseLobes } from '../medium/phase.js';
import { phaseDualLobeNode, phaseCornetteShanksNode } from '../medium/phaseNode.js';
import { weatherDensityNode } from '../medium/weatherDensityNode.js';
import { weatherDensityUpperBound, scatteringOctaves, powderWeight, marchedBands } from '../medium/shell.js';
import { primarySegments, sunExitNode } from './intervals.js';
import { rayBoxNode } from './rayBoxNode.js';

const GOLDEN = 0.6180339887498949;

/**
 * Density volume as a GPU texture: r32float, linear filter (needs 'float32-filterable'),
 * clamp-to-edge (= edge value over the outer half voxel), no mipmaps.
 * @param {Float32Array} data x fastest, then y, then z
 * @param {[number, number, number]} dims
 */
export function createDensityTexture(data, dims) {
  const tex = new Data3DTexture(data, dims[0], dims[1], dims[2]);
  Object.assign(tex, { format: RedFormat, type: FloatType, minFilter: LinearFilter, magFilter: LinearFilter,
    wrapS: ClampToEdgeWrapping, wrapT: ClampToEdgeWrapping, wrapR: ClampToEdgeWrapping, generateMipmaps: false, unpackAlignment: 1 });
  tex.needsUpdate = true;
  return tex;
}

/** Weather map as a GPU texture: rgba32float, one layer per channel, linear, repeat (the map tiles), no mips. */
export function createWeatherMapTexture(data, size) {
  const tex = new DataTexture(data, size[0], size[1], RGBAFormat, FloatType);
  Object.assign(tex, { minFilter: LinearFilter, magFilter: LinearFilter, wrapS: RepeatWrapping, wrapT: RepeatWrapping,
    generateMipmaps: false, flipY: false, name: 'weatherMap' });
  tex.needsUpdate = true;
  return tex;
}

/** Blue-noise ranks (size², values in (0,1)) as an r32float texture read with textureLoad (no filtering). */
export function createBlueNoiseTexture(values, size) {
  const tex = new DataTexture(values, size, size, RedFormat, FloatType);
  Object.assign(tex, { minFilter: NearestFilter, magFilter: NearestFilter, wrapS: RepeatWrapping, wrapT: RepeatWrapping,
    generateMipmaps: false, flipY: false, name: 'blueNoise' });
  tex.needsUpdate = true;
  return tex;
}

/**
 * Macrocell lookup for a world point: the cell's bound and the distance along `dir` to the cell's exit.
 * Cells are world-space boxes (periodic in the weather tile horizontally, altitude slices vertically).
 */
function macrocellLookup(layout, tex) {
  const [cx, cy, cz] = layout.cells, [cw, ch] = layout.cellSize, [ox, oy] = layout.origin;
  const names = ['x', 'y', 'z'], up = names[layout.axes.up], h0 = names[layout.axes.h[0]], h1 = names[layout.axes.h[1]];
  return {
    lookup(p, dir) {
      const fi = floor(p[h0].sub(ox).div(cw)), fj = floor(p[h1].sub(oy).div(ch));
      const fl = floor(p[up].sub(layout.altitude[0]).div(layout.sliceHeight)).clamp(0, cz - 1);
      const i = fi.sub(floor(fi.div(cx)).mul(cx)), j = fj.sub(floor(fj.div(cy)).mul(cy));
      const bound = texture3D(tex, vec3(i.add(0.5).div(cx), j.add(0.5).div(cy), fl.add(0.5).div(cz))).level(0).r;
      const lo = {}, hi = {};
      lo[h0] = fi.mul(cw).add(ox); hi[h0] = lo[h0].add(cw);
      lo[h1] = fj.mul(ch).add(oy); hi[h1] = lo[h1].add(ch);
      lo[up] = fl.mul(layout.sliceHeight).add(layout.altitude[0]); hi[up] = lo[up].add(layout.sliceHeight);
      const exit = max(rayBoxNode(p, dir, vec3(lo.x, lo.y, lo.z), vec3(hi.x, hi.y, hi.z)).y, 0);
      return { bound, exit };
    },
  };
}

/** (1 − e^{−x})/x, by series below 1e-3 where float32 1 − e^{−x} loses its digits. */
const oneMinusExpOverX = (x) =>
  select(x.lessThan(1e-3), float(1).sub(x.mul(0.5)).add(x.mul(x).div(6)), float(1).sub(exp(x.negate())).div(x));

export class CloudMarchNode extends TempNode {
  static get type() { return 'CloudMarchNode'; }

  /**
   * @param {object} options
   * @param {object} options.config normalized config (config.js); its structure (density kind, layers,
   *   shell, march switches, lighting) is compiled into the kernel, its numbers go into uniforms
   * @param {{ density?, weatherMap?, shape?, detail?, blueNoise? }} [options.textures] GPU textures the density needs
   * @param {import('three/webgpu').DepthTexture} [options.sceneDepth] opaque host depth (WebGPU 0..1), same size
   */
  constructor({ config, textures = {}, sceneDepth = null, macrocellLayout = null, debugSkipped = false, shadowMap = null }) {
    super('vec4');
    this.updateBeforeType = NodeUpdateType.FRAME;
    const { width, height } = config.camera;
    this.width = width; this.height = height; this.config = config;
    this.textures = textures; this.sceneDepth = sceneDepth;
    this.macrocellLayout = macrocellLayout; this.debugSkipped = debugSkipped;
    /** Lesson 06: when given (shadow.mode 'map'), sun transmittance beyond the first short light steps comes from it. */
    this.shadowMap = shadowMap;

    /** rgb = linear radiance (W m⁻² sr⁻¹ for E in W m⁻²), a = transmittance. */
    this.radianceTarget = new StorageTexture(width, height);
    Object.assign(this.radianceTarget, { format: RGBAFormat, type: HalfFloatType, minFilter: NearestFilter,
      magFilter: NearestFilter, generateMipmaps: false, mipmapsAutoUpdate: false, name: 'cloudRadiance' });
    /** Per pixel, summed over sub-pixel rays: r = density-field evaluations (light steps included);
     *  g = occupancy probes (adaptive-step bound lookups, macrocell lookups), counted apart;
     *  b = lattice samples skipped by macrocells where ρ > 0 (debug build only: must be 0);
     *  a = lattice samples skipped by macrocells. */
    this.counterTarget = new StorageTexture(width, height);
    Object.assign(this.counterTarget, { format: RGBAFormat, type: FloatType, minFilter: NearestFilter,
      magFilter: NearestFilter, generateMipmaps: false, mipmapsAutoUpdate: false, name: 'cloudCounters' });

    this.uniforms = {
      origin: uniform(new Vector3()), forward: uniform(new Vector3()), right: uniform(new Vector3()), up: uniform(new Vector3()),
      tanHalfX: uniform(1), tanHalfY: uniform(1), near: uniform(0.1), far: uniform(1e6), boxValue: uniform(1),
      directionToSun: uniform(new Vector3(0, 0, 1)), irradiance: uniform(new Vector3(1, 1, 1)),
      betaS: uniform(new Vector3()), betaT: uniform(0),
      g1: uniform(0), g2: uniform(0), w1: uniform(1), w2: uniform(0),
      primarySteps: uniform(128, 'int'), lightSteps: uniform(32, 'int'), subpixel: uniform(4, 'int'),
      frameIndex: uniform(0), time: uniform(0), radianceBudget: uniform(1e-4), emptyDensity: uniform(1e-3), maxStepStretch: uniform(4),
    };
    this.setConfig(config);
    this.marchKernel = this._buildKernel();
    this.dispatches = 0;
  }

  /** Copy a normalized config's numbers into the uniforms (its structure is fixed at construction). */
  setConfig(config) {
    const u = this.uniforms, cam = config.camera, m = config.medium, march = config.march;
    const b = cameraBasis(cam);
    u.origin.value.fromArray(b.origin); u.forward.value.fromArray(b.forward);
    u.right.value.fromArray(b.right); u.up.value.fromArray(b.up);
    u.tanHalfX.value = b.tanHalfX; u.tanHalfY.value = b.tanHalfY;
    u.near.value = cam.near; u.far.value = cam.far;
    u.boxValue.value = m.density.kind === 'box' ? m.density.value : 0;
    u.directionToSun.value.fromArray(config.sun.directionToSun); u.irradiance.value.fromArray(config.sun.irradiance);
    u.betaS.value.fromArray(m.betaS); u.betaT.value = m.betaS[0] + m.betaA[0];
    if (m.phase.kind !== 'cornetteShanks') {
      const lobes = phaseLobes(m.phase);
      u.g1.value = lobes.g1; u.g2.value = lobes.g2; u.w1.value = lobes.w1; u.w2.value = lobes.w2;
    } else { u.g1.value = m.phase.g; }
    u.primarySteps.value = march.primarySteps; u.lightSteps.value = march.lightSteps; u.subpixel.value = march.subpixel;
    u.frameIndex.value = march.frameIndex ?? 0;
    u.time.value = m.density.kind === 'weather' ? m.density.time : 0;
    u.radianceBudget.value = march.radianceBudget ?? 1e-4;
    u.emptyDensity.value = march.emptyDensity ?? 1e-3;
    u.maxStepStretch.value = march.maxStepStretch ?? 4;
    return this;
  }

  /** { sample(p) → ρ, occupancy(p) → a smooth upper bound of ρ used to decide step growth }. */
  _densityFns() {
    const dens = this.config.medium.density, u = this.uniforms;
    if (dens.kind === 'grid') {
      const bmin = vec3(...dens.boundsMin), size = vec3(...dens.boundsMax.map((v, i) => v - dens.boundsMin[i]));
      const sample = (p) => texture3D(this.textures.density, p.sub(bmin).div(size)).level(0).r;
      return { sample, occupancy: sample };
    }
    if (dens.kind === 'box') return { sample: () => u.boxValue, occupancy: () => u.boxValue };
    const w = weatherDensityNode(dens, this.textures, u);
    return { sample: w.sample, occupancy: w.upperBound };
  }

  _buildKernel() {
    const W = this.width, H = this.height, u = this.uniforms, config = this.config;
    const march = config.march;
    // The kernel marches the bands the skipping policy allows (all merged bands, or one spanning band).
    const dens = config.medium.density.kind === 'weather'
      ? { ...config.medium.density, bands: marchedBands(config.medium.density, march) } : config.medium.density;
    const { sample: density, occupancy } = this._densityFns();
    const sceneDepth = this.sceneDepth, shadowMap = this.shadowMap;
    const adaptive = !!march.adaptive, earlyExit = !!march.earlyExit;
    const blueNoise = march.offset === 'blueNoise' ? this.textures.blueNoise : null;
    const octaves = scatteringOctaves(config.lighting);
    const powder = powderWeight(config.lighting);
    const cornette = config.medium.phase.kind === 'cornetteShanks';
    const rhoMax = dens.kind === 'weather' ? weatherDensityUpperBound(dens) : dens.kind === 'box' ? dens.value : 1;
    const maxBetaS = Math.max(...config.medium.betaS), maxE = Math.max(...config.sun.irradiance);
    const lightCap = march.maxLightDistance ?? 20000;
    const macro = march.emptySpaceSkipping === 'macrocells' ? macrocellLookup(this.macrocellLayout, this.textures.macrocells) : null;
    const maxGrownStep = float(dens.kind === 'weather'
      ? Math.min(dens.weatherMap.extent[0] / dens.weatherMap.size[0], dens.weatherMap.extent[1] / dens.weatherMap.size[1]) : 1e30);

    return Fn(() => {
      // The dispatch is rounded up to whole workgroups; surplus invocations must not store.
      If(instanceIndex.greaterThanEqual(W * H), () => { Return(); });
      const x = instanceIndex.mod(W), y = instanceIndex.div(W);
      // Opaque host depth → view depth (metres); depth 1 means nothing was drawn.
      let viewDepth = u.far;
      if (sceneDepth) {
        const d = textureLoad(sceneDepth, ivec2(int(x), int(y))).x;
        const z = u.near.mul(u.far).div(u.far.sub(d.mul(u.far.sub(u.near))));   // −viewZ for WebGPU [0,1] depth
        viewDepth = select(d.greaterThanEqual(1), u.far, min(z, u.far));
      }
      // First-sample offset ξ: ½ (midpoints), or per-pixel blue noise advanced by the golden ratio per frame.
      const xi = blueNoise
        ? fract(textureLoad(blueNoise, ivec2(int(x.mod(blueNoise.image.width)), int(y.mod(blueNoise.image.height)))).r.add(u.frameIndex.mul(GOLDEN))).toVar()
        : float(0.5);
      const L = vec3(0).toVar(), Tsum = float(0).toVar(), fetches = float(0).toVar(), probes = float(0).toVar();
      const occupiedSkipped = float(0).toVar(), skipped = float(0).toVar();
      const n = u.subpixel, nf = float(n);
      Loop({ start: int(0), end: n.mul(n), type: 'int' }, ({ i: k }) => {
        const sx = float(k.mod(n)).add(0.5).div(nf), sy = float(k.div(n)).add(0.5).div(nf);
        const ndcX = float(x).add(sx).mul(2 / W).sub(1), ndcY = float(1).sub(float(y).add(sy).mul(2 / H));
        const dir = normalize(u.forward.add(u.right.mul(ndcX.mul(u.tanHalfX))).add(u.up.mul(ndcY.mul(u.tanHalfY)))).toVar();
        const cosF = dot(dir, u.forward);
        const segments = primarySegments(dens, u.origin, dir, u.near.div(cosF), viewDepth.div(cosF))
          .map((s) => ({ t0: s.t0.toVar(), t1: s.t1.toVar() }));
        const lens = segments.map((s) => max(s.t1.sub(s.t0), 0).toVar());
        const total = lens.reduce((a, b) => a.add(b), float(0)).toVar();
        const T = float(1).toVar();
        If(total.greaterThan(0), () => {
          const delta = total.div(float(u.primarySteps));
          const cosTheta = dot(dir, u.directionToSun);
          // Per-octave phase values (one octave = plain single scattering).
          const phases = octaves.map(([, , c]) => (cornette
            ? phaseCornetteShanksNode(cosTheta, u.g1.mul(c))
            : phaseDualLobeNode(cosTheta, u.g1.mul(c), u.g2.mul(c), u.w1, u.w2)).toVar());
          // Largest source per unit extinction on this ray: bounds what the rest of the ray can add.
          const sourceBound = phases.reduce((acc, ph, i) => acc.add(ph.mul(octaves[i][1])), float(0)).mul(maxBetaS * maxE).div(u.betaT);
          const done = float(0).toVar();
          const remaining = float(0).toVar();     // march length left after the current segment

          const step = (pos, h) => {
            const rho = float(density(pos)).toVar();
            fetches.addAssign(1);
            If(rho.greaterThan(0), () => {
              const exitSun = sunExitNode(dens, pos, u.directionToSun, lightCap).toVar();
              const tauSun = float(0).toVar();
              if (shadowMap) {
                // Short light steps near the sample (where the product is coarsest relative to the
                // detail), then the shadow product's optical depth from there to the top of the clouds.
                const near = min(float(shadowMap.config.shadow.shortDistance), max(exitSun, 0));
                const nShort = shadowMap.config.shadow.shortSteps;
                if (nShort > 0) {
                  const dlShort = near.div(nShort);
                  Loop({ start: int(0), end: int(nShort), type: 'int', name: 'js' }, ({ js }) => {
                    tauSun.addAssign(float(density(pos.add(u.directionToSun.mul(float(js).add(0.5).mul(dlShort))))).mul(dlShort).mul(u.betaT));
                  });
                  fetches.addAssign(nShort);
                }
                const rest = exitSun.sub(near);
                If(exitSun.greaterThan(0).and(rest.greaterThan(0)), () => {
                  const tauMap = shadowMap.opticalDepthNode(pos.add(u.directionToSun.mul(near)));
                  probes.addAssign(1);
                  If(tauMap.greaterThanEqual(0), () => { tauSun.addAssign(tauMap); }).Else(() => {
                    // Outside every cascade: march the rest of the light ray instead.
                    const dl = rest.div(float(u.lightSteps));
                    const acc = float(0).toVar();
                    Loop({ start: int(0), end: u.lightSteps, type: 'int', name: 'jf' }, ({ jf }) => {
                      acc.addAssign(float(density(pos.add(u.directionToSun.mul(near.add(float(jf).add(0.5).mul(dl)))))));
                    });
                    tauSun.addAssign(acc.mul(dl).mul(u.betaT));
                    fetches.addAssign(float(u.lightSteps));
                  });
                });
              }
              if (!shadowMap) If(exitSun.greaterThan(0), () => {
                const dl = exitSun.div(float(u.lightSteps));
                Loop({ start: int(0), end: u.lightSteps, type: 'int' }, ({ i: j }) => {
                  const q = pos.add(u.directionToSun.mul(float(j).add(0.5).mul(dl))).toVar();
                  if (macro) {
                    // Light samples in a cell whose bound is 0 add exactly nothing to τ☉: skip the fetch.
                    probes.addAssign(1);
                    If(macro.lookup(q, u.directionToSun).bound.greaterThan(0), () => { tauSun.addAssign(float(density(q))); fetches.addAssign(1); });
                  } else {
                    tauSun.addAssign(float(density(q)));
                  }
                });
                tauSun.mulAssign(dl.mul(u.betaT));
                if (!macro) fetches.addAssign(float(u.lightSteps));
              });
              const blocked = exitSun.lessThan(0);
              let source = float(0);
              octaves.forEach(([a, b], i) => { source = source.add(phases[i].mul(b).mul(exp(tauSun.mul(-a)))); });
              if (powder) source = source.mul(float(1).sub(exp(tauSun.mul(-2))).mul(powder).add(1 - powder));
              source = select(blocked, float(0), source);
              const sigmaT = rho.mul(u.betaT);
              const weight = T.mul(h).mul(oneMinusExpOverX(sigmaT.mul(h)));   // T (1 − e^{−σt h})/σt
              L.addAssign(u.betaS.mul(u.irradiance).mul(rho.mul(source).mul(weight)));
              T.mulAssign(exp(sigmaT.mul(h).negate()));
            });
            return rho;
          };
          // Early exit: the rest of the ray can add at most T·(1 − e^{−βt ρmax ℓrest})·sourceBound radiance
          // and remove at most T·(1 − e^{−βt ρmax ℓrest}) transmittance; stop when both are within budget.
          const exitCheck = (lRest) => {
            if (!earlyExit) return;
            const bT = T.mul(float(1).sub(exp(u.betaT.mul(rhoMax).mul(lRest).negate())));
            const lum = L.x.add(L.y).add(L.z).div(3);
            If(bT.lessThanEqual(u.radianceBudget).and(bT.mul(sourceBound).lessThanEqual(u.radianceBudget.mul(lum))), () => { done.assign(1); });
          };

          segments.forEach((s, idx) => {
            remaining.assign(lens.slice(idx + 1).reduce((a, b) => a.add(b), float(0)));
            If(lens[idx].greaterThan(0).and(done.equal(0)), () => {
              const count = max(ceil(lens[idx].div(delta).sub(1e-6)), 1);
              const h0 = lens[idx].div(count).toVar();
              if (!adaptive && !macro) {
                Loop({ start: int(0), end: int(count), type: 'int' }, ({ i }) => {
                  const t = s.t0.add(float(i).add(xi).mul(h0));
                  step(u.origin.add(dir.mul(t)), h0);
                  exitCheck(s.t1.sub(s.t0.add(float(i).add(1).mul(h0))).add(remaining));
                  If(done.equal(1), () => { Break(); });
                });
              } else if (macro) {
                // Lesson 05: the same lattice, but a sample whose macrocell bound is 0 (ρ ≡ 0 in the cell,
                // proven by construction) jumps (3D DDA step) to the first lattice sample past the cell's exit.
                const n = int(count), idx = int(0).toVar();
                Loop({ start: int(0), end: n, type: 'int' }, () => {
                  If(idx.greaterThanEqual(n), () => { Break(); });
                  const t = s.t0.add(float(idx).add(xi).mul(h0));
                  const pos = u.origin.add(dir.mul(t)).toVar();
                  const cell = macro.lookup(pos, dir);
                  probes.addAssign(1);
                  If(cell.bound.lessThanEqual(0), () => {
                    const next = max(idx.add(1), int(ceil(t.add(cell.exit).sub(s.t0).div(h0).sub(xi)))).toVar();
                    const last = min(next, n);
                    if (this.debugSkipped) {
                      Loop({ start: idx, end: last, type: 'int', name: 'q' }, ({ q }) => {
                        const r = float(density(u.origin.add(dir.mul(s.t0.add(float(q).add(xi).mul(h0))))));
                        If(r.greaterThan(0), () => { occupiedSkipped.addAssign(1); });
                      });
                    }
                    skipped.addAssign(float(last.sub(idx)));
                    idx.assign(next);
                  }).Else(() => {
                    step(pos, h0);
                    exitCheck(s.t1.sub(s.t0.add(float(idx).add(1).mul(h0))).add(remaining));
                    idx.addAssign(1);
                  });
                  If(done.equal(1), () => { Break(); });
                });
              } else {
                // Steps double (to ≤ maxStepStretch·h0) while the occupancy bound (weather coverage ×
                // profile, which shape and erosion only lower) is ≤ emptyDensity; a stretched step whose
                // sample sees a larger bound is thrown away and retaken at h0.
                const t = s.t0.toVar(), stretch = float(1).toVar();
                Loop({ start: int(0), end: int(count).mul(2).add(2), type: 'int' }, () => {
                  If(t.greaterThanEqual(s.t1.sub(h0.mul(1e-3))), () => { Break(); });
                  // A grown step never exceeds one weather-map texel, so the bilinear occupancy bound
                  // cannot step over a covered texel between two empty samples.
                  const h = min(min(h0.mul(stretch), max(h0, maxGrownStep)), s.t1.sub(t)).toVar();
                  const pos = u.origin.add(dir.mul(t.add(xi.mul(h)))).toVar();
                  const grow = float(0).toVar(), reject = float(0).toVar();
                  If(stretch.greaterThan(1), () => {
                    probes.addAssign(1);
                    If(float(occupancy(pos)).greaterThan(u.emptyDensity), () => { reject.assign(1); stretch.assign(1); }).Else(() => { grow.assign(1); });
                  });
                  If(reject.equal(0), () => {
                    const rho = step(pos, h);
                    t.addAssign(h);
                    If(grow.equal(0).and(rho.lessThanEqual(u.emptyDensity)), () => {
                      probes.addAssign(1);
                      grow.assign(select(float(occupancy(pos)).lessThanEqual(u.emptyDensity), float(1), float(0)));
                    });
                    stretch.assign(select(grow.equal(1), min(stretch.mul(2), u.maxStepStretch), float(1)));
                    exitCheck(s.t1.sub(t).add(remaining));
                    If(done.equal(1), () => { Break(); });
                  });
                });
              }
            });
          });
        });
        Tsum.addAssign(T);
      });
      const inv = float(1).div(float(n.mul(n)));
      const coord = uvec2(x, y);
      textureStore(this.radianceTarget, coord, vec4(L.mul(inv), Tsum.mul(inv))).toWriteOnly();
      textureStore(this.counterTarget, coord, vec4(fetches, probes, occupiedSkipped, skipped)).toWriteOnly();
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
export const cloudMarch = (options) => new CloudMarchNode(options);
