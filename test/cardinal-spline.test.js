// temporal/cardinalSpline.js: the cardinal cubic spline η³ (Unser, Aldroubi & Eden 1991) and the
// truncated, moment-corrected history filters the resolve kernel evaluates as cubics in t.
import { describe, it, expect } from 'vitest';
import { bspline3, cardinalCubic, cardinalWeights, cardinalPolynomials } from '../examples/webgpu-weather-volume-clouds/temporal/cardinalSpline.js';
import { RESAMPLE_FILTERS, resampleResponse, maxResampleGain } from '../validation/resample-response.js';

describe('cardinal cubic spline', () => {
  it('interpolates (η³(0) = 1, η³(k) = 0) and reproduces constants and ramps over all taps', () => {
    expect(cardinalCubic(0)).toBeCloseTo(1, 12);
    for (const k of [1, 2, 3, -1, -4]) expect(cardinalCubic(k)).toBeCloseTo(0, 12);
    for (const x of [0.1, 0.37, 0.5, 0.9]) {
      let s0 = 0, s1 = 0;
      for (let k = -40; k <= 40; k++) { s0 += cardinalCubic(x - k); s1 += k * cardinalCubic(x - k); }
      expect(s0).toBeCloseTo(1, 10); expect(s1).toBeCloseTo(x, 10);
    }
  });
  it('its Fourier transform is β̂³(ω) / B(ω) = sinc⁴(ω/2π) · 3 / (2 + cos ω) (the B-spline over its samples)', () => {
    expect(bspline3(0)).toBeCloseTo(2 / 3, 12); expect(bspline3(1)).toBeCloseTo(1 / 6, 12);
    for (const omega of [0.5, Math.PI / 2, 2, 3]) {
      let ft = 0; const dx = 1e-3;
      for (let x = -40; x <= 40; x += dx) ft += cardinalCubic(x) * Math.cos(omega * x) * dx;   // η³ is even
      const s = Math.sin(omega / 2) / (omega / 2);
      expect(ft).toBeCloseTo((s ** 4 * 3) / (2 + Math.cos(omega)), 4);
    }
  });
  it('the truncated filters interpolate, reproduce their moments exactly, and are cubics in t (what the kernel evaluates)', () => {
    for (const [first, taps, moments] of [[-2, 6, 2], [-3, 8, 4]]) {
      const P = cardinalPolynomials(first, taps, moments, 3);
      for (const t of [0, 0.013, 0.25, 0.5, 0.77, 0.999]) {
        const w = cardinalWeights(t, first, taps, moments), xs = w.map((_, i) => first + i - t);
        for (let m = 0; m < moments; m++) expect(w.reduce((s, v, i) => s + v * xs[i] ** m, 0)).toBeCloseTo(m === 0 ? 1 : 0, 12);
        P.forEach((c, i) => expect(c.reduceRight((a, k) => a * t + k, 0)).toBeCloseTo(w[i], 10));
        if (t === 0) w.forEach((v, i) => expect(v).toBeCloseTo(first + i === 0 ? 1 : 0, 12));
      }
    }
    // A quadratic is not enough for the weights: the fit must fail, or the check in cardinalPolynomials could not.
    expect(() => cardinalPolynomials(-2, 6, 2, 2)).toThrow(/fits to/);
  });
  it('carries detail of a 4-px period at 0.99 (6 taps) and 0.96 (8 taps) of its speed under small shifts, against Keys\' 0.85; gains at most 1.0013 and 1.0002', () => {
    const speed = (name) => resampleResponse(RESAMPLE_FILTERS[name], 1e-3, Math.PI / 2).speed;
    expect(speed('cardinal6')).toBeGreaterThan(0.98); expect(speed('cardinal8')).toBeGreaterThan(0.95); expect(speed('keys6')).toBeLessThan(0.86);
    for (const name of ['cardinal6', 'cardinal8']) expect(resampleResponse(RESAMPLE_FILTERS[name], 0.2, 0.01).speed).toBeCloseTo(1, 4);
    const worst = (name) => Math.max(...[0.001, 0.01, 0.03, 0.05, 0.1, 0.25, 0.5].map((f) => maxResampleGain(RESAMPLE_FILTERS[name], f, 1000)));
    expect(worst('cardinal6')).toBeLessThan(1.0013); expect(worst('cardinal6')).toBeGreaterThan(1.001);
    expect(worst('cardinal8')).toBeLessThan(1.0002);
  });
});
