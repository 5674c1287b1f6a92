// Lesson 10 gates: every real-time tier at its shipped settings (validation/tier-measure.js) within its
// declared budget — relative RMSE of L after convergence with a still camera, and 2× that over the
// scripted motion path — against the converged reference, on the bench scene, an optically thick view
// from above and a horizon view. The wrong variant: the default tier with its sun marched in its 4
// steps (the shipped shadow until this lesson), which must miss the default budget. Writes
// validation/evidence/tiers.json and the Pareto plot (error against cost, per tier and fixture).
import { gate, sig } from './common.js';
import { patchTemporal } from './temporal-common.js';
import { routeSelectionGates } from './route-selection.js';
import { lightJitterGates } from './light-jitter.js';
import { tierStillBudgetGates } from './tier-still-budgets.js';
import { measureTiers, TIERS, TIER_BUDGETS, MOTION_FACTOR, TIER_FIXTURES } from '../tier-measure.js';
import { scatterPlot } from '../plot.js';
import { readFileSync, existsSync } from 'node:fs';
import { join } from 'node:path';
import { REPO_ROOT } from '../harness.js';

export const LESSON = '10-error-bounded-tiers';
export const SIZE = [64, 36];
/**
 * Two scopes. `npm run bench:tiers` (run-gates … --tiers-all): every tier on every fixture against its
 * budgets, written to validation/evidence/tiers.json with the Pareto plot (47–72 min on SwiftShader with the earlier-default rows: 72 min on 2026-12-24; it
 * exits 1 while any tier misses its budget). npm test: the default tier and its wrong variant on the
 * bench scene, still camera (about a minute) — the shadow product must be at least 3× closer to the
 * reference than the marched sun; and the still budgets bench:tiers finds met, at 32×18 after 128
 * frames (tier-still-budgets.js, about 130 s), with the earlier column counts failing. The other
 * budgets are not npm test gates: the committed tiers.json shows them missed (lesson 10, "What is left").
 */
const ALL = process.argv.includes('--tiers-all');
export const FIXTURES = ALL ? Object.keys(TIER_FIXTURES) : ['bench'];
export const GATED_TIERS = ALL ? TIERS : ['default'];
export const RUN = { still: ALL ? 192 : 128, motion: 120, motionReads: ALL ? [119] : [], offsets: 32 };   // 32: each 16-frame half of the reference holds one whole 4×4 sub-pixel cycle, so half their difference is its noise (gpu/temporal.js; at 16 that estimate took sub-pixel detail for noise)
/** Plot colours per tier (the caption names them). */
const COLOURS = { ultra: [0.55, 0.1, 0.75], high: [0.1, 0.35, 0.95], default: [0.05, 0.65, 0.2], reduced: [1, 0.55, 0], 'default, sun marched': [0.85, 0.1, 0.1] };
const WRONG = { name: 'default, sun marched', tier: 'default', patch: (c) => { c.shadow = { ...c.shadow, mode: 'march' }; } };
/**
 * bench:tiers only, reported beside the tiers (lesson 10, "The still floor"): ultra and high with their
 * sun and column samples at the midpoints (the earlier default; shipped: jittered, march.lightOffset
 * "blueNoise"), and with the earlier shadow product (128² texels, short steps reaching 300 m); default
 * and reduced with jittered light samples (a candidate: their route is the one bench:frame measures).
 */
const EARLIER_PRODUCT = { resolution: 128, shortDistance: 300 };
const LIGHT_ROWS = TIERS.flatMap((tier) => (['ultra', 'high'].includes(tier)
  ? [{ name: `${tier}, light samples at midpoints (earlier default)`, tier, patch: (c) => { c.march = { ...c.march, lightOffset: 'fixed' }; } },
    { name: `${tier}, product 128², short steps to 300 m (earlier default)`, tier, patch: (c) => { c.shadow = { ...c.shadow, ...EARLIER_PRODUCT }; } }]
  : [{ name: `${tier}, jittered light samples (candidate)`, tier, patch: (c) => { c.march = { ...c.march, lightOffset: 'blueNoise' }; } }]));
// The count decay the ½-linear tiers shipped with before (TIER_TEMPORAL): history resampled under motion kept twice as long.
const DECAY_ROWS = ['ultra', 'high'].map((tier) => ({ name: `${tier}, count decay over 4 px (earlier default)`, tier, patch: (c) => { c.temporal = patchTemporal(c.temporal, { motionPixels: 4 }); } }));
// The history filter the tiers shipped with before (ultra and high until 2026-12-23, default and reduced until 2026-12-24; shipped: Keys' six-point cubic).
const FILTER_ROWS = ['ultra', 'high', 'default', 'reduced'].map((tier) => ({ name: `${tier}, Catmull–Rom history (earlier default)`, tier, patch: (c) => { c.temporal = { ...c.temporal, historyFilter: 'catmullRom' }; } }));
// The column sample counts ultra and high shipped with before (QUALITY_PRESETS lighting.columnSteps).
const COLUMN_ROWS = [['ultra', 4], ['high', 3]].map(([tier, n]) => ({ name: `${tier}, ${n} column samples per band (earlier default)`, tier, patch: (c) => { c.lighting = { ...c.lighting, columnSteps: n }; } }));
const isVariantRow = (r) => [...LIGHT_ROWS, ...DECAY_ROWS, ...COLUMN_ROWS].some((v) => v.name === r.name);

/** Fetches per output pixel at 1280×720: the march's as measured (per pixel, nearly size-free) plus the shadow product's refresh spread over 1280×720 pixels. */
export const fetchesAt720p = (r) => r.marchFetchesPerOutputPixel + r.shadowFetchesPerFrame / (1280 * 720);
const PLOT_CAPTION = (W, H) => `Tiers (measured at ${W}×${H}): still-camera relative RMSE of L against the converged reference (y, 0–0.16, clipped at the top; dashed: the budgets 0.01, 0.02, 0.04, 0.08) against density fetches per output pixel at 1280×720 (x, log: the march's per pixel as measured, plus the shadow product's refresh per frame — averaged over the motion path with the clock running, after the first full refresh — spread over 1280×720 pixels, since the product's size does not depend on the image's). Purple ultra, blue high, green default, orange reduced, red the default tier with its sun marched (the wrong variant); small squares the bench scene, medium the thick view from above, large the horizon.`;

/** The Pareto plot of measured rows (tiers.json's per-fixture rows and variants). */
export function paretoPlot(rows) {
  const pts = rows.map((r) => ({ x: fetchesAt720p(r), y: r.static.relRmse, colour: COLOURS[r.name] ?? [0, 0, 0], size: { bench: 2, 'thick-above': 3, horizon: 4 }[r.fixture] ?? 3 }));
  const xs = pts.map((p) => p.x);
  return scatterPlot({ points: pts, xLog: true, xRange: [Math.min(...xs) / 2, Math.max(...xs) * 2], yRange: [0, 0.16], guides: Object.values(TIER_BUDGETS) });
}

export async function runGates({ lab, log }) {
  const [W, H] = SIZE, t0 = Date.now();
  const rows = await measureTiers(lab, { width: W, height: H, fixtures: FIXTURES, tiers: GATED_TIERS, ...RUN, variants: ALL ? [WRONG, ...LIGHT_ROWS, ...DECAY_ROWS, ...FILTER_ROWS, ...COLUMN_ROWS] : [WRONG], log });
  const gates = [];
  for (const r of ALL ? rows.filter((x) => GATED_TIERS.includes(x.name)) : []) {
    const b = TIER_BUDGETS[r.tier];
    gates.push(gate(`${r.tier}-${r.fixture}-static`, `${r.tier} on ${r.fixture}: relative RMSE of L after ${RUN.still} still frames vs the converged reference (budget ${b})`, r.static.relRmse, b, r.static.relRmse <= b));
    gates.push(gate(`${r.tier}-${r.fixture}-motion`, `${r.tier} on ${r.fixture}: RMS relative RMSE over the motion path (budget ${MOTION_FACTOR}× ${b})`, r.motion.relRmse, MOTION_FACTOR * b, r.motion.relRmse <= MOTION_FACTOR * b));
  }
  const wrong = rows.find((x) => x.name === WRONG.name && x.fixture === 'bench'), shipped = rows.find((x) => x.name === 'default' && x.fixture === 'bench');
  gates.push(gate('shadow-product-beats-marched-sun', `default tier on the bench scene, still: error with its sun marched in 4 steps ÷ error with the shadow product (must be ≥ 3)`, wrong.static.relRmse / shipped.static.relRmse, 3, wrong.static.relRmse >= 3 * shipped.static.relRmse));
  gates.push(gate('marched-sun-misses-default-budget', `wrong variant: the default tier with its sun marched in ${4} steps, bench scene, still (must exceed the default budget ${TIER_BUDGETS.default})`, wrong.static.relRmse, TIER_BUDGETS.default, wrong.static.relRmse > TIER_BUDGETS.default));
  const worst = (name, k) => Math.max(...rows.filter((x) => x.name === name).map((x) => x[k]?.relRmse ?? NaN));
  const mean = (name, f) => { const xs = rows.filter((x) => x.name === name).map(f); return xs.reduce((a, b) => a + b, 0) / xs.length; };
  const tiers = GATED_TIERS.map((name) => ({ name, budget: TIER_BUDGETS[name], motionBudget: MOTION_FACTOR * TIER_BUDGETS[name],
    static: { relRmse: worst(name, 'static') }, motion: { relRmse: worst(name, 'motion') },
    fetchesPerOutputPixel: +mean(name, (x) => x.fetchesPerOutputPixel).toFixed(2), fetchesPerOutputPixelAt720p: +mean(name, fetchesAt720p).toFixed(2),
    frameMs: { p50: +mean(name, (x) => x.frameMs.p50).toFixed(2), p95: +mean(name, (x) => x.frameMs.p95).toFixed(2) },
    met: worst(name, 'static') <= TIER_BUDGETS[name] && worst(name, 'motion') <= MOTION_FACTOR * TIER_BUDGETS[name],
    fixtures: rows.filter((x) => x.name === name).map(({ name: _n, tier: _t, ...rest }) => rest) }));
  const evidence = { command: 'npm run bench:tiers', generatedAt: new Date().toISOString(), size: { width: W, height: H }, run: RUN,
    method: 'validation/tier-measure.js: each tier as a clouds() node at that quality runs it (QUALITY_PRESETS, TIER_TEMPORAL, TIER_SHADOW); relRmse: relative RMSE of L against the converged reference (256 fixed steps ending at a remaining contribution of 1e-5, sun marched in 64 steps, 16 column samples per band, 4×4 stratified sub-pixel positions and blue-noise offsets averaged over 32 frames), its own noise (half the difference of its two 16-frame halves) taken out; static: the worst fixture after the still frames; motion: the worst fixture\'s RMS over the motion path reads; cost: means over the fixtures, tiers interleaved frame by frame (SwiftShader: relative work, not GPU times).',
    fixtures: Object.fromEntries(Object.entries(TIER_FIXTURES).map(([k, v]) => [k, v.what])),
    tiers, variants: rows.filter((x) => !GATED_TIERS.includes(x.name)), durationS: Math.round((Date.now() - t0) / 1000) };
  const tables = [{ title: `Tiers at their shipped settings (${W}×${H}; budgets: still ≤ budget, motion ≤ ${MOTION_FACTOR}× budget)`, rows: rows.map((r) => ({
    tier: r.name, fixture: r.fixture, budget: TIER_BUDGETS[r.tier], static: sig(r.static.relRmse), staticRaw: sig(r.static.relRmseRaw), motion: r.motion ? sig(r.motion.relRmse) : null,
    fetchesPerOutputPixel: r.fetchesPerOutputPixel, marchFetches: r.marchFetchesPerOutputPixel, shadowFetchesPerFrame: r.shadowFetchesPerFrame, frameMsP50: r.frameMs.p50, frameMsP95: r.frameMs.p95 })) }];
  const plot = paretoPlot(rows.filter((r) => !isVariantRow(r)));   // the tiers and the wrong variant only
  const images = [{ name: 'tiers-pareto.png', ...plot, scale: 1, caption: PLOT_CAPTION(W, H) }];
  if (!ALL) {
    tables.push({ title: 'This run (npm test scope)', rows: rows.map((r) => ({ tier: r.name, fixture: r.fixture, static: sig(r.static.relRmse), staticRaw: sig(r.static.relRmseRaw), fetchesPerOutputPixel: r.fetchesPerOutputPixel, frameMsP50: r.frameMs.p50 })) });
    tables.splice(0, 1);
    // temporal.route "auto": the full route against sparse ¼ by projected bound (route-selection.js).
    const route = await routeSelectionGates({ lab, log });
    gates.push(...route.gates); tables.push(...route.tables);
    // march.lightOffset "blueNoise": the GPU's jittered sun and column samples against the CPU integrator (light-jitter.js).
    const light = await lightJitterGates({ lab, log });
    gates.push(...light.gates); tables.push(...light.tables);
    // The still budgets bench:tiers meets, held at 32×18 (tier-still-budgets.js), with the earlier column counts failing.
    const still = await tierStillBudgetGates({ lab, log });
    gates.push(...still.gates); tables.push(...still.tables);
    // The bench's committed run (npm run bench:tiers, not rerun here): its table and plot.
    const file = join(REPO_ROOT, 'validation', 'evidence', 'tiers.json');
    if (!existsSync(file)) return { gates, tables, images: [] };
    const bench = JSON.parse(readFileSync(file, 'utf8'));
    tables.push({ title: `Every tier and fixture (${bench.command}, ${bench.generatedAt.slice(0, 10)}, ${bench.size.width}×${bench.size.height})`, rows: bench.tiers.flatMap((t) => t.fixtures.map((f) => ({
      tier: t.name, fixture: f.fixture, budget: t.budget, static: f.static.relRmse, motion: f.motion.relRmse, met: f.static.relRmse <= t.budget && f.motion.relRmse <= t.motionBudget ? 'yes' : 'no',
      fetchesPerOutputPixel: f.fetchesPerOutputPixel, frameMsP50: f.frameMs.p50, frameMsP95: f.frameMs.p95 }))).concat(bench.variants.map((f) => ({ tier: f.name, fixture: f.fixture, static: f.static.relRmse, motion: f.motion.relRmse, fetchesPerOutputPixel: f.fetchesPerOutputPixel }))) });
    // Where the motion error comes from (npm run bench:tier-motion, not rerun here).
    const motionFile = join(REPO_ROOT, 'validation', 'evidence', 'tier-motion.json');
    if (existsSync(motionFile)) {
      const m = JSON.parse(readFileSync(motionFile, 'utf8'));
      tables.push({ title: `The motion error by part of the path (${m.command}, ${m.generatedAt.slice(0, 10)}; the ${m.tier} tier, and ultra and high over the whole path, on the ${m.fixture} scene, read at frame 120 of the part; box 3×3: both images filtered; vs blurred reference: the reference under a Gaussian of ½ px)`,
        // Reprojection success: pixels whose history was reprojected and kept (accepted, or kept but clipped), of all.
        rows: m.rows.map((r) => { const n = Object.values(r.reasons).reduce((a, b) => a + b, 0), kept = (r.reasons['0'] ?? 0) + (r.reasons['6'] ?? 0);
          return { tier: r.tier ?? m.tier, size: `${r.width}×${r.height}`, path: r.path, variant: r.variant, relRmse: r.relRmse, historyKept: `${((100 * kept) / n).toFixed(1)} %`, clippedPixels: r.reasons['6'] ?? 0, pixels: n,
            relRmseBox3: r.relRmseBox3 ?? null, relRmseVsBlurredReference: r.relRmseVsBlurredReference ?? null }; }) });
    }
    // Where the tiers' route limits come from (npm run bench:tier-routes, not rerun here; the default tier's A/B is rerun above).
    const routesFile = join(REPO_ROOT, 'validation', 'evidence', 'tier-routes.json');
    if (existsSync(routesFile)) {
      const tr = JSON.parse(readFileSync(routesFile, 'utf8')), pct = (x) => `${(100 * x).toFixed(1)} %`;
      tables.push({ title: `temporal.route "auto" per tier (${tr.command}, ${tr.generatedAt.slice(0, 10)}; the blob grid; p50 full ÷ p50 sparse by bound over ${tr.pairs} paired frames, and the error of each route where the full route would be picked, against the same march converged; SwiftShader: relative work)`,
        rows: tr.rows.map((r) => ({ tier: r.tier, size: `${r.width}×${r.height}`, sparse: `${r.sparse.route} 1/${r.sparse.scale}`, crossover: r.crossover, ratios: r.ab.map((a) => `${pct(a.bound)}: ${a.ratio}`).join(', '),
          fullRouteWorst: r.quality.map((q) => `${pct(q.bound)}: ${pct(Math.max(...q.fullFrames1And2And64))}`).join(', '), sparseFrame64: r.quality.map((q) => `${pct(q.bound)}: ${pct(q.sparseFrame64)}`).join(', '), budget: r.budget })) });
    }
    // What the clouds add to an app's frame (npm run bench:marginal, not rerun here).
    const marginalFile = join(REPO_ROOT, 'validation', 'evidence', 'marginal-cost.json');
    if (existsSync(marginalFile)) {
      const mc = JSON.parse(readFileSync(marginalFile, 'utf8'));
      tables.push({ title: `What the clouds add to a host frame, clouds on/off alternated in one run (${mc.command}, ${mc.generatedAt.slice(0, 10)}; SwiftShader ms: relative work)`,
        rows: mc.rows.map((r) => ({ case: r.sweep === 'tier' ? `tier ${r.x}` : `${r.sweep} ${r.x}`, tier: r.tier, size: `${r.width}×${r.height}`, far: r.far, pairs: r.pairs, withCloudsP50: r.withCloudsMs.p50, withoutCloudsP50: r.withoutCloudsMs.p50,
          marginalP50: r.marginalMs.p50, marginalP95: r.marginalMs.p95, marginalNsPerPixel: r.marginalNsPerPixel, fetchesPerOutputPixel: r.fetchesPerOutputPixel })) });
    }
    const images = existsSync(join(REPO_ROOT, 'validation', 'evidence', 'tiers-pareto.png')) ? [{ name: 'tiers-pareto.png', existing: true, caption: bench.plotCaption ?? 'Tiers: error against cost (npm run bench:tiers).' }] : [];
    if (existsSync(marginalFile) && existsSync(join(REPO_ROOT, 'validation', 'evidence', 'marginal-cost.png'))) images.push({ name: 'marginal-cost.png', existing: true, caption: JSON.parse(readFileSync(marginalFile, 'utf8')).plotCaption });
    return { gates, tables, images };
  }
  evidence.plotCaption = images[0].caption;
  return { gates, tables, images, extraFiles: [{ name: 'tiers.json', json: evidence }] };
}
