// Lesson 06 gates: the cloud shadow product against the CPU integral along the sun ray, the
// shadow-map-lit image against the marched-sun image, and what each costs, measured in one run.
import { existsSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { REPO_ROOT } from '../harness.js';
import { loadConfigFile } from '../fixtures.js';
import { gate, meanCounter, sig } from './common.js';
import { splitRadianceT, relativeRmse, percentile } from '../metrics.js';
import { validateCloudConfig } from '../../examples/webgpu-weather-volume-clouds/config/index.js';
import { shadowLayout, columnPoint, shadowBytes } from '../../examples/webgpu-weather-volume-clouds/shadow/shadowLayout.js';
import { weatherDensitySampler } from '../reference/weather.js';
import { mulberry32 } from '../../examples/webgpu-weather-volume-clouds/noise/blueNoise.js';

export const LESSON = '06-cloud-shadows';

export const shadowConfig = (config, mode, shadow = {}, march = {}) => {
  const c = structuredClone(config);
  c.quality = 'high';
  c.march = { primarySteps: 64, lightSteps: 16, subpixel: 1, offset: 'fixed', adaptive: false, earlyExit: false, ...march };
  c.shadow = { ...shadow, mode };
  const r = validateCloudConfig(c);
  if (!r.ok) throw new Error(r.errors.map((e) => e.message).join('; '));
  return r.normalized;
};

export async function runGates({ lab, log }) {
  const gates = [], tables = [], images = [];
  const costRows = [];
  for (const name of ['weather-below', 'weather-above']) {
    log(`  ${name}`);
    const fx = loadConfigFile(`validation/fixtures/${name}.json`);
    const marched = shadowConfig(fx.config, 'march'), mapped = shadowConfig(fx.config, 'map');
    const gMarch = await lab.render(marched, fx.weatherMap, { readNoise: true });
    const gMap = await lab.render(mapped, fx.weatherMap, { readShadow: true });
    // 1. The product's optical depth against the CPU integral along the sun ray (read-back noise).
    const L = shadowLayout(mapped), s = mapped.sun.directionToSun, betaT = mapped.medium.betaS[0] + mapped.medium.betaA[0];
    const rho = weatherDensitySampler(mapped.medium.density, { weatherMap: fx.weatherMap, shape: gMarch.shape, detail: gMarch.detail });
    const rnd = mulberry32(name.length);
    let worst = 0, counted = 0;
    gMap.shadowCascades.forEach((vol, c) => {
      for (let k = 0; k < 300; k++) {
        const a = Math.floor(rnd() * L.res), b = Math.floor(rnd() * L.res), z = 1 + Math.floor(rnd() * (L.slices - 1));
        const top = columnPoint(L, s, c, a, b, 0), len = (z / (L.slices - 1)) * (L.top - L.bottom) / L.sunUp, N = 512;
        let tau = 0;
        for (let i = 0; i < N; i++) { const t = ((i + 0.5) / N) * len; tau += rho([top[0] - s[0] * t, top[1] - s[1] * t, top[2] - s[2] * t]) * (len / N) * betaT; }
        if (tau > 0.1) { worst = Math.max(worst, Math.abs(vol[a + L.res * (b + L.res * z)] - tau) / tau); counted++; }
      }
    });
    gates.push(gate(`${name}-shadow-optical-depth`, `max relative error of τ (product vs CPU integral; ${counted} texels with τ > 0.1)`, worst, 0.01, worst <= 0.01 && counted > 20));
    // 2. The image lit through the product against the image lit by the marched sun.
    const A = splitRadianceT(gMarch.radiance), B = splitRadianceT(gMap.radiance);
    const e = relativeRmse(B.L, A.L);
    gates.push(gate(`${name}-map-vs-marched-sun`, 'relative RMSE of L, shadow-map sun vs marched sun', e, 0.02, e <= 0.02));
    // 2b. A short maxLightDistance: the product must integrate the same capped sun path as the march
    //     (before issue 11 it read the whole column), and the cap must matter on this view.
    if (name === 'weather-below') {
      const cap = { maxLightDistance: 150 }, short = { shortDistance: 50 };   // the product carries 100 of the 150 m
      const gMarchCap = await lab.render(shadowConfig(fx.config, 'march', {}, cap), fx.weatherMap), gMapCap = await lab.render(shadowConfig(fx.config, 'map', short, cap), fx.weatherMap);
      const capErr = relativeRmse(splitRadianceT(gMapCap.radiance).L, splitRadianceT(gMarchCap.radiance).L);
      const capMatters = relativeRmse(splitRadianceT(gMarchCap.radiance).L, A.L);
      gates.push(gate(`${name}-map-vs-marched-sun-capped`, 'relative RMSE of L, shadow-map sun vs marched sun, maxLightDistance 150 m (short steps over the first 50 m)', capErr, 0.02, capErr <= 0.02));
      gates.push(gate(`${name}-light-cap-matters`, 'relative RMSE of L, marched sun capped at 150 m vs 20 km (must exceed 0.02, or the capped gate cannot see a product that ignores the cap)', capMatters, 0.02, capMatters > 0.02));
    }
    // 3. Cost, paired in one run: march with marched sun, march with the product, one cascade refresh.
    const [tMarch, tMap, tShadow] = await lab.timePaired([marched, mapped, mapped], fx.weatherMap, 7, ['march', 'march', 'shadow']);
    const perCascade = L.res ** 2 * (L.slices - 1) * L.substeps;
    const px = mapped.camera.width * mapped.camera.height;
    costRows.push([name, 'march, sun marched (16 light steps)', Math.round(meanCounter(gMarch.counters) * px), Math.round(meanCounter(gMarch.counters)), sig(percentile(tMarch, 50)), sig(percentile(tMarch, 95))]);
    costRows.push([name, 'march, sun from the product (4 short steps)', Math.round(meanCounter(gMap.counters) * px), Math.round(meanCounter(gMap.counters)), sig(percentile(tMap, 50)), sig(percentile(tMap, 95))]);
    costRows.push([name, `shadow update, one cascade (${L.res}²×${L.slices - 1}×${L.substeps}); round robin = per frame`, perCascade, '—', sig(percentile(tShadow, 50)), sig(percentile(tShadow, 95))]);
    const saving = meanCounter(gMarch.counters) - meanCounter(gMap.counters);
    costRows.push([name, 'break-even: pixels at which one cascade refresh per frame is repaid by the fetches it saves', '—', '—', '—', Math.round(perCascade / saving)]);
    if (name === 'weather-below') {
      tables.push({ title: 'The shadow product (Derived from the config)', columns: ['field', 'value'],
        rows: [['cascades', L.cascades.length], ['resolution', L.res], ['depth slices', L.slices], ['half-widths (m)', mapped.shadow.extents.join(', ')],
          ['texel (m), finest', sig((2 * L.cascades[0].halfWidth) / L.res)], ['format', 'r32float'], ['bytes', shadowBytes(L)]] });
      images.push({ name: `${LESSON}-map.png`, rgba: gMap.preview, width: gMap.width, height: gMap.height, scale: 6, caption: 'weather-below lit through the shadow product' });
      images.push({ name: `${LESSON}-march.png`, rgba: gMarch.preview, width: gMarch.width, height: gMarch.height, scale: 6, caption: 'weather-below lit by the marched sun' });
    }
  }
  tables.push({ title: 'Cost per frame (40×24 view, 64 primary steps; timings paired round-robin in one run, 7 frames, SwiftShader relative work)',
    columns: ['fixture', 'pass', 'density fetches / frame', 'fetches / px', 'p50 ms', 'p95 ms'], rows: costRows });
  // At real viewport sizes (npm run bench:shadow, not rerun here: minutes on SwiftShader): its table.
  const benchFile = join(REPO_ROOT, 'validation', 'evidence', 'shadow-bench.json');
  if (existsSync(benchFile)) {
    const b = JSON.parse(readFileSync(benchFile, 'utf8'));
    tables.push({ title: `The product at viewport sizes (${b.command}, ${b.generatedAt.slice(0, 10)}; weather-below; ${b.adapter}; per frame: the march plus, for the product, one cascade refresh)`,
      columns: ['size', 'fetches / px, sun marched', 'fetches / px, product', 'frame p50 ms, sun marched', 'frame p50 ms, product (march + refresh)', 'marched ÷ product', 'pairs the product won'],
      rows: b.rows.map((r) => [`${r.width}×${r.height}`, r.marchedSun.fetchesPerPixel, r.shadowProduct.fetchesPerPixel, r.marchedSun.p50, `${r.shadowProduct.p50} (${r.shadowProduct.marchP50} + ${r.shadowProduct.refreshP50})`, r.frameRatio, `${r.pairsWon}/${r.pairs}`]) });
  }
  return { gates, tables, images, bundles: [] };
}
