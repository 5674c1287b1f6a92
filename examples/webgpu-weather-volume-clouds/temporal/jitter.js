// Which pixel of each scale×scale block the march visits on frame k (lesson 08). The order is the
// Bayer (ordered-dither) matrix, so consecutive frames land far apart inside the block and every
// pixel of the block is visited exactly once every scale² frames.

// #region lesson-08-bayer
/** Bayer index matrices: entry (y, x) is the frame (mod scale²) on which pixel (x, y) of the block is marched. */
export const BAYER = Object.freeze({
  1: [[0]],
  2: [[0, 2], [3, 1]],
  4: [[0, 8, 2, 10], [12, 4, 14, 6], [3, 11, 1, 9], [15, 7, 13, 5]],
});

/**
 * The marched pixel of every block on frame k: [jx, jy] in [0, scale)².
 * @param {number} frameIndex k ≥ 0 (an integer)
 * @param {1 | 2 | 4} scale
 * @returns {[number, number]}
 */
export function latticeOffset(frameIndex, scale) {
  const B = BAYER[scale];
  if (!B) throw new RangeError(`latticeOffset: scale must be 1, 2 or 4, got ${scale}`);
  const k = ((frameIndex % (scale * scale)) + scale * scale) % (scale * scale);
  for (let y = 0; y < scale; y++) for (let x = 0; x < scale; x++) if (B[y][x] === k) return [x, y];
  throw new Error('unreachable: a Bayer matrix holds every index once');
}
// #endregion

// #region lesson-08-subpixel
/**
 * Sub-pixel ray position of frame k (pixel units, in (0, 1)²) for a route that marches each pixel
 * once every `period` frames: the centres of a 4×4 grid of sub-pixel cells, one per visit
 * (m = ⌊k / period⌋) in Bayer order, so that any one pixel's visits land far apart and every 16 of
 * them are the reference tier's 4×4 stratified rays. The history then converges to the pixel's area
 * average instead of its centre, whose aliased thin features every sub-pixel resample of a moving
 * history erodes.
 * @param {number} frameIndex k ≥ 0 @param {number} period frames between visits of one pixel (scale²; 1 for every pixel)
 * @returns {[number, number]}
 */
export function subpixelOffset(frameIndex, period) {
  const [cx, cy] = latticeOffset(Math.floor(Math.max(0, frameIndex) / period), 4);
  return [(cx + 0.5) / 4, (cy + 0.5) / 4];
}
// #endregion

/** Frames between visits of one pixel when `temporal.pixelJitter` is on, else null (rays through pixel centres). */
export function subpixelPeriod(temporal) {
  const t = temporal ?? { route: 'full' }, on = t.pixelJitter === 'stratified' || (t.pixelJitter === 'auto' && t.route === 'sparse');
  return on ? (t.route === 'sparse' ? t.scale * t.scale : 1) : null;
}

/** The block centre (the "reduced" route marches the same pixel every frame: no history to fill the rest). */
export const blockCentre = (scale) => [Math.floor(scale / 2), Math.floor(scale / 2)];

/** Size of the marched grid for a W×H image: one sample per block, ⌈W/s⌉ × ⌈H/s⌉. */
export const latticeSize = (width, height, scale) => [Math.ceil(width / scale), Math.ceil(height / scale)];
