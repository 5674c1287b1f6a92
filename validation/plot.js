// A minimal raster scatter plot for evidence images (no text: the caption names the axes and colours).
// Output: rgba floats in [0, 1] for validation/png.js.

/**
 * @param {{ points: Array<{ x: number, y: number, colour: number[], size?: number }>, xLog?: boolean,
 *   xRange: [number, number], yRange: [number, number], width?: number, height?: number, guides?: number[] }} o
 *   guides: y values drawn as dashed horizontal lines (budgets)
 */
export function scatterPlot({ points, xLog = false, xRange, yRange, width = 480, height = 300, guides = [] }) {
  const rgba = new Float32Array(width * height * 4).fill(1);
  const m = 24, fx = (x) => { const [a, b] = xLog ? xRange.map(Math.log10) : xRange; const v = xLog ? Math.log10(x) : x; return m + ((v - a) / (b - a)) * (width - 2 * m); };
  const fy = (y) => height - m - ((y - yRange[0]) / (yRange[1] - yRange[0])) * (height - 2 * m);
  const put = (x, y, c) => { x = Math.round(x); y = Math.round(y); if (x < 0 || y < 0 || x >= width || y >= height) return; const i = 4 * (y * width + x); rgba[i] = c[0]; rgba[i + 1] = c[1]; rgba[i + 2] = c[2]; };
  for (let x = m; x <= width - m; x++) put(x, height - m, [0, 0, 0]);
  for (let y = m; y <= height - m; y++) put(m, y, [0, 0, 0]);
  if (xLog) for (let d = Math.ceil(Math.log10(xRange[0])); d <= Math.log10(xRange[1]); d++) for (let k = 0; k < 6; k++) put(fx(10 ** d), height - m + k, [0, 0, 0]);
  for (const g of guides) for (let x = m; x <= width - m; x += 2) put(x, fy(g), [0.5, 0.5, 0.5]);
  for (const p of points) {
    const s = p.size ?? 3, cx = fx(p.x), cy = fy(Math.min(p.y, yRange[1]));
    for (let dy = -s; dy <= s; dy++) for (let dx = -s; dx <= s; dx++) put(cx + dx, cy + dy, p.colour);
  }
  return { rgba, width, height };
}
