// A majorant for an imported density grid (kind "grid"), from its data: per voxel, the largest value
// within `radius` voxels on each axis (a separable running max). A trilinear sample at a point reads
// the 2×2×2 voxel centres around it, so for a point in voxel i the support lies in i−1…i+1; a step
// of at most one voxel from there reaches i−2…i+2. With radius 2 the majorant at a sample's voxel
// bounds ρ over the whole next step (march/walkers.js caps adaptive steps at one voxel for grids),
// whatever the grid's range — ρ > 1 included. Used by adaptive steps; its maximum bounds early exit.

/**
 * @param {ArrayLike<number>} data voxel values, x fastest
 * @param {[number, number, number]} dims
 * @param {number} [radius] voxels on each side
 * @returns {Float32Array} same layout as data
 */
export function gridMajorant(data, dims, radius = 2) {
  const [nx, ny, nz] = dims, n = nx * ny * nz;
  let src = Float32Array.from(data), dst = new Float32Array(n);
  const strides = [1, nx, nx * ny], sizes = [nx, ny, nz];
  for (let axis = 0; axis < 3; axis++) {
    const s = strides[axis], len = sizes[axis];
    for (let i = 0; i < n; i++) {
      const c = Math.floor(i / s) % len;
      let m = -Infinity;
      for (let k = Math.max(0, c - radius); k <= Math.min(len - 1, c + radius); k++) { const v = src[i + (k - c) * s]; if (v > m) m = v; }
      dst[i] = m;
    }
    [src, dst] = [dst, src];
  }
  return src;
}

/** The largest value of the data (the global majorant; 0 for an empty grid). */
export function dataMaximum(data) {
  let max = 0;
  for (let i = 0; i < data.length; i++) if (data[i] > max) max = data[i];
  return max;
}
