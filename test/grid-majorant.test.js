// Issue 11 §1: an imported grid with ρ > 1 gets its majorant from the data. Property: for any grid
// and any two points less than one voxel apart, the trilinear density at the second is at most the
// majorant of the first's voxel (what adaptive steps rely on), and a too-small radius breaks it.
import { describe, it, expect } from 'vitest';
import fc from 'fast-check';
import { gridMajorant, dataMaximum } from '../examples/webgpu-weather-volume-clouds/medium/gridMajorant.js';
import { densitySampler } from '../validation/reference/integrator.js';

const N = 6, dims = [N, N, N], density = { kind: 'grid', dims, boundsMin: [0, 0, 0], boundsMax: [N, N, N] };
const voxel = (p) => p.map((v) => Math.min(N - 1, Math.max(0, Math.floor(v))));
const at = (m, [i, j, k]) => m[i + N * (j + N * k)];

const grid = fc.array(fc.double({ min: 0, max: 100, noNaN: true }), { minLength: N ** 3, maxLength: N ** 3 }).map((a) => Float32Array.from(a));
const point = fc.tuple(fc.double({ min: 0, max: N - 1e-9, noNaN: true }), fc.double({ min: 0, max: N - 1e-9, noNaN: true }), fc.double({ min: 0, max: N - 1e-9, noNaN: true }));
const offset = fc.tuple(fc.double({ min: -1, max: 1, noNaN: true }), fc.double({ min: -1, max: 1, noNaN: true }), fc.double({ min: -1, max: 1, noNaN: true }));

describe('grid majorant from the data', () => {
  it('bounds the trilinear density over a one-voxel step, for ρ up to 100', () => {
    fc.assert(fc.property(grid, point, offset, (data, p, o) => {
      const maj = gridMajorant(data, dims), rho = densitySampler(density, data);
      const q = p.map((v, k) => Math.min(N, Math.max(0, v + o[k])));
      return rho(q) <= at(maj, voxel(p)) * (1 + 1e-6) + 1e-9;
    }), { numRuns: 500, seed: 20261215 });
  });

  it('a radius of 1 is not enough (the property fails for some grid)', () => {
    const data = new Float32Array(N ** 3); data[3 + N * (3 + N * 3)] = 50;   // one dense voxel
    const maj = gridMajorant(data, dims, 1), rho = densitySampler(density, data);
    // From voxel (1,3,3), one voxel along +x reaches x = 2.9, whose trilinear support includes voxel 3.
    expect(rho([2.9, 3.5, 3.5])).toBeGreaterThan(at(maj, [1, 3, 3]));
    expect(at(gridMajorant(data, dims, 2), [1, 3, 3])).toBe(50);
  });

  it('the global majorant is the data maximum, not 1', () => {
    expect(dataMaximum(Float32Array.of(0.5, 37, 2))).toBe(37);
    expect(dataMaximum(new Float32Array(4))).toBe(0);
  });
});
