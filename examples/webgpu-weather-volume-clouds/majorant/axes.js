// One axis convention for every module (GPU kernels, CPU mirrors, reference): a slab shell is Z-up
// unless `up: 'y'` (three's default); a planet sphere uses Z-up tangent axes for its weather map.
// Indices: up axis and the two horizontal axes (h[0] → weather-map u, h[1] → weather-map v).

/** @returns {{ up: number, h: [number, number] }} */
export const shellAxes = (shell) => (shell.kind === 'slab' && shell.up === 'y' ? { up: 1, h: [0, 2] } : { up: 2, h: [0, 1] });

/** The same axes as TSL swizzle names ('x' | 'y' | 'z'). */
export function axisNames(shell) {
  const a = shellAxes(shell), n = ['x', 'y', 'z'];
  return { up: n[a.up], h: [n[a.h[0]], n[a.h[1]]] };
}
