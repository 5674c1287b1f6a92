import { describe, it, expect } from 'vitest';
import { RESAMPLE_FILTERS, resampleResponse, maxResampleGain, dispersionTable } from '../validation/resample-response.js';

describe('history resample response (bench:transport)', () => {
  it("Catmull–Rom's small-shift speed is the central difference's sin ω / ω (closed form)", () => {
    for (const omega of [Math.PI / 4, Math.PI / 2, (3 * Math.PI) / 4]) {
      expect(resampleResponse(RESAMPLE_FILTERS.catmullRom, 1e-4, omega).speed).toBeCloseTo(Math.sin(omega) / omega, 3);
    }
  });
  it("Keys' six-point cubic's small-shift speed is the fourth-order difference's (8 sin ω − sin 2ω) / 6ω (closed form)", () => {
    for (const omega of [Math.PI / 4, Math.PI / 2, (3 * Math.PI) / 4]) {
      expect(resampleResponse(RESAMPLE_FILTERS.keys6, 1e-4, omega).speed).toBeCloseTo((8 * Math.sin(omega) - Math.sin(2 * omega)) / (6 * omega), 3);
    }
  });
  it('every filter interpolates (f → 0 keeps the samples); the cubics carry smooth content at its speed, the normalized Lanczos-3 does not', () => {
    for (const wf of Object.values(RESAMPLE_FILTERS)) { const at0 = wf(0); for (const [k, w] of at0) expect(w).toBeCloseTo(k === 0 ? 1 : 0, 12); }
    for (const f of [0.01, 0.3]) for (const name of ['catmullRom', 'keys6']) expect(resampleResponse(RESAMPLE_FILTERS[name], f, 0.01).speed).toBeCloseTo(1, 4);
    // Σ k·w'_k at t = 0 is 2·sinc(1/3) − 4·½·sinc(2/3) = 0.827: a slow uniform drift is carried at 83 % of its speed.
    expect(resampleResponse(RESAMPLE_FILTERS.lanczos3, 1e-4, 0.01).speed).toBeCloseTo(2 * (3 * Math.sin(Math.PI / 3) / Math.PI) - 2 * (1.5 * Math.sin(2 * Math.PI / 3) / Math.PI), 3);
  });
  it('a half-pixel resample is exact in phase for symmetric filters; the cubics never gain, Lanczos-3 does', () => {
    for (const wf of Object.values(RESAMPLE_FILTERS)) expect(resampleResponse(wf, 0.5, Math.PI / 2).speed).toBeCloseTo(1, 9);
    for (const f of [0.01, 0.1, 0.25, 0.5]) for (const name of ['catmullRom', 'keys6']) expect(maxResampleGain(RESAMPLE_FILTERS[name], f)).toBeLessThanOrEqual(1 + 1e-12);
    expect(maxResampleGain(RESAMPLE_FILTERS.lanczos3, 0.5)).toBeGreaterThan(1.02);
  });
  it("the bench's table holds the five filters at four fractions", () => {
    const t = dispersionTable();
    expect(Object.keys(t)).toEqual(['catmullRom', 'lanczos3', 'keys6', 'cardinal6', 'cardinal8']);
    expect(t.catmullRom.map((r) => r.f)).toEqual([0.01, 0.1, 0.25, 0.5]);
    expect(t.catmullRom[0].halfPi.speed).toBe(0.643);
  });
});
