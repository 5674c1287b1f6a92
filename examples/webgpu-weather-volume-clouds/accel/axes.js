/** Up axis index and the two horizontal axis indices of a shell (Z-up by default, or Y-up slabs). */
export const shellAxes = (shell) => (shell.kind === 'slab' && shell.up === 'y' ? { up: 1, h: [0, 2] } : { up: 2, h: [0, 1] });
