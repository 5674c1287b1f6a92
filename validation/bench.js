#!/usr/bin/env node
// npm run bench — run time against error. Sweeps primary steps {8…256} × {fixed, jittered, adaptive, jitteredAtSample, jitteredEnds, midpointSource}
// on the shipped weather fixtures (below, horizon, above) and writes validation/evidence/bench.json and
// validation/evidence/bench-pareto.svg (relative RMSE vs the converged CPU reference against GPU
// timestamp ms and against density fetches per pixel). Timings are paired: for each fixture and step
// count the six variants' kernels are dispatched round-robin in one run; p50/p95 over the frames.
// On SwiftShader, ms measure relative work, not GPU time.
import { writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { openLab, REPO_ROOT } from './harness.js';
import { loadConfigFile } from './fixtures.js';
import { renderReferenceParallel } from './reference/parallel.js';
import { compareImages, meanCounter, sig } from './gates/common.js';
import { tierConfig, averageFrames } from './gates/lesson-04.js';
import { percentile } from './metrics.js';

const STEPS = [8, 16, 32, 64, 128, 256];
const FIXTURES = ['weather-below', 'weather-horizon', 'weather-above'];
const FRAMES = 8, TIMING_FRAMES = 7, LIGHT = 8, REF_STEPS = 1024;
const VARIANTS = {
  fixed: (n) => ({ primarySteps: n, lightSteps: LIGHT }),
  jittered: (n) => ({ primarySteps: n, lightSteps: LIGHT, offset: 'blueNoise' }),
  adaptive: (n) => ({ primarySteps: n, lightSteps: LIGHT, offset: 'blueNoise', adaptive: true, maxStepStretch: 8 }),
  // Jittered with the split decided at the jittered sample instead of the step's centre (thickSteps
  // "splitAtSample", the split of 2026-12-24): the dense offsets go to the split, so the average runs low at edges.
  jitteredAtSample: (n) => ({ primarySteps: n, lightSteps: LIGHT, offset: 'blueNoise', thickSteps: 'splitAtSample' }),
  // Jittered with the split step's sun optical depths at the step's two fixed ends (thickSteps "splitEnds",
  // lesson 04's wrong variant, the split before 2026-12-24): one line over the whole step, whose departure
  // from τ☉ is the same every frame and about m² larger than the shipped per-substep lines' (an average of
  // jittered frames keeps either's, as both are one-signed where τ☉ curves).
  jitteredEnds: (n) => ({ primarySteps: n, lightSteps: LIGHT, offset: 'blueNoise', thickSteps: 'splitEnds' }),
  // Jittered with one source per step (lesson 01's wrong variant, thickSteps "midpoint"), scored against a
  // reference marched the same way: what a jittered average of the split leaves beside one source per step.
  midpointSource: (n) => ({ primarySteps: n, lightSteps: LIGHT, offset: 'blueNoise', thickSteps: 'midpoint' }),
};
const LABELS = { fixed: 'fixed', jittered: 'jittered', adaptive: 'adaptive', jitteredAtSample: 'jittered, split decided at the sample', jitteredEnds: 'jittered, sun at step ends', midpointSource: 'jittered, midpoint source' };

function paretoSvg(results) {
  const W = 1100, H = 330, pad = 64, panelW = (W - 3 * pad) / 2;
  const colors = { fixed: '#c0392b', jittered: '#2471a3', adaptive: '#229954', jitteredAtSample: '#17a589', jitteredEnds: '#d68910', midpointSource: '#8e44ad' };
  const dash = { 'weather-below': '', 'weather-horizon': '6 3', 'weather-above': '2 3' };
  const logScale = (v, lo, hi, a, b) => a + ((Math.log10(v) - Math.log10(lo)) / (Math.log10(hi) - Math.log10(lo))) * (b - a);
  const errs = results.map((r) => Math.max(r.rmse, 1e-5));
  const eLo = Math.min(...errs) / 1.5, eHi = Math.max(...errs) * 1.5;
  const panels = [['density fetches / pixel', 'fetchesPerPixel'], ['march p50 ms (SwiftShader, relative work)', 'p50']];
  let svg = `<svg xmlns="http://www.w3.org/2000/svg" width="${W}" height="${H}" viewBox="0 0 ${W} ${H}" font-family="sans-serif" font-size="11">\n<rect width="100%" height="100%" fill="white"/>\n`;
  panels.forEach(([label, key], pi) => {
    const x0 = pad + pi * (panelW + pad), x1 = x0 + panelW, y0 = 20, y1 = H - 60;
    const xs = results.map((r) => Math.max(r[key], 1e-3)), xLo = Math.min(...xs) / 1.3, xHi = Math.max(...xs) * 1.3;
    svg += `<rect x="${x0}" y="${y0}" width="${panelW}" height="${y1 - y0}" fill="none" stroke="#888"/>\n`;
    svg += `<text x="${(x0 + x1) / 2}" y="${y1 + 30}" text-anchor="middle">${label} (log)</text>\n`;
    if (pi === 0) svg += `<text x="12" y="${(y0 + y1) / 2}" transform="rotate(-90 14 ${(y0 + y1) / 2})" text-anchor="middle">relative RMSE vs converged (log)</text>\n`;
    for (const t of [xLo, xHi]) svg += `<text x="${logScale(t, xLo, xHi, x0, x1)}" y="${y1 + 14}" text-anchor="middle">${sig(t)}</text>\n`;
    for (const t of [eLo, eHi]) svg += `<text x="${x0 - 4}" y="${logScale(t, eLo, eHi, y1, y0) + 4}" text-anchor="end">${t.toExponential(1)}</text>\n`;
    for (const fixture of FIXTURES) for (const v of Object.keys(VARIANTS)) {
      const pts = results.filter((r) => r.fixture === fixture && r.variant === v)
        .map((r) => [logScale(Math.max(r[key], 1e-3), xLo, xHi, x0, x1), logScale(Math.max(r.rmse, 1e-5), eLo, eHi, y1, y0)]);
      svg += `<polyline fill="none" stroke="${colors[v]}" stroke-dasharray="${dash[fixture]}" points="${pts.map((p) => p.map((c) => c.toFixed(1)).join(',')).join(' ')}"/>\n`;
      for (const [px, py] of pts) svg += `<circle cx="${px.toFixed(1)}" cy="${py.toFixed(1)}" r="2.5" fill="${colors[v]}"/>\n`;
    }
  });
  let lx = pad;
  for (const [v, c] of Object.entries(colors)) { svg += `<rect x="${lx}" y="${H - 22}" width="12" height="4" fill="${c}"/><text x="${lx + 16}" y="${H - 17}">${LABELS[v]}</text>\n`; lx += 28 + 6 * LABELS[v].length; }
  for (const [f, d] of Object.entries(dash)) { svg += `<line x1="${lx}" y1="${H - 20}" x2="${lx + 24}" y2="${H - 20}" stroke="#333" stroke-dasharray="${d}"/><text x="${lx + 28}" y="${H - 17}">${f}</text>\n`; lx += 130; }
  return svg + '</svg>\n';
}

async function main() {
  const t0 = Date.now();
  const lab = await openLab();
  const results = [];
  try {
    for (const name of FIXTURES) {
      const fx = loadConfigFile(`validation/fixtures/${name}.json`);
      const probe = await lab.render(tierConfig(fx.config, VARIANTS.fixed(8)), fx.weatherMap, { readNoise: true });
      const data = { weatherMap: fx.weatherMap, shape: probe.shape, detail: probe.detail };
      console.log(`[bench] ${name}: converged CPU reference (${REF_STEPS} steps)…`);
      const ref = await renderReferenceParallel(tierConfig(fx.config, VARIANTS.fixed(REF_STEPS)), data, { primarySteps: REF_STEPS, lightSteps: LIGHT, subpixel: 1 });
      const refMidpoint = await renderReferenceParallel(tierConfig(fx.config, { ...VARIANTS.fixed(REF_STEPS), thickSteps: 'midpoint' }), data, { primarySteps: REF_STEPS, lightSteps: LIGHT, subpixel: 1 });
      for (const n of STEPS) {
        const configs = Object.values(VARIANTS).map((v) => tierConfig(fx.config, v(n)));
        const timings = await lab.timePaired(configs, fx.weatherMap, TIMING_FRAMES);
        for (const [k, v] of Object.keys(VARIANTS).entries()) {
          const g = await lab.render(configs[k], fx.weatherMap, v === 'fixed' ? {} : { frames: Array.from({ length: FRAMES }, (_, f) => f) });
          const image = v === 'fixed' ? g.radiance : averageFrames(g.frames);
          const c = compareImages(image, v === 'midpointSource' ? refMidpoint : ref);
          const r = { fixture: name, variant: v, primarySteps: n, rmse: c.rmse, fetchesPerPixel: meanCounter(g.counters),
            probesPerPixel: meanCounter(g.probes), p50: percentile(timings[k], 50), p95: percentile(timings[k], 95) };
          results.push(r);
          console.log(`[bench] ${name} ${String(n).padStart(3)} steps ${v.padEnd(8)} rmse ${r.rmse.toExponential(2)}  fetches/px ${r.fetchesPerPixel.toFixed(0)}  p50 ${r.p50.toFixed(2)} ms  p95 ${r.p95.toFixed(2)} ms  (${((Date.now() - t0) / 1000).toFixed(0)} s)`);
        }
      }
    }
  } finally { await lab.close(); }
  const bench = {
    generatedAt: new Date().toISOString(), command: 'npm run bench', adapter: lab.adapter.description || lab.adapter.architecture,
    method: { steps: STEPS, lightSteps: LIGHT, subpixel: 1, frames: FRAMES, timingFrames: TIMING_FRAMES, reference: `CPU float64, ${REF_STEPS} primary steps, same light steps (midpointSource: a reference with thickSteps "midpoint" too)`,
      note: 'jittered, adaptive, jitteredAtSample, jitteredEnds and midpointSource errors are of an 8-frame blue-noise average taken on the CPU from single-frame readbacks (what a converged history shows; route full shows one frame); the variants are the bench\'s own march overrides, not the shipped tiers; fixed is one frame (every frame is identical). Timings: GPU timestamp of the march dispatch, variants interleaved round-robin, SwiftShader relative work.' },
    results,
    table: { title: 'Run time against error (npm run bench; rel. RMSE vs converged CPU reference; ms are SwiftShader relative work, paired in one run)',
      columns: ['fixture', 'steps', 'variant', 'rel. RMSE', 'density fetches / px', 'probes / px', 'p50 ms', 'p95 ms'],
      rows: results.map((r) => [r.fixture, r.primarySteps, r.variant, sig(r.rmse), Math.round(r.fetchesPerPixel), Math.round(r.probesPerPixel), sig(r.p50), sig(r.p95)]) },
  };
  const dir = join(REPO_ROOT, 'validation', 'evidence');
  writeFileSync(join(dir, 'bench.json'), JSON.stringify(bench, null, 1) + '\n');
  writeFileSync(join(dir, 'bench-pareto.svg'), paretoSvg(results));
  console.log(`[bench] wrote validation/evidence/bench.json and bench-pareto.svg in ${((Date.now() - t0) / 1000).toFixed(0)} s`);
}

main().catch((e) => { console.error(e?.stack || e); process.exit(1); });
