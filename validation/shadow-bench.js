#!/usr/bin/env node
// npm run bench:shadow — does the cloud shadow product pay for itself at real viewport sizes?
// weather-below at 640×360 and 1280×720 (the fixture's camera and view, scaled): the march with the
// sun marched (16 light steps) against the march with the product (4 short steps) plus one cascade
// refresh per frame (the most its cadence does: it refreshes only out-of-date cascades), GPU timestamps of each dispatch, the three dispatches
// interleaved round-robin in one run, and density fetches per pixel counted in the kernel. Writes
// validation/evidence/shadow-bench.json; lesson 06 shows it. SwiftShader ms are relative work.
import { writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { openLab, REPO_ROOT } from './harness.js';
import { loadConfigFile } from './fixtures.js';
import { shadowConfig } from './gates/lesson-06.js';
import { meanCounter } from './gates/common.js';
import { percentile } from './metrics.js';

const SIZES = [[640, 360], [1280, 720]], FRAMES = 5;

const lab = await openLab();
const t0 = Date.now(), rows = [];
try {
  const fx = loadConfigFile('validation/fixtures/weather-below.json');
  for (const [W, H] of SIZES) {
    const { fovYDeg: _fy, ...cam } = fx.config.camera;                  // keep the horizontal field of view; fovY follows the aspect
    const sized = { ...fx.config, camera: { ...cam, width: W, height: H } };
    const marched = shadowConfig(sized, 'march'), mapped = shadowConfig(sized, 'map');
    console.log(`[shadow-bench] ${W}×${H}: counters`);
    const fm = meanCounter((await lab.render(marched, fx.weatherMap)).counters), fp = meanCounter((await lab.render(mapped, fx.weatherMap)).counters);
    console.log(`[shadow-bench] ${W}×${H}: ${FRAMES} paired frames`);
    const [tMarch, tMap, tShadow] = await lab.timePaired([marched, mapped, mapped], fx.weatherMap, FRAMES, ['march', 'march', 'shadow']);
    const perFrameMap = tMap.map((v, k) => v + tShadow[k]);
    const p = (a, q) => +percentile(a, q).toFixed(1);
    rows.push({ width: W, height: H, marchedSun: { fetchesPerPixel: +fm.toFixed(1), p50: p(tMarch, 50), p95: p(tMarch, 95) },
      shadowProduct: { fetchesPerPixel: +fp.toFixed(1), marchP50: p(tMap, 50), refreshP50: p(tShadow, 50), p50: p(perFrameMap, 50), p95: p(perFrameMap, 95) },
      frameRatio: +(percentile(tMarch, 50) / percentile(perFrameMap, 50)).toFixed(2), pairsWon: perFrameMap.filter((v, k) => v < tMarch[k]).length, pairs: FRAMES });
    console.log(JSON.stringify(rows.at(-1)));
  }
} finally { await lab.close(); }
const out = { command: 'npm run bench:shadow', generatedAt: new Date().toISOString(), durationS: Math.round((Date.now() - t0) / 1000),
  adapter: `${lab.adapter.vendor} ${lab.adapter.architecture} (SwiftShader: relative work, not GPU times)`, fixture: 'validation/fixtures/weather-below.json', rows };
writeFileSync(join(REPO_ROOT, 'validation', 'evidence', 'shadow-bench.json'), JSON.stringify(out, null, 1) + '\n');
process.exit(0);
