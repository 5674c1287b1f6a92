// Void-and-cluster blue noise: determinism, rank permutation, blue spectrum (vs. seeded white noise), and the
// golden-ratio temporal sequence keeping each frame blue.
import { describe, it, expect } from 'vitest';
import fc from 'fast-check';
import {
  voidAndCluster, blueNoiseFrame, BLUE_NOISE_RECIPE, radialPowerSpectrum, lowFrequencyEnergyFraction,
  blueNoiseSpectrumReport, whiteNoiseField, mulberry32, WHITE_NOISE_SEEDS, GOLDEN_RATIO_CONJUGATE,
} from '../examples/webgpu-weather-volume-clouds/noise/blueNoise.js';

const SIZE = BLUE_NOISE_RECIPE.size;
const CUTOFF = SIZE / 8;

const t0 = performance.now();
const base = voidAndCluster(SIZE, { seed: BLUE_NOISE_RECIPE.seed, sigma: BLUE_NOISE_RECIPE.sigma });
const genMs = performance.now() - t0;

const whiteLow = WHITE_NOISE_SEEDS
  .map((s) => lowFrequencyEnergyFraction(whiteNoiseField(SIZE, s), SIZE, CUTOFF))
  .reduce((a, b) => a + b, 0) / WHITE_NOISE_SEEDS.length;

describe('recipe', () => {
  it('is the documented one', () => {
    expect(BLUE_NOISE_RECIPE).toEqual({
      algorithm: 'void-and-cluster', size: 64, sigma: 1.5, seed: 1, temporal: 'golden-ratio R1 offset per frame',
    });
    expect(GOLDEN_RATIO_CONJUGATE).toBeCloseTo((Math.sqrt(5) - 1) / 2, 15);
  });
  it(`generates 64² in < 1.5 s (took ${genMs.toFixed(0)} ms)`, () => {
    expect(genMs).toBeLessThan(1500);
  });
});

describe('determinism', () => {
  it('mulberry32 is reproducible and in [0, 1)', () => {
    const a = mulberry32(42), b = mulberry32(42);
    for (let i = 0; i < 1000; i++) { const x = a(); expect(x).toBe(b()); expect(x >= 0 && x < 1).toBe(true); }
  });
  it('same seed → identical arrays', () => {
    const again = voidAndCluster(SIZE, { seed: 1, sigma: 1.5 });
    expect(again).toEqual(base);
    expect(voidAndCluster(SIZE)).toEqual(base); // defaults are the recipe
  });
  it('different seed → different arrays', () => {
    const other = voidAndCluster(SIZE, { seed: 2 });
    let differ = 0;
    for (let i = 0; i < other.length; i++) if (other[i] !== base[i]) differ++;
    expect(differ).toBeGreaterThan(other.length / 2);
  });
});

describe('ranks', () => {
  function expectPermutation(values, n) {
    const N = n * n;
    expect(values).toBeInstanceOf(Float32Array);
    expect(values.length).toBe(N);
    const sorted = Array.from(values).sort((a, b) => a - b);
    for (let i = 0; i < N; i++) expect(sorted[i]).toBe(Math.fround((i + 0.5) / N));
  }
  it('64²: every rank used exactly once', () => expectPermutation(base, SIZE));
  it('any size / seed / sigma: every rank used exactly once', () => {
    fc.assert(fc.property(
      fc.integer({ min: 2, max: 12 }), fc.integer({ min: -1000, max: 1000 }), fc.double({ min: 0.5, max: 3, noNaN: true }),
      (n, seed, sigma) => { expectPermutation(voidAndCluster(n, { seed, sigma }), n); },
    ), { numRuns: 60 });
  });
  it('rejects bad arguments', () => {
    expect(() => voidAndCluster(1)).toThrow(RangeError);
    expect(() => voidAndCluster(8, { sigma: 0 })).toThrow(RangeError);
    expect(() => voidAndCluster(8, { seed: 1.5 })).toThrow(RangeError);
  });
});

describe('spectrum tools', () => {
  it('a pure cosine puts all its energy in its radial bin', () => {
    const n = 16, f = new Float64Array(n * n);
    for (let y = 0; y < n; y++) for (let x = 0; x < n; x++) f[y * n + x] = Math.cos((2 * Math.PI * 3 * x) / n);
    const s = radialPowerSpectrum(f, n);
    expect(s.length).toBe(n / 2 + 1);
    for (let b = 0; b < s.length; b++) if (b !== 3) expect(s[b]).toBeLessThan(1e-12);
    expect(s[3]).toBeGreaterThan(1);
    expect(lowFrequencyEnergyFraction(f, n, 3)).toBeLessThan(1e-12);
    expect(lowFrequencyEnergyFraction(f, n, 3.5)).toBeCloseTo(1, 12);
  });
  it('constant field has no energy (mean removed)', () => {
    const f = new Float32Array(64).fill(0.7);
    expect(Array.from(radialPowerSpectrum(f, 8)).every((p) => p < 1e-20)).toBe(true);
    expect(lowFrequencyEnergyFraction(f, 8, 2)).toBe(0);
  });
  it('white noise low fraction ≈ disc area π·c²/n²', () => {
    expect(whiteLow).toBeGreaterThan(0.5 * (Math.PI * CUTOFF * CUTOFF) / (SIZE * SIZE));
    expect(whiteLow).toBeLessThan(1.5 * (Math.PI * CUTOFF * CUTOFF) / (SIZE * SIZE));
  });
});

describe('blue spectrum', () => {
  const blueLow = lowFrequencyEnergyFraction(base, SIZE, CUTOFF);
  console.log(`[blue-noise] 64² void-and-cluster: low-frequency (<${CUTOFF} cycles) energy fraction ` +
    `blue=${blueLow.toExponential(3)} white(mean of ${WHITE_NOISE_SEEDS.length} seeds)=${whiteLow.toExponential(3)} ` +
    `ratio=${(blueLow / whiteLow).toExponential(3)}; generation ${genMs.toFixed(0)} ms`);
  it(`64² low-frequency fraction blue=${blueLow.toExponential(2)} < 0.25 × white=${whiteLow.toExponential(2)}`, () => {
    expect(blueLow).toBeLessThan(0.25 * whiteLow);
  });
  it('radial spectrum rises from low to high frequency', () => {
    const s = radialPowerSpectrum(base, SIZE);
    const mean = (a, b) => { let t = 0; for (let i = a; i < b; i++) t += s[i]; return t / (b - a); };
    expect(mean(1, 8)).toBeLessThan(0.01 * mean(24, 33));
  });
  it('blueNoiseSpectrumReport reproduces these numbers', () => {
    const r = blueNoiseSpectrumReport(SIZE);
    expect(r.cutoff).toBe(CUTOFF);
    expect(r.blueLowFraction).toBe(blueLow);
    expect(r.whiteLowFraction).toBe(whiteLow);
    expect(r.ratio).toBe(blueLow / whiteLow);
    expect(r.ratio).toBeLessThan(0.25);
  });
});

describe('temporal (golden-ratio R1)', () => {
  it('frames stay in [0, 1) for any base and frame index', () => {
    fc.assert(fc.property(
      fc.array(fc.float({ min: 0, max: Math.fround(1 - 2 ** -24), noNaN: true }), { minLength: 1, maxLength: 64 }),
      fc.integer({ min: -1_000_000, max: 1_000_000 }),
      (arr, k) => {
        const out = blueNoiseFrame(Float32Array.from(arr), k);
        expect(out.length).toBe(arr.length);
        for (const v of out) expect(v >= 0 && v < 1).toBe(true);
      },
    ), { numRuns: 300 });
    for (const k of [0, 1, 5, 1023, 1e6]) for (const v of blueNoiseFrame(base, k)) expect(v >= 0 && v < 1).toBe(true);
  });
  it('frame 0 is the base texture', () => {
    expect(blueNoiseFrame(base, 0)).toEqual(base);
  });
  it('each texel: frames 0..15 are well spread (max circular gap < 2/16)', () => {
    const frames = Array.from({ length: 16 }, (_, k) => blueNoiseFrame(base, k));
    let worst = 0;
    for (let i = 0; i < base.length; i++) {
      const s = frames.map((f) => f[i]).sort((a, b) => a - b);
      let gap = 1 - s[15] + s[0];
      for (let k = 1; k < 16; k++) gap = Math.max(gap, s[k] - s[k - 1]);
      worst = Math.max(worst, gap);
    }
    expect(worst).toBeLessThan(2 / 16);
  });
  it('frame 5 is still spatially blue (< 0.25 × white)', () => {
    const f5 = lowFrequencyEnergyFraction(blueNoiseFrame(base, 5), SIZE, CUTOFF);
    console.log(`[blue-noise] frame 5 low-frequency fraction ${f5.toExponential(3)} (white ${whiteLow.toExponential(3)}, ratio ${(f5 / whiteLow).toFixed(4)})`);
    expect(f5).toBeLessThan(0.25 * whiteLow);
  });
  it('every frame 0..15 stays blue', () => {
    for (let k = 0; k < 16; k++) {
      expect(lowFrequencyEnergyFraction(blueNoiseFrame(base, k), SIZE, CUTOFF)).toBeLessThan(0.25 * whiteLow);
    }
  });
});
