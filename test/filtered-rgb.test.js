// validation/metrics.js filteredRgb: the filters bench:tier-motion uses to say at what scale the motion
// error sits (lesson 10, "What is left").
import { describe, it, expect } from 'vitest';
import { filteredRgb, relativeRmse } from '../validation/metrics.js';

const W = 7, H = 5;
const image = (f) => Float64Array.from({ length: 3 * W * H }, (_, i) => f(Math.floor(i / 3) % W, Math.floor(i / 3 / W), i % 3));

describe('filteredRgb', () => {
  it('keeps a constant image, and with no filter returns the image', () => {
    const c = image((x, y, ch) => 2 + ch);
    for (const o of [{ box: 1 }, { box: 2 }, { sigma: 0.5 }, { sigma: 1.3 }]) expect(relativeRmse(filteredRgb(c, W, H, o), c)).toBeLessThan(1e-14);
    const g = image((x, y, ch) => x * 3 + y + ch);
    expect(Array.from(filteredRgb(g, W, H))).toEqual(Array.from(g));
  });
  it('spreads an interior point over (2r+1)² pixels with weight 1/(2r+1)², channels apart, and a Gaussian keeps its sum', () => {
    const d = image((x, y, ch) => (x === 3 && y === 2 && ch === 1 ? 9 : 0));
    const b = filteredRgb(d, W, H, { box: 1 });
    for (let y = 0; y < H; y++) for (let x = 0; x < W; x++) {
      const inside = Math.abs(x - 3) <= 1 && Math.abs(y - 2) <= 1;
      expect(b[3 * (y * W + x) + 1]).toBeCloseTo(inside ? 1 : 0, 12);
      expect(b[3 * (y * W + x)]).toBe(0);
    }
    const g = filteredRgb(d, W, H, { sigma: 0.5 });
    expect(g.reduce((a, v) => a + v, 0)).toBeCloseTo(9, 10);
    expect(g[3 * (2 * W + 3) + 1]).toBeLessThan(9);
    expect(g[3 * (2 * W + 4) + 1]).toBeGreaterThan(0);
  });
  it('clamps at the edges (a corner point counts once per tap that falls off the image) and weighs a Gaussian by exp(−k²/2σ²)', () => {
    const d = image((x, y, ch) => (x === 0 && y === 0 && ch === 2 ? 9 : 0));
    const b = filteredRgb(d, W, H, { box: 1 });
    // Taps at x −1 and 0 both read x = 0: the corner gets 2/3 of the row weight in x and in y.
    expect(b[2]).toBeCloseTo(9 * (2 / 3) * (2 / 3), 12);
    expect(b[3 * (1 * W + 1) + 2]).toBeCloseTo(9 / 9, 12);
    expect(b[3 * (2 * W + 2) + 2]).toBe(0);
    const sigma = 0.7, r = Math.ceil(3 * sigma), w = Array.from({ length: 2 * r + 1 }, (_, i) => Math.exp(-((i - r) ** 2) / (2 * sigma * sigma)));
    const ws = w.reduce((a, v) => a + v, 0), c = image((x, y, ch) => (x === 3 && y === 2 && ch === 0 ? 1 : 0)), g = filteredRgb(c, W, H, { sigma });
    expect(g[3 * (2 * W + 3)]).toBeCloseTo((w[r] / ws) ** 2, 12);
    expect(g[3 * (2 * W + 4)]).toBeCloseTo((w[r] / ws) * (w[r + 1] / ws), 12);
  });
  it('refuses an image whose length is not 3·W·H, naming it', () => {
    expect(() => filteredRgb(new Float64Array(10), W, H, { box: 1 })).toThrow(/filteredRgb: 10 values is not 3 × 7 × 5/);
  });
});
