// The values of an app's data arrays — a grid's densities, a weather map's coverages — checked as the
// render CLI checks the same data read from a file (validation/fixtures.js): a NaN or a negative
// density would reach the march as a NaN image or, on a temporal route, as pixels silently reset to
// clear sky. Each array is scanned once (16 M voxels take tens of milliseconds, and setParams
// validates on every call); an array edited in place is neither scanned nor uploaded again (clouds()
// keeps its texture): pass a new array.
const scanned = new WeakMap();

/**
 * Index of the first value of `array` that fails `ok`, or −1; remembered per array and `kind`.
 * @param {Float32Array} array @param {string} kind what the values are (the cache key) @param {(v: number) => boolean} ok
 */
export function firstBadValue(array, kind, ok) {
  let seen = scanned.get(array);
  if (!seen) scanned.set(array, (seen = new Map()));
  if (!seen.has(kind)) {
    let bad = -1;
    for (let i = 0; i < array.length; i++) if (!ok(array[i])) { bad = i; break; }
    seen.set(kind, bad);
  }
  return seen.get(kind);
}

export const isDensity = (v) => Number.isFinite(v) && v >= 0;
export const isCoverage = (v) => v >= 0 && v <= 1;
