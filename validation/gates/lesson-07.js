// Lesson 07 gates: what single scattering misses. The fitted multiple-scattering and sky-light
// approximations on the GPU against Mitsuba 3's full multiple scattering (committed references,
// validation/mitsuba/), single scattering failing the same gate; the sky term's exact limits (black
// sky = sun only, empty scene = background) and GPU = CPU for it; cloud types (type channel, anvil,
// precipitation) GPU = CPU with wrong variants failing; and the gallery of sky presets.
import { existsSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { loadConfigFile, loadConfigObject } from '../fixtures.js';
import { gate, compareWithReference, referenceGates, referenceData, compareImages, sig } from './common.js';
import { splitRadianceT } from '../metrics.js';
import { sha256 } from '../bundle.js';
import { renderReferenceParallel } from '../reference/parallel.js';
import { REPO_ROOT } from '../harness.js';
import { validateCloudConfig } from '../../examples/webgpu-weather-volume-clouds/config/index.js';
import { CLOUD_PRESETS } from '../../examples/webgpu-weather-volume-clouds/config/presets.js';
import { MS_SCENES, sceneConfig, mitsubaScene } from '../mitsuba/scenes.js';
import { loadReference, compareToReference } from '../mitsuba/fit.js';

export const LESSON = '07-multiple-scattering';
/** Margins over the fitted (CPU, converged) error that the GPU may show before the gate fails. */
export const MS_MARGIN = { relRmse: 0.02, flux: 0.02 };
/** Converged march for the lighting-model comparison (the tiers' own discretization is not this gate's). */
const CONVERGED = { primarySteps: 128, lightSteps: 48, subpixel: 2, offset: 'fixed', adaptive: false, earlyExit: false, emptySpaceSkipping: 'none' };
const FIT = join(REPO_ROOT, 'validation', 'evidence', 'ms-fit.json');

const normalized = (raw, baseDir) => {
  const r = validateCloudConfig(raw, { baseDir });
  if (!r.ok) throw new Error(r.errors.map((e) => e.message).join('; '));
  return r.normalized;
};
const rgbOf = (radianceT) => { const n = radianceT.length / 4, o = new Float64Array(3 * n); for (let i = 0; i < n; i++) for (let c = 0; c < 3; c++) o[3 * i + c] = radianceT[4 * i + c]; return o; };

/** A Mitsuba scene as a GPU config: fitted lighting (or single scattering), the scene's sky, converged steps. */
function msConfig(scene, fitted) {
  const raw = sceneConfig(scene, { quality: 'high', lighting: fitted
    ? { columnSteps: 16, multipleScattering: { enabled: true }, skyLight: { enabled: scene.role === 'sky' } }
    : { multipleScattering: { enabled: false }, skyLight: { enabled: false } } });
  raw.march = { ...CONVERGED };
  if (scene.role === 'sky') raw.sky = { radiance: scene.sky.radiance, groundRadiance: mitsubaScene(scene).sky.groundRadiance };
  return loadConfigObject(raw, join(REPO_ROOT, 'validation', 'fixtures'), scene.id);
}

async function mitsubaGates(lab, log, gates, tables) {
  const fit = JSON.parse(readFileSync(FIT, 'utf8'));
  const rows = [];
  let singlePasses = 0, singleTried = 0;
  for (const scene of MS_SCENES) {
    let ref;
    try { ref = loadReference(scene.id); } catch (e) {
      gates.push(gate(`mitsuba-${scene.id}-reference`, 'committed Mitsuba reference present and rendered from this scene', 1, 0, false, e.message)); continue;
    }
    const fitted = fit.scenes.find((s) => s.id === scene.id)?.fitted;
    if (!fitted) { gates.push(gate(`mitsuba-${scene.id}-fit`, 'scene is in validation/evidence/ms-fit.json (re-run node validation/mitsuba/fit.js)', 1, 0, false)); continue; }
    log(`  ${scene.id}`);
    const fx = msConfig(scene, true), single = msConfig(scene, false);
    const g = await lab.render(fx.config, fx.grid), gs = await lab.render(single.config, single.grid);
    const ours = compareToReference(rgbOf(g.radiance), ref), ss = compareToReference(rgbOf(gs.radiance), ref);
    const tRmse = fitted.relRmse + MS_MARGIN.relRmse, tFlux = Math.abs(fitted.fluxBias) + MS_MARGIN.flux;
    gates.push(gate(`mitsuba-${scene.id}-rmse`, `relative RMSE of L, GPU (fitted approximations) vs Mitsuba full multiple scattering (MC noise removed; limit = the fit's ${sig(fitted.relRmse)} + ${MS_MARGIN.relRmse})`, ours.relRmse, +tRmse.toFixed(4), ours.relRmse <= tRmse));
    gates.push(gate(`mitsuba-${scene.id}-flux`, `|flux bias|, GPU vs Mitsuba (limit = the fit's ${sig(Math.abs(fitted.fluxBias))} + ${MS_MARGIN.flux})`, Math.abs(ours.fluxBias), +tFlux.toFixed(4), Math.abs(ours.fluxBias) <= tFlux));
    gates.push(gate(`mitsuba-${scene.id}-gpu-errors`, 'WebGPU validation errors', g.errors.length + gs.errors.length, 0, g.errors.length + gs.errors.length === 0));
    // Calibration: our single scattering against Mitsuba's (max_depth 2) — the conventions (units,
    // phase orientation, sun, camera) agree before any approximation is compared.
    // (Sky scenes: Mitsuba's max_depth 2 includes single-scattered sky light, which we do not march; not a calibration.)
    let cal = null;
    if (scene.role !== 'sky') try { cal = compareToReference(rgbOf(gs.radiance), loadReference(scene.id, '.single')); } catch { cal = null; }
    if (scene.role === 'sky') { /* no calibration row */ } else if (cal) gates.push(gate(`mitsuba-${scene.id}-single-calibration`, 'relative RMSE of L, GPU single scattering vs Mitsuba max_depth 2 (MC noise removed)', cal.relRmse, 0.02, cal.relRmse <= 0.02 && Math.abs(cal.fluxBias) <= 0.01, `flux ${sig(100 * cal.fluxBias)} % (threshold ±1 %)`));
    else gates.push(gate(`mitsuba-${scene.id}-single-calibration`, 'committed single-scattering reference present and current', 1, 0, false));
    const singleOk = ss.relRmse <= tRmse && Math.abs(ss.fluxBias) <= tFlux;
    if (scene.role !== 'sky') { singleTried++; if (singleOk) singlePasses++; }
    rows.push([scene.id, scene.role, scene.tau, scene.albedo, scene.phase.kind === 'hg' ? `HG ${scene.phase.g}` : 'dual lobe', ref.meta.spp, sig(ref.meta.relStdErr), cal ? sig(cal.relRmse) : '—',
      sig(ss.relRmse), `${sig(100 * ss.fluxBias)} %`, sig(ours.relRmse), `${sig(100 * ours.fluxBias)} %`, sig(fitted.relRmse), `${ours.excludedPixels} of ${ref.rgb.length / 3}`]);
  }
  gates.push(gate('mitsuba-single-scattering-fails', `scenes (no sky) on which single scattering alone passes the same gate (of ${singleTried})`, singlePasses, 0, singlePasses === 0 && singleTried > 0));
  tables.push({ title: 'Against Mitsuba 3 full multiple scattering (volpath, max_depth −1): relative RMSE and flux bias of L, Monte Carlo noise of the reference removed',
    columns: ['scene', 'role', 'column τ', 'albedo', 'phase', 'Mitsuba spp', 'reference rel. std. error', 'calibration: single vs Mitsuba single, rel. RMSE', 'single scattering rel. RMSE', 'single flux', 'fitted (GPU) rel. RMSE', 'fitted flux', 'fitted (CPU fit) rel. RMSE', 'pixels left out (reference noise-dominated)'], rows });
  const o = fit.octaves;
  tables.push({ title: 'The fitted constants (node validation/mitsuba/fit.js, validation/evidence/ms-fit.json)', columns: ['term', 'value'],
    rows: [['octaves N, a, b, c', `${o.octaves}, ${o.a}, ${o.b}, ${o.c}`], ['escape weighting κ', o.kappa], ['energy: worst slab F_out/F_in over the grid and phases', sig(o.energy)],
      ['sky light: form, k, γ', fit.sky ? `${fit.sky.form}, ${fit.sky.diffusion}, ${fit.sky.anisotropy}` : '—']] });
}

async function skyGates(lab, log, gates, tables) {
  const fx = loadConfigFile('validation/fixtures/weather-below.json');
  const tier = (patch) => {
    const c = structuredClone(fx.raw);
    c.quality = 'high';
    c.march = { primarySteps: 64, lightSteps: 16, subpixel: 1, offset: 'fixed', adaptive: false, earlyExit: false };
    patch(c);
    return normalized(c, join(REPO_ROOT, 'validation', 'fixtures'));
  };
  const SKY = { radiance: [0.25, 0.32, 0.45], groundAlbedo: 0.1 };
  log('  sky term limits');
  const sunOnly = await lab.render(tier((c) => { c.lighting = { skyLight: { enabled: false } }; }), fx.weatherMap, { readNoise: true });
  const black = await lab.render(tier((c) => { c.lighting = { skyLight: { enabled: true } }; c.sky = { radiance: [0, 0, 0], groundAlbedo: 0 }; }), fx.weatherMap);
  const tiny = await lab.render(tier((c) => { c.lighting = { skyLight: { enabled: true } }; c.sky = { radiance: [1e-3, 1e-3, 1e-3], groundAlbedo: 0 }; }), fx.weatherMap);
  const hash = (g) => sha256(new Uint8Array(g.radiance.buffer, g.radiance.byteOffset, g.radiance.byteLength));
  const same = hash(black) === hash(sunOnly), tinyDiffers = hash(tiny) !== hash(sunOnly);
  gates.push(gate('sky-black-is-sun-only', 'black sky and ground with sky light compiled vs sky light off (0 = bit-identical readback)', same ? 0 : 1, 0, same));
  gates.push(gate('sky-black-wrong-variant', 'a sky of 1e-3 W m⁻² sr⁻¹ changes the readback (1 = differs; shows the bit test can fail)', tinyDiffers ? 1 : 0, 1, tinyDiffers));
  // An empty scene under a constant sky: no cloud, so L = 0 and T = 1 exactly (the composite is the background).
  const empty = await lab.render(tier((c) => { c.lighting = { skyLight: { enabled: true } }; c.sky = SKY; c.medium.density.layers.forEach((l) => { l.coverage = 0; }); }), fx.weatherMap);
  let off = 0;
  const E = splitRadianceT(empty.radiance);
  for (let i = 0; i < E.T.length; i++) if (E.T[i] !== 1 || E.L[3 * i] !== 0 || E.L[3 * i + 1] !== 0 || E.L[3 * i + 2] !== 0) off++;
  gates.push(gate('sky-empty-scene-is-background', 'pixels with L ≠ 0 or T ≠ 1 under a constant sky with zero coverage', off, 0, off === 0));
  // GPU vs CPU with the sky term (same approximations on both), and a wrong CPU variant.
  log('  sky term GPU vs CPU');
  const withSky = tier((c) => { c.lighting = { skyLight: { enabled: true } }; c.sky = SKY; });
  const cpuSteps = { primarySteps: 128, lightSteps: 32, subpixel: 1 };   // the same single ray per pixel as the GPU tier
  const cmp = await compareWithReference(lab, fx, withSky, cpuSteps);
  gates.push(...referenceGates('weather-below-sky', cmp, { rmse: 0.01, bias: 0.005, label: 'CPU with the same sky term' }));
  const wrong = structuredClone(withSky); wrong.lighting.skyLight.anisotropy = 0;
  const refWrong = await renderReferenceParallel(wrong, referenceData(fx, cmp.gpu), cpuSteps);
  const w = compareImages(cmp.gpu.radiance, refWrong);
  gates.push(gate('weather-below-sky-wrong-variant', 'relative RMSE of L, GPU vs CPU with the sky phase moment dropped (γ = 0); must exceed 0.01', w.rmse, 0.01, w.rmse > 0.01));
  const sunFlux = splitRadianceT(sunOnly.radiance).L.reduce((a, b) => a + b, 0), skyFlux = cmp.L.reduce((a, b) => a + b, 0);
  tables.push({ title: 'Sky and ground light on weather-below (high tier, 64 steps, fixed offset)', columns: ['variant', 'mean L', 'vs sun only'],
    rows: [['sun only', sig(sunFlux / cmp.L.length), '—'], ['sun + sky (0.25, 0.32, 0.45) W m⁻² sr⁻¹ + ground albedo 0.1', sig(skyFlux / cmp.L.length), `${sig(100 * (skyFlux / sunFlux - 1))} %`]] });
  return { sunOnly };
}

async function typeGates(lab, log, gates) {
  log('  cloud types (storm fixture)');
  const fx = loadConfigFile('validation/fixtures/weather-storm.json');
  // The density model is under test: the same steps on both sides (a 150-optical-depth tower is far from
  // converged at any real-time step count; lesson 10 treats that), single scattering, one ray per pixel.
  const steps = { primarySteps: 256, lightSteps: 64, subpixel: 1 };
  const raw = structuredClone(fx.raw);
  raw.quality = 'high'; raw.march = { ...steps, offset: 'fixed', adaptive: false, earlyExit: false };
  raw.lighting = { multipleScattering: { enabled: false }, skyLight: { enabled: false } };
  const config = normalized(raw, join(REPO_ROOT, 'validation', 'fixtures'));
  const c = await compareWithReference(lab, fx, config, steps);
  gates.push(...referenceGates('weather-storm', c));
  let covered = 0; for (const t of c.T) if (t < 0.9) covered++;
  gates.push(gate('weather-storm-has-clouds', 'pixels with T < 0.9 (the fixture must show cloud)', covered, 50, covered >= 50));
  const variants = [['no-type-channel', (d) => { const l = d.layers.find((x) => x.typeChannel); delete l.typeChannel; l.cloudType = 1; }], ['no-anvil', (d) => { d.layers.forEach((l) => { l.anvilBias = 0; }); }],
    ['no-precipitation', (d) => { d.layers.forEach((l) => { l.precipitation = 0; }); }]];
  for (const [id, edit] of variants) {
    const wrong = structuredClone(config); edit(wrong.medium.density);
    const ref = await renderReferenceParallel(wrong, referenceData(fx, c.gpu), steps);
    const w = compareImages(c.gpu.radiance, ref);
    gates.push(gate(`weather-storm-wrong-${id}`, `relative RMSE of L, GPU vs CPU ${id.replace(/-/g, ' ')}; must exceed 0.005`, w.rmse, 0.005, w.rmse > 0.005));
  }
}

/** The gallery: the sky presets at the default tier, as clouds() renders them (over a flat sky colour). */
async function gallery(lab, log, images, gates) {
  const view = (position, target) => ({ position, target, up: [0, 1, 0], fovXDeg: 75, width: 128, height: 72, near: 1, far: 60000 });
  const shots = [
    ['cumulus-ground', 'cumulus from the ground', 'cumulus', view([0, 20, 0], [3000, 1500, -5000]), [0.45, 0.55, -0.7]],
    ['cumulus-above', 'cumulus from above (3.5 km)', 'cumulus', view([0, 3500, 0], [3000, 1200, -5000]), [0.45, 0.55, -0.7]],
    ['cumulus-low-sun', 'cumulus at low sun (6°)', 'cumulus', view([0, 20, 0], [3000, 1500, -5000]), [0.2, 0.105, -0.97]],
    ['overcast', 'overcast', 'overcast', view([0, 20, 0], [3000, 1500, -5000]), [0.45, 0.55, -0.7]],
    ['storm', 'storm', 'storm', view([0, 20, 0], [5000, 2500, -8000]), [0.45, 0.55, -0.7]],
  ];
  for (const [id, caption, preset, camera, sunDir] of shots) {
    log(`  gallery ${id}`);
    const n = Math.hypot(...sunDir), d = structuredClone(CLOUD_PRESETS[preset]);
    d.noise = { shape: { size: 64 }, detail: { size: 32 } };
    const raw = { camera, sun: { directionToSun: sunDir.map((x) => x / n), irradiance: [3, 3, 3] }, sky: { radiance: [0.25, 0.32, 0.45], groundAlbedo: 0.1 },
      medium: { density: d, betaS: 0.04, betaA: 0, phase: { kind: 'hg', g: 0.6 } }, quality: 'default', output: { toneMapping: 'agx', exposure: 1.5 }, background: [0.25, 0.32, 0.45] };
    const fx = loadConfigObject(raw, join(REPO_ROOT, 'validation', 'fixtures'), id);
    const g = await lab.render(fx.config, fx.weatherMap);
    const st = splitRadianceT(g.radiance);
    let bad = 0; for (const v of g.radiance) if (!Number.isFinite(v)) bad++;
    gates.push(gate(`gallery-${id}-finite`, 'NaN + Inf texels', bad, 0, bad === 0 && g.errors.length === 0));
    images.push({ name: `${LESSON}-${id}.png`, rgba: g.preview, width: g.width, height: g.height, scale: 4, caption: `${caption} (default tier, CLOUD_PRESETS.${preset}, ${g.width}×${g.height})` });
    void st;
  }
}

export async function runGates({ lab, log }) {
  const gates = [], tables = [], images = [];
  if (!existsSync(FIT)) gates.push(gate('ms-fit-present', 'validation/evidence/ms-fit.json exists (node validation/mitsuba/fit.js)', 1, 0, false));
  else await mitsubaGates(lab, log, gates, tables);
  await skyGates(lab, log, gates, tables);
  await typeGates(lab, log, gates);
  await gallery(lab, log, images, gates);
  return { gates, tables, images, bundles: [] };
}
