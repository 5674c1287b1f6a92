#!/usr/bin/env node
// npm run memory — the memory and bandwidth table (Derived: formats × sizes). Writes
// references/memory-and-bandwidth.md and validation/evidence/memory.json from the shipped fixtures'
// configs, from 1920×1080 per route on the coverage-30 fixture, and from 1920×1080 per tier as clouds()
// builds it with its own defaults. The rows are what the library's node allocates (CloudsNode#resources(),
// read in Node), so the table follows the code.
import { writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';
import { REPO_ROOT } from './harness.js';
import { loadConfigFile } from './fixtures.js';
import { validateCloudConfig } from '../examples/webgpu-weather-volume-clouds/config/index.js';
import { NODE_SHAPE_NOISE_SIZE, TIER_TEMPORAL, TEMPORAL_DEFAULTS } from '../examples/webgpu-weather-volume-clouds/config/presets.js';
import { macrocellLayout } from '../examples/webgpu-weather-volume-clouds/majorant/macrocellLayout.js';
import { shadowLayout } from '../examples/webgpu-weather-volume-clouds/shadow/shadowLayout.js';
import { BYTES_PER_TEXEL } from '../examples/webgpu-weather-volume-clouds/resources.js';
import { resourcesOf, hostRows } from './resources-of.js';
import { PerspectiveCamera } from 'three/webgpu';
import { CloudsNode } from '../examples/webgpu-weather-volume-clouds/CloudsNode.js';

const BPT = BYTES_PER_TEXEL;
/** The routes at 1920×1080 output: every pixel, and the sparse temporal route at ½ and ¼ (lesson 08). */
export const ROUTES = [['full (every pixel, no history)', { route: 'full' }], ['sparse ½ (history)', { route: 'sparse', scale: 2 }], ['sparse ¼ (history)', { route: 'sparse', scale: 4 }], ['sparse ¼, Lanczos-3 history (temporal.historyFilter)', { route: 'sparse', scale: 4, historyFilter: 'lanczos3' }]];

/**
 * Every texture and target of a config's route — what the library's node allocates for it
 * (resources()) plus the CLI's host pass — with format, size and bytes; and bytes per dispatch.
 * @param {{ counters?: boolean }} [opts] whether the debug counters are compiled (the CLI and gates do)
 */
export function memoryRows(config, cloudW, cloudH, hostW = cloudW, hostH = cloudH, { counters = true, resources = null } = {}) {
  const d = config.medium.density;
  const rows = [...(resources ?? resourcesOf(config, { width: cloudW, height: cloudH, counters })), ...hostRows(hostW, hostH)]
    .map((r) => ({ name: r.label, format: r.format, size: r.size.join('×'), bytes: r.bytes, owner: r.owner }));
  // "auto" runs sparse for a weather sky (its bound reaches behind the eye: temporal/routeSelection.js).
  const t0 = config.temporal ?? { route: 'full' }, t = t0.route === 'auto' && d.kind === 'weather' ? { ...t0, route: 'sparse' } : t0, sc = t.route === 'full' ? 1 : t.scale;
  if (t.route === 'auto') throw new Error('memory: temporal.route "auto" on a box or grid holds both routes; give the route');
  const px = Math.ceil(cloudW / sc) * Math.ceil(cloudH / sc), full = cloudW * cloudH;
  const perDispatch = [
    { pass: `march: writes ${config.quality === 'reference' ? 'cloudRadianceReference' : 'cloudRadiance'}${t.route === 'full' ? '' : ' + cloudSampleDepth'}${counters ? ' + cloudCounters' : ''} (${px} marched pixels)`, bytes: px * ((config.quality === 'reference' ? BPT.rgba32float : BPT.rgba16float) + (t.route === 'full' ? 0 : BPT.rgba16float) + (counters ? BPT.rgba32float : 0)) },
    { pass: 'march: reads host depth (one texel per marched pixel)', bytes: px * BPT.depth32float },
  ];
  if (t.route !== 'full') {
    // Texels the resolve reads per pixel (temporal/resolveKernel.js): 4 block samples × (radiance + depth)
    // for the upsample and one host depth texel; for "sparse" also the history filter's taps × (history +
    // aux) (6×6 Keys' six-point cubic, the default; 4×4 Catmull–Rom or 6×6 Lanczos-3), the aux texel under p, and the clip's
    // 3×3 block samples × (radiance + depth). It writes history + aux.
    const taps = { catmullRom: 16, lanczos3: 36, keys6: 36, cardinal6: 36, cardinal8: 64 }[t.historyFilter ?? TEMPORAL_DEFAULTS.historyFilter];
    if (taps === undefined) throw new Error(`memory: temporal.historyFilter ${JSON.stringify(t.historyFilter)} has no tap count here`);
    const reads = 4 * 2 * BPT.rgba16float + BPT.depth32float + (t.route === 'sparse' ? (taps * 2 + 1 + 9 * 2) * BPT.rgba16float : 0);
    perDispatch.push({ pass: `resolve: reads (texels through the cache, ${reads} B per pixel)`, bytes: full * reads });
    perDispatch.push({ pass: 'resolve: writes history + historyAux', bytes: full * 2 * BPT.rgba16float });
  }
  perDispatch.push({ pass: `composite: reads host colour + ${t.route === 'full' ? 'cloudRadiance' : 'history'}, writes output (rgba16float)`, bytes: hostW * hostH * 3 * BPT.rgba16float });
  if (d.kind === 'weather' && config.shadow.mode === 'map') {
    const L = shadowLayout(config);
    perDispatch.push({ pass: `shadow: one cascade refresh writes (${config.shadow.update === 'roundRobin' ? 'at most one per frame, an out-of-date one' : 'every cascade per frame'})`, bytes: L.res * L.res * L.slices * BPT.r32float });
  }
  if (d.kind === 'weather' && config.march.emptySpaceSkipping === 'macrocells') {
    const cells = macrocellLayout(d, config.march).cells;
    perDispatch.push({ pass: 'macrocells: rebuild writes (when the time window, map or coverage changes)', bytes: cells.reduce((a, b) => a * b, 1) * BPT.r32float });
  }
  return { rows, perDispatch, total: rows.reduce((s, r) => s + r.bytes, 0) };
}

/**
 * What `clouds(depth, camera, { quality })` allocates with its own defaults (NODE_DEFAULTS, the tier's
 * TIER_TEMPORAL and TIER_SHADOW) at width×height, without the debug counters, and its bytes per dispatch;
 * `overrides` (e.g. `{ temporal: { historyFilter } }`) are given to the node as an app's options would be.
 */
export function nodeTierRows(quality, width, height, overrides = {}) {
  const sky = new CloudsNode(null, new PerspectiveCamera(60, width / height, 1, 1e5), { ...overrides, quality });
  sky.setSize(width, height);
  const resources = sky.resources(), params = sky.params;
  sky.dispose();
  // The shadow layout centres its cascades on the camera: the one above, at the origin.
  return { params, ...memoryRows({ ...params, camera: { position: [0, 0, 0] } }, width, height, width, height, { counters: false, resources }) };
}

const mib = (b) => (b / 1048576).toFixed(3);
const table = (m) => ['| texture / target | format | size | bytes | MiB | owner |', '| --- | --- | --- | ---: | ---: | --- |',
  ...m.rows.map((r) => `| ${r.name} | ${r.format} | ${r.size} | ${r.bytes} | ${mib(r.bytes)} | ${r.owner} |`),
  `| **total** | | | **${m.total}** | **${mib(m.total)}** | |`, '', '| per dispatch | bytes | MiB |', '| --- | ---: | ---: |',
  ...m.perDispatch.map((p) => `| ${p.pass} | ${p.bytes} | ${mib(p.bytes)} |`)].join('\n');

/** The whole document and its JSON, deterministic (the test checks the committed file is current). */
export function memoryDocument() {
  const out = { command: 'npm run memory', sections: [] };
  let md = '# Memory and bandwidth (Derived)\n\nGenerated by `npm run memory` from the shipped configs; every number follows from a format and a size\n' +
    '(bytes per texel: rgba16float 8, rgba32float 16, r32float 4, depth32float 4). Density-volume reads go through the texture cache\n' +
    'and are counted as fetches per pixel by the kernel (`cloudCounters`), not as bytes.\n';
  for (const file of ['lessons/01-beer-lambert/scene.json', 'validation/fixtures/blob.json', 'validation/fixtures/weather-below.json', 'validation/fixtures/weather-coverage-30.json']) {
    const fx = loadConfigFile(file);
    let cfg = fx.config;
    if (file.includes('coverage-30')) {   // the lesson 05/06 route: macrocells and the shadow product
      const c = structuredClone(cfg); c.march.emptySpaceSkipping = 'macrocells'; c.shadow = { mode: 'map' };
      cfg = validateCloudConfig(c).normalized;
    }
    const m = memoryRows(cfg, cfg.camera.width, cfg.camera.height);
    out.sections.push({ title: file, ...m });
    md += `\n## ${file} (${cfg.camera.width}×${cfg.camera.height}${file.includes('coverage-30') ? ', macrocells + shadow map' : ''})\n\n${table(m)}\n`;
  }
  const base = loadConfigFile('validation/fixtures/weather-coverage-30.json').config;
  const c = structuredClone(base); c.march.emptySpaceSkipping = 'macrocells'; c.march.offset = 'blueNoise'; c.shadow = { mode: 'map' };
  const cfg = validateCloudConfig(c).normalized;
  for (const [name, temporal] of ROUTES) {
    const m = memoryRows(validateCloudConfig({ ...c, temporal }).normalized, 1920, 1080, 1920, 1080, { counters: false });
    out.sections.push({ title: `1920×1080, ${name}`, ...m });
    md += `\n## 1920×1080 output, weather-coverage-30 (macrocells + shadow map), ${name}\n\n${table(m)}\n`;
  }
  // What clouds() allocates with its own defaults: the 128³ Perlin–Worley shape volume (configs keep 64³).
  const d = structuredClone(cfg); d.medium.density.noise = { ...d.medium.density.noise, shape: { ...d.medium.density.noise.shape, size: NODE_SHAPE_NOISE_SIZE } };
  const nodeCfg = validateCloudConfig(d).normalized, mNode = memoryRows(nodeCfg, 1920, 1080, 1920, 1080, { counters: false });
  out.sections.push({ title: `1920×1080, clouds() defaults (${NODE_SHAPE_NOISE_SIZE}³ shape noise)`, ...mNode });
  md += `\n## 1920×1080 output, full resolution, clouds() default noise (${NODE_SHAPE_NOISE_SIZE}³ shape, ${nodeCfg.medium.density.noise.detail.size}³ detail)\n\n${table(mNode)}\n`;
  for (const q of ['ultra', 'high', 'default', 'reduced']) {
    const m = nodeTierRows(q, 1920, 1080), t = m.params.temporal;
    const asked = TIER_TEMPORAL[q].route, what = `${asked}${asked === t.route ? '' : ` (${t.route} for this sky)`} 1/${t.scale}, ${t.historyFilter ?? TEMPORAL_DEFAULTS.historyFilter} history, shadow ${m.params.shadow.mode}`;
    out.sections.push({ title: `1920×1080, clouds() at quality "${q}"`, route: what, rows: m.rows, perDispatch: m.perDispatch, total: m.total });
    md += `\n## 1920×1080 output, clouds() at quality "${q}" (its own defaults: ${what})\n\n${table(m)}\n`;
  }
  md += '\nDepth beyond 65 504 m is never written to a half float here: host depth is depth32float, the march converts it to metres in\n' +
    'registers, and the temporal routes store logarithms of distances (cloudSampleDepth, historyAux).\n';
  return { md, out };
}

if (import.meta.url === pathToFileURL(process.argv[1]).href) {
  const { md, out } = memoryDocument();
  writeFileSync(join(REPO_ROOT, 'references', 'memory-and-bandwidth.md'), md);
  writeFileSync(join(REPO_ROOT, 'validation', 'evidence', 'memory.json'), JSON.stringify({ generatedAt: new Date().toISOString(), ...out }, null, 1) + '\n');
  console.log('memory: wrote references/memory-and-bandwidth.md and validation/evidence/memory.json');
}
