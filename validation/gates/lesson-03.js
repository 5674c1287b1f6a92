// Lesson 03 gates: weather-shaped density on planar and spherical shells against the CPU oracle
// (which samples the GPU-generated noise read back once), far-plane independence, gap skipping,
// and the noise-volume recipe cache.
import { loadConfigFile } from '../fixtures.js';
import { gate, compareWithReference, referenceGates, compareImages, meanCounter, sig, referenceData } from './common.js';
import { renderReferenceParallel } from '../reference/parallel.js';
import { relativeRmse, splitRadianceT } from '../metrics.js';
import { sha256 } from '../bundle.js';
import { validateCloudConfig } from '../../examples/webgpu-weather-volume-clouds/config/index.js';
import { recipeKey, NOISE_BASE_FREQUENCY, SHAPE_CONTRAST } from '../../examples/webgpu-weather-volume-clouds/noise/noiseVolumes.js';
import { checkAssetManifest } from '../../examples/webgpu-weather-volume-clouds/manifest.js';

export const LESSON = '03-weather-density';

const renormalize = (config, patch) => {
  const c = structuredClone(config); patch(c);
  const r = validateCloudConfig(c);
  if (!r.ok) throw new Error(r.errors.map((e) => e.message).join('; '));
  return r.normalized;
};
const steps = (c) => ({ primarySteps: c.march.primarySteps, lightSteps: c.march.lightSteps, subpixel: c.march.subpixel });

export async function runGates({ lab, log }) {
  const gates = [], tables = [], images = [];
  const rows = [];
  // 1. GPU vs CPU on every shell geometry (reference quality; same discretization — the CPU's own
  //    convergence is unit-tested — so this checks the kernel's density, intervals and lighting).
  let below = null;
  for (const name of ['weather-below', 'weather-above', 'weather-horizon', 'weather-sphere-below', 'weather-sphere-inside', 'weather-sphere-above']) {
    log(`  ${name}`);
    const fx = loadConfigFile(`validation/fixtures/${name}.json`);
    const c = await compareWithReference(lab, fx, fx.config, steps(fx.config));
    gates.push(...referenceGates(name, c, { rmse: 0.01, bias: 0.005, label: 'CPU oracle' }));
    rows.push([name, fx.config.medium.density.shell.kind, fx.config.medium.density.layers.length, sig(c.rmse), sig(c.covRmse), Math.round(meanCounter(c.gpu.counters))]);
    if (name === 'weather-below') below = { fx, c };
    if (name === 'weather-below' || name === 'weather-horizon' || name === 'weather-above') {
      images.push({ name: `${LESSON}-${name}.png`, rgba: c.gpu.preview, width: c.gpu.width, height: c.gpu.height, scale: 6,
        caption: `${name}: reference quality, GPU readback (${c.gpu.width}×${c.gpu.height}; shown 6× nearest)` });
    }
  }
  // 1b. Precipitation and anvil bias rendered: GPU vs the CPU oracle with both on, and the oracle
  //     without them must not match the GPU image (so the comparison sees the two terms).
  log('  precipitation + anvil bias (weather-below)');
  {
    const fx = below.fx;
    const wet = renormalize(fx.config, (c) => { for (const L of c.medium.density.layers) { L.precipitation = 0.8; L.anvilBias = 0.7; } });
    const cw = await compareWithReference(lab, fx, wet, steps(wet));
    gates.push(...referenceGates('weather-below-precipitation-anvil', cw, { rmse: 0.01, bias: 0.005, label: 'CPU oracle' }));
    const dry = compareImages(cw.gpu.radiance, below.c.ref);
    gates.push(gate('weather-below-precipitation-anvil-seen', 'relative RMSE of the GPU image with precipitation 0.8 + anvil 0.7 vs the oracle without them (must exceed 0.01)', dry.rmse, 0.01, dry.rmse > 0.01));
    rows.push(['weather-below, precipitation 0.8, anvil 0.7', wet.medium.density.shell.kind, wet.medium.density.layers.length, sig(cw.rmse), sig(cw.covRmse), Math.round(meanCounter(cw.gpu.counters))]);
  }

  // 1c. The planet's shadow across split steps: the sun 1.36° below the camera's horizon puts the
  //     terminator inside the layer (lit above about 1800 m, shadowed below); 8 primary steps split into
  //     at most 4 substeps of optical depth ≤ 1 make the substeps beside it carry a visible share of L.
  //     A substep beside a shadowed one takes its τ☉ slope from its lit side (march/scatteringStep.js);
  //     the CPU that lets the shadowed τ☉ = 0 in ("zero") must be rejected.
  log('  planet shadow across split steps (weather-sphere-above, sun 1.36° below the horizon)');
  {
    const fx = loadConfigFile('validation/fixtures/weather-sphere-above.json');
    const dip = (1.36 * Math.PI) / 180;
    const dusk = renormalize(fx.config, (c) => {
      c.sun.directionToSun = [0.8 * Math.cos(dip), -0.6 * Math.cos(dip), -Math.sin(dip)];
      c.march = { ...c.march, primarySteps: 8, maxStepOpticalDepth: 1, maxSubsteps: 4 };
    });
    const cd = await compareWithReference(lab, fx, dusk, steps(dusk));
    gates.push(...referenceGates('weather-sphere-terminator', cd, { rmse: 0.005, bias: 0.002, label: 'CPU oracle' }));
    const zero = await renderReferenceParallel(dusk, referenceData(fx, cd.gpu), { ...steps(dusk), thick: { blockedNeighbours: 'zero' } });
    const wrong = compareImages(cd.gpu.radiance, zero).rmse;
    gates.push(gate('weather-sphere-terminator-zero-shadow-slope-is-caught', 'relative RMSE of L, GPU vs the CPU whose split-step slope takes a shadowed neighbour\'s τ☉ = 0 (must exceed 0.005)', wrong, 0.005, wrong > 0.005));
    rows.push(['weather-sphere-above, sun 1.36° below the horizon, 8 steps (≤ 4 substeps of τ ≤ 1)', dusk.medium.density.shell.kind, dusk.medium.density.layers.length, sig(cd.rmse), sig(cd.covRmse), Math.round(meanCounter(cd.gpu.counters))]);
  }

  tables.push({ title: 'Weather-shaped density, GPU vs CPU oracle (reference quality)',
    columns: ['fixture', 'shell', 'layers', 'rel. RMSE of L', 'rel. RMSE of 1 − T', 'density fetches / pixel'], rows });

  // 2. Primary cost does not grow with the far plane when the view only crosses a thin layer.
  log('  far-plane independence');
  const far4 = renormalize(below.fx.config, (c) => { c.camera.far = 1e4; });
  const far6 = renormalize(below.fx.config, (c) => { c.camera.far = 1e6; });
  const g4 = await lab.render(far4, below.fx.weatherMap), g6 = await lab.render(far6, below.fx.weatherMap);
  const f4 = meanCounter(g4.counters), f6 = meanCounter(g6.counters);
  const farDelta = Math.abs(f6 - f4) / f4;
  const farImage = relativeRmse(splitRadianceT(g6.radiance).L, splitRadianceT(g4.radiance).L);
  gates.push(gate('far-1e4-vs-1e6-fetches', '|Δ densityFetchesPerPixel| / value, far 1e4 m vs 1e6 m', farDelta, 0.05, farDelta <= 0.05));
  gates.push(gate('far-1e4-vs-1e6-image', 'relative RMSE of L, far 1e4 m vs 1e6 m', farImage, 1e-3, farImage <= 1e-3));
  tables.push({ title: 'Far-plane independence (weather-below)', columns: ['far (m)', 'density fetches / pixel'], rows: [[1e4, sig(f4)], [1e6, sig(f6)]] });

  // 3. Gap skipping between layers: at an equal step budget, marching only the occupied bands
  //    puts every step inside cloud; marching one spanning band wastes steps in the gap.
  log('  altitude-interval skipping (two layers)');
  const hz = loadConfigFile('validation/fixtures/weather-horizon.json');
  const cheap = (mode) => renormalize(hz.config, (c) => { c.quality = 'high'; c.march = { primarySteps: 48, lightSteps: 8, subpixel: 1, offset: 'fixed', adaptive: false, earlyExit: false, emptySpaceSkipping: mode }; });
  const converged = renormalize(hz.config, (c) => { c.quality = 'high'; c.march = { primarySteps: 1024, lightSteps: 8, subpixel: 1, offset: 'fixed', adaptive: false, earlyExit: false }; });
  const gIv = await lab.render(cheap('altitudeIntervals'), hz.weatherMap, { readNoise: true });
  const gNone = await lab.render(cheap('none'), hz.weatherMap);
  const ref = await renderReferenceParallel(converged, { weatherMap: hz.weatherMap, shape: gIv.shape, detail: gIv.detail }, steps(converged));
  const eIv = compareImages(gIv.radiance, ref).rmse, eNone = compareImages(gNone.radiance, ref).rmse;
  gates.push(gate('gap-skipping-lowers-error', 'rel. RMSE vs converged CPU with altitudeIntervals ÷ with none (48 steps; must be < 1)', eIv / eNone, 1, eIv < eNone));
  tables.push({ title: 'Skipping the gap between two layers (weather-horizon, 48 primary steps, 1 sub-pixel ray; reference: CPU 1024 steps)',
    columns: ['emptySpaceSkipping', 'rel. RMSE vs converged', 'density fetches / pixel'],
    rows: [['altitudeIntervals', sig(eIv), Math.round(meanCounter(gIv.counters))], ['none', sig(eNone), Math.round(meanCounter(gNone.counters))]] });

  // 4. Generated noise: deterministic, regenerated only when its recipe changes, recorded in a manifest.
  log('  noise volumes');
  const again = await lab.render(below.fx.config, below.fx.weatherMap, { readNoise: true });
  gates.push(gate('noise-cached-same-recipe', 'noise volumes regenerated for an unchanged recipe', again.noiseGenerations, 0, again.noiseGenerations === 0));
  // Determinism: drop the cache so both volumes are generated again from the same recipe, and compare.
  const fresh = await lab.render(below.fx.config, below.fx.weatherMap, { readNoise: true, freshNoise: true });
  const h1 = { shape: sha256(new Uint8Array(below.c.gpu.shape.buffer)), detail: sha256(new Uint8Array(below.c.gpu.detail.buffer)) };
  const h2 = { shape: sha256(new Uint8Array(fresh.shape.buffer)), detail: sha256(new Uint8Array(fresh.detail.buffer)) };
  gates.push(gate('noise-deterministic', 'readback hashes differing between the first generation and a fresh regeneration (2 volumes regenerated)',
    (h1.shape !== h2.shape) + (h1.detail !== h2.detail), 0, fresh.noiseGenerations === 2 && h1.shape === h2.shape && h1.detail === h2.detail));
  const reseeded = renormalize(below.fx.config, (c) => { c.medium.density.noise.shape.seed = 18; });
  const gSeed = await lab.render(reseeded, below.fx.weatherMap, { readNoise: true });
  const changed = sha256(new Uint8Array(gSeed.shape.buffer)) !== h1.shape;
  gates.push(gate('noise-regenerated-on-recipe-change', 'volumes regenerated after changing the shape seed (must be exactly 1)', gSeed.noiseGenerations, 1, gSeed.noiseGenerations === 1 && changed));
  // The same comparison must reject a render whose noise differs from what the oracle sampled.
  const wrongNoise = compareImages(gSeed.radiance, below.c.ref).rmse;
  gates.push(gate('weather-wrong-noise-is-caught', 'rel. RMSE of a render with another shape seed vs the oracle (must exceed 0.01)', wrongNoise, 0.01, wrongNoise > 0.01));
  const n = below.fx.config.medium.density.noise;
  const manifest = { schemaVersion: 1, assets: [['shape', n.shape, h1.shape, `Perlin–Worley fBm, contrast window ${SHAPE_CONTRAST.join('–')}`], ['detail', n.detail, h1.detail, 'inverted Worley fBm']]
    .map(([kind, r, hash, what]) => ({ id: `${kind}-noise`, file: `generated on the GPU by noise/noiseVolumes.js (${recipeKey({ kind, ...r })})`,
      recipe: `${recipeKey({ kind, ...r })}; ${what}; base frequency ${NOISE_BASE_FREQUENCY[kind]} cells per tile`, seed: r.seed, dims: [r.size, r.size, r.size],
      format: 'r32float', type: 'float32-le', channels: { r: `${kind} noise in [0, 1]` }, layout: 'x fastest, then y, then z', wrap: 'repeat', filter: 'linear', mipmaps: 'none',
      bytes: 4 * r.size ** 3, sha256: hash, adapter: lab.adapter.description || lab.adapter.architecture || 'unknown' })) };
  const mc = checkAssetManifest(manifest);
  gates.push(gate('noise-manifest-valid', 'asset-manifest errors for the generated volumes', mc.errors.length, 0, mc.ok, mc.errors.map((e) => e.message).join(' | ') || undefined));
  return { gates, tables, images, bundles: [], extraFiles: [{ name: 'noise-manifest.json', json: manifest }] };
}
