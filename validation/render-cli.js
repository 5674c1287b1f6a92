#!/usr/bin/env node
// npm run render -- <config.json> --out <dir>
// Renders one config headless on WebGPU (SwiftShader here) and writes <dir>/radiance.exr (float32
// RGBA: rgb linear radiance, a = 1 − T), <dir>/preview.png (tone-mapped sRGB) and <dir>/bundle.json.
// A bad config exits 2 with one message per offending field path and writes nothing.
import { mkdirSync, writeFileSync } from 'node:fs';
import { resolve, basename } from 'node:path';
import { pathToFileURL } from 'node:url';
import { loadConfigFile, ConfigError } from './fixtures.js';
import { encodeRadianceExr } from './exr.js';
import { encodePng } from './png.js';
import { makeBundle, validateBundle } from './bundle.js';
import { percentile, stats } from './metrics.js';

const USAGE = 'usage: npm run render -- <config.json> --out <dir> [--timing-frames N]';

export function parseArgs(argv) {
  const args = { config: null, out: null, timingFrames: 0 };
  for (let i = 0; i < argv.length; i++) {
    const a = argv[i];
    if (a === '--out') args.out = argv[++i] ?? null;
    else if (a === '--timing-frames') args.timingFrames = Number(argv[++i]);
    else if (a.startsWith('--')) throw new Error(`unknown option ${a}`);
    else if (!args.config) args.config = a;
    else throw new Error(`unexpected argument ${a}`);
  }
  if (!args.config) throw new Error('missing <config.json>');
  if (!args.out) throw new Error('missing --out <dir>');
  if (!Number.isInteger(args.timingFrames) || args.timingFrames < 0) throw new Error('--timing-frames must be a non-negative integer');
  return args;
}

export async function main(argv) {
  let args;
  try { args = parseArgs(argv); } catch (e) { console.error(`render: ${e.message}\n${USAGE}`); return 2; }
  let fixture;
  try { fixture = loadConfigFile(resolve(process.cwd(), args.config)); } catch (e) {
    if (!(e instanceof ConfigError)) throw e;
    console.error(`render: ${args.config} is not a valid cloud config; nothing was written:`);
    for (const err of e.errors) console.error(`  ${err.message}`);
    return 2;
  }
  for (const w of fixture.warnings) console.warn(`  warning: ${w.message}`);
  const { openLab } = await import('./harness.js');
  const lab = await openLab();
  try {
    const { config, gridBytes } = fixture;
    const grid = fixture.grid ?? fixture.weatherMap;
    const t0 = Date.now();
    const r = await lab.render(config, grid, { timingFrames: args.timingFrames });
    if (r.errors.length) { console.error('render: WebGPU errors:\n  ' + r.errors.join('\n  ')); return 1; }
    const s = stats(r.radiance);
    const gates = [{ id: 'nan-inf', metric: 'NaN + Inf texels in cloudRadiance', value: s.nanCount + s.infCount, threshold: 0, pass: s.nanCount + s.infCount === 0 }];
    const timings = r.timings ? { method: r.timings.method, samples: r.timings.samplesMs.length, p50: percentile(r.timings.samplesMs, 50),
      p95: percentile(r.timings.samplesMs, 95), unit: 'ms', note: 'relative work on this adapter; SwiftShader ms are not GPU time' } : null;
    const bundle = makeBundle({ fixtureId: basename(args.config).replace(/\.json$/, ''), config, raw: fixture.raw, gridBytes, adapter: lab.adapter, render: r, gates, timings });
    const v = validateBundle(bundle);
    if (!v.ok) { console.error('render: bundle failed its schema:\n  ' + v.errors.join('\n  ')); return 1; }
    const out = resolve(process.cwd(), args.out);
    mkdirSync(out, { recursive: true });
    writeFileSync(resolve(out, 'radiance.exr'), await encodeRadianceExr(r.radiance, r.width, r.height));
    writeFileSync(resolve(out, 'preview.png'), encodePng(r.preview, r.width, r.height));
    writeFileSync(resolve(out, 'bundle.json'), JSON.stringify(bundle, null, 1) + '\n');
    console.log(`render: ${r.width}×${r.height} in ${Date.now() - t0} ms → ${out}/{radiance.exr, preview.png, bundle.json}; ` +
      `densityFetchesPerPixel ${bundle.counters.densityFetchesPerPixel.toFixed(1)}`);
    return 0;
  } finally {
    await lab.close();
  }
}

if (import.meta.url === pathToFileURL(process.argv[1]).href) {
  main(process.argv.slice(2)).then((code) => process.exit(code), (e) => { console.error(e?.stack || e); process.exit(1); });
}
