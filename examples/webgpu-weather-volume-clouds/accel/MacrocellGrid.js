// Conservative max-density macrocells (lesson 05), built on the GPU by a TSL compute pass that mirrors
// macrocellLayout.js#cellBound term by term. One r32float Storage3DTexture (nearest, no mips):
// texel (i, j, l) holds an upper bound of ρ over that cell. The grid is rebuilt when anything it
// depends on changes — layers, weather map, advection or time — and never otherwise (cadence: on change).
import { Storage3DTexture, RedFormat, FloatType, NearestFilter, ClampToEdgeWrapping } from 'three/webgpu';
import { Fn, instanceIndex, textureStore, textureLoad, uvec3, ivec2, vec4, float, int, uint, floor, max, min, pow, select, smoothstep, Loop, If, Return, uniform } from 'three/tsl';
import { macrocellLayout, weatherOffset } from './macrocellLayout.js';
import { canonicalJSON } from '../config.js';

export class MacrocellGrid {
  /**
   * @param {object} density normalized weather density (slab shell)
   * @param {object} march normalized march (its `macrocells` settings)
   * @param {import('three/webgpu').Texture} weatherMap the weather-map texture the march samples
   */
  constructor(density, march, weatherMap) {
    this.layout = macrocellLayout(density, march);
    const [cx, cy, cz] = this.layout.cells;
    this.texture = new Storage3DTexture(cx, cy, cz);
    Object.assign(this.texture, { format: RedFormat, type: FloatType, minFilter: NearestFilter, magFilter: NearestFilter,
      wrapS: ClampToEdgeWrapping, wrapT: ClampToEdgeWrapping, wrapR: ClampToEdgeWrapping, generateMipmaps: false, mipmapsAutoUpdate: false, name: 'macrocells' });
    this.weatherMap = weatherMap;
    this.density = density;
    this.time = uniform(density.time);
    this.kernel = this._buildKernel();
    this.key = null;
    this.builds = 0;
  }

  /** Rebuild if the density (layers, weather, advection, time) changed since the last build. */
  update(renderer, density = this.density) {
    const key = canonicalJSON({ ...density, bands: density.bands }) + `#map-v${this.weatherMap.version}`;   // data edits bump version
    if (key === this.key) return false;
    this.density = density; this.time.value = density.time;
    renderer.compute(this.kernel);
    this.key = key; this.builds++;
    return true;
  }

  _buildKernel() {
    const d = this.density, lay = this.layout, [cx, cy, cz] = lay.cells, [nx, ny] = lay.texels;
    const wrap = (v, n) => v.mod(n).add(n).mod(n);
    return Fn(() => {
      If(instanceIndex.greaterThanEqual(uint(cx * cy * cz)), () => { Return(); });
      const i = instanceIndex.mod(cx), j = instanceIndex.div(cx).mod(cy), l = instanceIndex.div(cx * cy);
      const a0 = float(lay.altitude[0]).add(float(l).mul(lay.sliceHeight)), a1 = a0.add(lay.sliceHeight);
      const bound = float(0).toVar();
      for (const L of d.layers) {
        // The same time-dependent offset as weatherOffset(), evaluated with the time uniform.
        const per = weatherOffset({ ...d, time: 1 }, L);
        If(a1.greaterThanEqual(L.base).and(a0.lessThanEqual(L.top)), () => {
          const hn0 = a0.sub(L.base).div(L.top - L.base).clamp(0, 1), hn1 = a1.sub(L.base).div(L.top - L.base).clamp(0, 1);
          const P = min(smoothstep(0, Math.max(L.profile.rampUp, 1e-4), hn1), float(1).sub(smoothstep(1 - Math.max(L.profile.rampDown, 1e-4), 1, hn0)));
          const range = (cell, cellSize, origin, perSecond, extent, n) => {
            const x0 = float(origin).add(float(cell).mul(cellSize)), x1 = x0.add(cellSize);
            const off = this.time.mul(perSecond);
            const u0 = x0.sub(origin).sub(off).div(extent), u1 = x1.sub(origin).sub(off).div(extent);
            return [int(floor(u0.mul(n).sub(0.5))).sub(1), int(floor(u1.mul(n).sub(0.5))).add(2)];
          };
          const [tx0, tx1] = range(i, lay.cellSize[0], lay.origin[0], per[0], lay.extent[0], nx);
          const [ty0, ty1] = range(j, lay.cellSize[1], lay.origin[1], per[1], lay.extent[1], ny);
          const w = float(0).toVar();
          Loop({ start: ty0, end: ty1.add(1), type: 'int', name: 'ty' }, ({ ty }) => {
            Loop({ start: tx0, end: tx1.add(1), type: 'int', name: 'tx' }, ({ tx }) => {
              w.assign(max(w, textureLoad(this.weatherMap, ivec2(wrap(tx, nx), wrap(ty, ny)))[L.channel]));
            });
          });
          const cw = w.mul(L.coverage);
          const c = select(cw.greaterThan(0), pow(cw, float(1).sub(hn1.mul(0.7 * L.anvilBias))), float(0));
          bound.assign(max(bound, c.mul(P).mul(L.densityScale * (1 + L.precipitation))));
        });
      }
      textureStore(this.texture, uvec3(i, j, l), vec4(bound, 0, 0, 1)).toWriteOnly();
    })().compute(cx * cy * cz, [64]);
  }

  dispose() { this.texture.dispose(); }
}
