// One axis convention for every module (GPU kernels, CPU mirrors, reference): a shell is Z-up unless
// `up: 'y'` (three's default). A slab measures altitude along that axis; a planet sphere projects its
// weather map along it. Indices: up axis and the two horizontal axes (h[0] → map u, h[1] → map v).

/** @returns {{ up: number, h: [number, number] }} */
export const shellAxes = (shell) => (shell.up === 'y' ? { up: 1, h: [0, 2] } : { up: 2, h: [0, 1] });

/** The same axes as TSL swizzle names ('x' | 'y' | 'z'). */
export function axisNames(shell) {
  const a = shellAxes(shell), n = ['x', 'y', 'z'];
  return { up: n[a.up], h: [n[a.h[0]], n[a.h[1]]] };
}
