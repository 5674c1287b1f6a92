// temporal.driftPixels: the count decay for a layer drifting relative to the air (temporal/resolveKernel.js,
// `evolved`). Its default and bounds, the uniform the resolve kernel reads, and the docs' numbers held to
// the bench that measured them (validation/evidence/reprojection-ablations.json, npm run bench:reprojection).
import { describe, it, expect } from 'vitest';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { Vector3 } from 'three/webgpu';
import { CloudHistory } from '../examples/webgpu-weather-volume-clouds/temporal/CloudHistory.js';
import { validateCloudParams } from '../examples/webgpu-weather-volume-clouds/config/index.js';
import { TEMPORAL_DEFAULTS } from '../examples/webgpu-weather-volume-clouds/config/presets.js';
import { DRIFT_CASE, WIND_ONLY_CASE } from '../validation/gates/lesson-08.js';

const ROOT = join(import.meta.dirname, '..');
const read = (p) => readFileSync(join(ROOT, p), 'utf8');
const stubState = () => ({ params: { medium: { density: { kind: 'procedural' } } },
  uniforms: { forward: { value: new Vector3(0, 0, -1) }, directionToSun: { value: new Vector3(0, 1, 0) }, irradiance: { value: new Vector3(1, 1, 1) }, time: { value: 0 }, coverageScale: { value: 1 } } });

describe('temporal.driftPixels', () => {
  it('defaults to 0.25 px on every tier and reaches the resolve kernel\'s uniform', () => {
    for (const q of ['ultra', 'high', 'default', 'reduced']) expect(validateCloudParams({ quality: q }).normalized.temporal.driftPixels).toBe(0.25);
    const h = new CloudHistory(validateCloudParams({ quality: 'default', temporal: { driftPixels: 0.6 } }).normalized.temporal, stubState());
    expect(h.uniforms.driftPixels.value).toBe(0.6);
    h.setParams({ ...h.params, driftPixels: 2 });
    expect(h.uniforms.driftPixels.value).toBe(2);
    // The history refuses what the schema refuses, since the kernel divides by it.
    for (const bad of [undefined, NaN, 0, 1e-9]) expect(() => h.setParams({ ...h.params, driftPixels: bad })).toThrow(/temporal\.driftPixels/);
    h.dispose();
  });
  it('slides each layer\'s noise against its outline by (v_weather − v_noise)·Δt, the noise that slides farther', () => {
    const layer = (motion) => ({ base: 750, top: 1650, motion: { weather: [0, 0], shape: [0, 0, 0], detail: [0, 0, 0], turbulence: [0, 0, 0], ...motion } });
    const slideOf = (layers, layerMotion = true) => {
      const st = stubState(); st.params = { medium: { density: { kind: 'weather', shell: { kind: 'slab', up: 'y' }, layers } } };
      const h = new CloudHistory({ ...validateCloudParams({ quality: 'default' }).normalized.temporal, layerMotion }, st);
      h._setLayerShifts(0.5);
      const out = h.uniforms.layerSlide.slice(0, 2).map((v) => v.value.toArray().map((x) => x + 0));   // + 0: −0 → 0
      h.dispose(); return out;
    };
    // Y-up slab: the weather's two components lie on x and z. Noise riding the air: the whole drift slides.
    expect(slideOf([layer({ weather: [40, 0] })])[0]).toEqual([20, 0, 0]);
    // Detail drifting with the weather leaves the shape's slide, which is the longer one.
    expect(slideOf([layer({ weather: [40, 0], detail: [40, 0, 0], shape: [0, 0, 10] })])[0]).toEqual([20, 0, -5]);
    // Both noises riding with the weather: the cloud translates whole, nothing slides; a layer that is not there slides nothing.
    expect(slideOf([layer({ weather: [8, -6], shape: [8, 0, -6], detail: [8, 0, -6] })])).toEqual([[0, 0, 0], [0, 0, 0]]);
    // temporal.layerMotion false (the wrong variant): no drift, no slide.
    expect(slideOf([layer({ weather: [40, 0] })], false)[0]).toEqual([0, 0, 0]);
  });
  it('refuses a length that is not a number > 0, naming the field', () => {
    for (const bad of [0, -1, 1e-9, 2e6, 'a', null]) {
      const r = validateCloudParams({ temporal: { driftPixels: bad } });
      expect(r.ok).toBe(false);
      expect(r.errors.map((e) => e.path)).toContain('temporal.driftPixels');
    }
  });
  it('the docs quote the drift rows bench:reprojection wrote', () => {
    const bench = JSON.parse(read('validation/evidence/reprojection-ablations.json'));
    const row = (v) => bench.rows.find((r) => r.case === DRIFT_CASE && r.variant.startsWith(v));
    const pct = (r) => (100 * r.relRmseLWithoutReferenceNoise).toFixed(1);
    const shipped = row('sparse ¼'), kept = row('ablation: count kept as the detail slides'), half = row('ablation: driftPixels 0.5'), eighth = row('ablation: driftPixels 0.125');
    expect(TEMPORAL_DEFAULTS.driftPixels).toBe(0.25);
    expect(kept.relRmseLWithoutReferenceNoise / shipped.relRmseLWithoutReferenceNoise).toBeGreaterThan(1);
    const config = read('references/render-config.md');
    expect(config).toContain(`${pct(kept)} % with the count kept (1e6, the earlier default), ${pct(half)} / ${pct(shipped)} / ${pct(eighth)} % with 0.5 / 0.25 / 0.125 px`);
    // Lesson 08's bullet, row by row.
    const lesson = read('lessons/08-temporal-reprojection/README.md').replace(/\s+/g, ' ');
    const wind = (v) => (100 * bench.rows.find((r) => r.case === WIND_ONLY_CASE && r.variant.startsWith(v)).relRmseLWithoutReferenceNoise).toFixed(2);
    for (const t of [`${pct(shipped)} % against ${pct(kept)} % kept`, `riding the wind alone reads ${wind('sparse ¼')} %`, `τ = 0.5 s reads ${pct(row('ablation: count kept, τ 0.5 s'))} % and τ = 8 s ${pct(row('ablation: count kept, τ 8 s'))} %`,
      `\`driftPixels\` 0.5 / 0.125 read ${pct(half)} / ${pct(eighth)} %`, `the wind alone τ = 8 s reads ${wind('ablation: τ 8 s')} %`, `now reads ${pct(row('clip on every pixel'))} %`]) expect(lesson).toContain(t);
    expect(read('examples/webgpu-weather-volume-clouds/config/presets.js')).toContain(`drift case ${pct(kept)} → ${pct(shipped)} %; 0.5 px ${pct(half)}, 0.125 px ${pct(eighth)}`);
  });
});
