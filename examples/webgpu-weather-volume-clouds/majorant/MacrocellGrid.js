// Conservative majorant grid (lesson 05), built on the GPU by a TSL compute pass that mirrors
// macrocellLayout.js#cellMajorant term by term with the layer terms the density itself uses
// (medium/layerTerms.js). One r32float Storage3DTexture (nearest, no mips): texel (i, j, l) bounds ρ
// over that cell for every time in a window [t0, t1]. Cadence: rebuilt when `time` leaves the window,
// or the weather map, coverage scale or layers change; never otherwise. The march reads it through
// `lookup()`: the cell's majorant and the distance to the cell's exit (a DDA step).
import { Fn, instanceIndex, textureStore, textureLoad, texture3D, uvec3, ivec2, vec3, vec4, float, int, uint, floor, max, Loop, If, Return, uniform } from 'three/tsl';
import { Vector2 } from 'three/webgpu';
import { macrocellLayout, weatherShiftRange, majorantWindow } from './macrocellLayout.js';
import { profileMajorant, coverageAt, scaledCoverage, massCeiling } from '../medium/layerTerms.js';
import { rayBoxNode } from '../march/rayBox.js';
import { axisNames } from './axes.js';
import { createResource, describeTexture } from '../resources.js';

export class MacrocellGrid {
  /**
   * @param {object} density normalized weather density (slab shell)
   * @param {object} march normalized march (its `macrocells` settings)
   * @param {import('three/webgpu').Texture} weatherMap the weather-map texture the march samples
   * @param {import('../state/CloudState.js').CloudState} state the shared physical state (time, coverage scale, camera)
   */
  constructor(density, march, weatherMap, state) {
    this.layout = macrocellLayout(density, march);
    this.texture = createResource('macrocellGrid', this.layout.cells);
    this.density = density; this.weatherMap = weatherMap; this.state = state;
    /** Window length (s): the fastest weather travels `march.macrocells.windowTexels` texels in it. */
    this.windowTexels = march.macrocells.windowTexels ?? 2;
    this.windowLength = majorantWindow(density, this.windowTexels);
    // Per layer, the window's weather shift range in texels (u and v): [min, max].
    this.shift = density.layers.map(() => ({ lo: uniform(new Vector2()), hi: uniform(new Vector2()) }));
    this.kernel = this._buildKernel();
    this.window = null; this.key = null; this.builds = 0;
  }

  /** New wind (advection, per-layer motion) for the same structure: a new window, rebuilt next update. */
  setDensity(density) {
    this.density = density;
    this.windowLength = majorantWindow(density, this.windowTexels);
    this.key = null;
  }

  /** Rebuild when time leaves the window or the weather, coverage scale or map data changed. */
  update(renderer) {
    const t = this.state.uniforms.time.value, scale = this.state.uniforms.coverageScale.value;
    const key = `${this.weatherMap.version}#${scale}`;
    if (key === this.key && this.window && t >= this.window[0] && t <= this.window[1]) return false;
    this.window = [t, t + this.windowLength];
    /** The time span the grid bounds (a still sky: the build time alone). */
    this.bounded = Number.isFinite(this.windowLength) ? [...this.window] : [t, t];
    const [nx, ny] = this.layout.texels, win = this.bounded;
    this.density.layers.forEach((L, k) => {
      const [su, sv] = weatherShiftRange(this.density, L, win);
      this.shift[k].lo.value.set(su[0] * nx, sv[0] * ny); this.shift[k].hi.value.set(su[1] * nx, sv[1] * ny);
    });
    renderer.compute(this.kernel);
    this.key = key; this.builds++;
    return true;
  }

  _buildKernel() {
    const d = this.density, lay = this.layout, [cx, cy, cz] = lay.cells, [nx, ny] = lay.texels;
    const wrap = (v, n) => v.mod(n).add(n).mod(n), scale = this.state.uniforms.coverageScale;
    return Fn(() => {
      If(instanceIndex.greaterThanEqual(uint(cx * cy * cz)), () => { Return(); });
      const i = instanceIndex.mod(cx), j = instanceIndex.div(cx).mod(cy), l = instanceIndex.div(cx * cy);
      const a0 = float(lay.altitude[0]).add(float(l).mul(lay.sliceHeight)), a1 = a0.add(lay.sliceHeight);
      const majorant = float(0).toVar();
      d.layers.forEach((L, k) => {
        If(a1.greaterThanEqual(L.base).and(a0.lessThanEqual(L.top)), () => {
          const hn0 = a0.sub(L.base).div(L.top - L.base).clamp(0, 1), hn1 = a1.sub(L.base).div(L.top - L.base).clamp(0, 1);
          // #region lesson-05-majorant-build
          // Texels whose bilinear support touches the cell at any shift of the window, dilated by one.
          const range = (cell, cells, n, lo, hi) => [
            int(floor(float(cell).mul(n / cells).sub(hi).sub(0.5))).sub(1), int(floor(float(cell).add(1).mul(n / cells).sub(lo).sub(0.5))).add(2)];
          const [tx0, tx1] = range(i, cx, nx, this.shift[k].lo.x, this.shift[k].hi.x);
          const [ty0, ty1] = range(j, cy, ny, this.shift[k].lo.y, this.shift[k].hi.y);
          const w = float(0).toVar();
          Loop({ start: ty0, end: ty1.add(1), type: 'int', name: 'ty' }, ({ ty }) => {
            Loop({ start: tx0, end: tx1.add(1), type: 'int', name: 'tx' }, ({ tx }) => {
              w.assign(max(w, textureLoad(this.weatherMap, ivec2(wrap(tx, nx), wrap(ty, ny)))[L.channel]));
            });
          });
          const c = coverageAt(L, scaledCoverage(L, w, scale), hn1);
          majorant.assign(max(majorant, c.mul(profileMajorant(L, hn0, hn1)).mul(massCeiling(L))));
          // #endregion
        });
      });
      textureStore(this.texture, uvec3(i, j, l), vec4(majorant, 0, 0, 1)).toWriteOnly();
    })().compute(cx * cy * cz, [64]);
  }

  /**
   * TSL: the majorant of the cell holding camera-relative x, and the distance along `dir` to the
   * cell's exit. Cells are world boxes, periodic in the weather tile, altitude slices vertically.
   */
  lookup(x, dir) {
    const lay = this.layout, [cx, cy, cz] = lay.cells, [ex, ey] = lay.extent, ax = axisNames(this.density.shell);
    const g = this.state.geometry, phase = this.state.tilePhase;
    const fi = floor(x[ax.h[0]].div(ex).add(phase.x).mul(cx)), fj = floor(x[ax.h[1]].div(ey).add(phase.y).mul(cy));
    const alt = g.cameraAltitude.add(x[ax.up]);
    const fl = floor(alt.sub(lay.altitude[0]).div(lay.sliceHeight)).clamp(0, cz - 1);
    const i = fi.sub(floor(fi.div(cx)).mul(cx)), j = fj.sub(floor(fj.div(cy)).mul(cy));
    const majorant = texture3D(this.texture, vec3(i.add(0.5).div(cx), j.add(0.5).div(cy), fl.add(0.5).div(cz))).level(0).r;
    const lo = {}, hi = {};
    lo[ax.h[0]] = fi.div(cx).sub(phase.x).mul(ex); hi[ax.h[0]] = fi.add(1).div(cx).sub(phase.x).mul(ex);
    lo[ax.h[1]] = fj.div(cy).sub(phase.y).mul(ey); hi[ax.h[1]] = fj.add(1).div(cy).sub(phase.y).mul(ey);
    lo[ax.up] = fl.mul(lay.sliceHeight).add(lay.altitude[0]).sub(g.cameraAltitude); hi[ax.up] = lo[ax.up].add(lay.sliceHeight);
    const exit = max(rayBoxNode(x, dir, vec3(lo.x, lo.y, lo.z), vec3(hi.x, hi.y, hi.z)).y, 0);
    return { majorant, exit };
  }

  resources() { return [describeTexture(this.texture, 'MacrocellGrid')]; }
  dispose() { this.texture.dispose(); this.kernel.dispose(); }
}
