// Presets and defaults, as spreads of one base with a one-line reason per change (in the style of
// @takram/three-clouds). Lengths in metres, coefficients in m⁻¹, irradiance in W m⁻².

/** @template T @param {T} value @returns {T} */
export function deepFreeze(value) {
  if (value !== null && typeof value === 'object' && !ArrayBuffer.isView(value)) {
    for (const key of Object.keys(value)) deepFreeze(/** @type {any} */ (value)[key]);
    Object.freeze(value);
  }
  return value;
}

/**
 * The multiple-scattering octaves and the sky-light constants fitted to Mitsuba 3's full multiple
 * scattering on the reference scenes (`node validation/mitsuba/fit.js`, validation/evidence/ms-fit.json;
 * a unit test keeps these equal to the fit). Approximations: the real-time tiers turn them on.
 */
export const MULTIPLE_SCATTERING_FIT = deepFreeze({ octaves: 6, a: 0.65, b: 0.9375, c: 0.6, escapeWeighted: true, kappa: 2 });
export const SKY_LIGHT_FIT = deepFreeze({ diffusion: 0.002, anisotropy: 1 });
/** Samples of the optical depth straight up and down (sky light and escape-weighted octaves share them). */
export const COLUMN_STEPS = 3;

/** Declared lighting approximations, all off: the reference tier's lighting. */
const SINGLE_SCATTERING = {
  columnSteps: COLUMN_STEPS,
  multipleScattering: { enabled: false, ...MULTIPLE_SCATTERING_FIT },
  powder: { enabled: false, strength: 1 },
  skyLight: { enabled: false, ...SKY_LIGHT_FIT },
};
/** What the real-time tiers light with: the fitted octaves and sky light (their error is lesson 07's table). */
const FITTED_LIGHTING = {
  ...SINGLE_SCATTERING,
  multipleScattering: { ...SINGLE_SCATTERING.multipleScattering, enabled: true }, // single scattering misses most of the light of a thick cloud
  skyLight: { ...SINGLE_SCATTERING.skyLight, enabled: true }, // cloud bases are lit by the sky and the ground, not black
};

/** The reference tier: brute force, no approximations. Other tiers spread it. */
const REFERENCE_PRESET = {
  primarySteps: 128,
  lightSteps: 32,
  subpixel: 4,
  offset: 'fixed', // the sun and column samples follow it unless a tier sets march.lightOffset
  adaptive: false,
  maxStepStretch: 4,
  emptyDensity: 1e-3,
  earlyExit: false,
  radianceBudget: 1e-4,
  thickSteps: 'split',
  maxStepOpticalDepth: 0.1,
  maxSubsteps: 32,
  emptySpaceSkipping: 'altitudeIntervals',
  maxLightDistance: 20000,
  lighting: SINGLE_SCATTERING,
};

/**
 * Quality presets (the march settings a tier starts from; a config's `march` overrides them field by
 * field). Adding a tier is one entry, e.g.
 * `fast: { ...REFERENCE_PRESET, primarySteps: 64, lighting: { ...FITTED_LIGHTING, powder: { enabled: true, strength: 0.5 } } }`.
 */
export const QUALITY_PRESETS = deepFreeze({
  reference: { ...REFERENCE_PRESET },
  ultra: {
    ...REFERENCE_PRESET,
    subpixel: 1, // one ray per pixel, as in high; temporal accumulation replaces supersampling
    primarySteps: 160, // the specification's ultra cap: finer in-cloud spacing than high
    lightSteps: 8, // the specification's ultra light cap
    offset: 'blueNoise', // as high (the sun and column samples jittered too)
    adaptive: true, // as high
    earlyExit: true, // as high
    maxStepOpticalDepth: 0.15, // between reference (0.1) and high (0.2)
    maxSubsteps: 4, // as high
    lighting: { ...FITTED_LIGHTING, columnSteps: 6 }, // six column samples per band: at four the thick view from above sat at 1.5 % (the escape weight and sky light of cloud tops read τ↑ from too few samples); tiers.json's "ultra, 4 column samples per band (earlier default)" rows (lesson 10, "The thick view")
  },
  high: {
    ...REFERENCE_PRESET,
    subpixel: 1, // one ray per pixel: the blue-noise offset plus temporal accumulation replaces 4x4 supersampling
    primarySteps: 96, // adaptive steps stretch over empty air, so fewer are needed for the same in-cloud spacing
    lightSteps: 6, // short sun march: the shadow term is low-frequency and clamped to maxLightDistance
    offset: 'blueNoise', // jittered first sample turns step banding into unstructured, filterable noise; the sun and column samples follow it, so their midpoint bias averages out in history (lesson 10)
    adaptive: true, // grow steps while density stays below emptyDensity
    earlyExit: true, // stop once the remaining contribution is below radianceBudget
    maxStepOpticalDepth: 0.2, // a midpoint source is within 1.3 % up to this step optical depth (sun at 30°)
    maxSubsteps: 4, // early exit ends a ray a few optical depths in, so a thick step needs few substeps
    lighting: { ...FITTED_LIGHTING, columnSteps: 4 }, // the fitted multiple-scattering and sky-light approximations (lesson 07), four column samples per band: at three the thick view sat at 2.7 % (tiers.json's "high, 3 column samples per band (earlier default)" rows, lesson 10)
  },
  default: {
    ...REFERENCE_PRESET,
    subpixel: 1, // one ray per pixel, as in high
    primarySteps: 64, // real-time budget: two thirds of high's primary steps
    lightSteps: 4, // real-time budget: the fewest sun steps that still resolve self-shadowing of a layer
    offset: 'blueNoise', // hides the coarser step banding as noise
    lightOffset: 'fixed', // midpoint sun and column samples: the tier npm run bench:frame measured (tiers.json's jittered row is a candidate, not yet rerun there)
    adaptive: true, // spend steps inside clouds, not in empty air
    earlyExit: true, // opaque cores end the ray early
    maxStepOpticalDepth: 0.25, // a midpoint source is within 2 % up to this step optical depth (sun at 30°)
    maxSubsteps: 4, // as high
    lighting: { ...FITTED_LIGHTING }, // three column samples per band, as high: two were worse on the horizon view (lesson 10's development sweep)
  },
  reduced: {
    ...REFERENCE_PRESET,
    subpixel: 1, // as default
    primarySteps: 32, // the specification's reduced cap: half of default's steps
    lightSteps: 2, // the specification's reduced light cap
    offset: 'blueNoise', // as default
    lightOffset: 'fixed', // as default
    adaptive: true, // as default
    earlyExit: true, // as default
    maxStepOpticalDepth: 0.3, // coarser steps: split from a little above default's threshold
    maxSubsteps: 4, // as default
    lighting: { ...FITTED_LIGHTING, columnSteps: 2 }, // two column samples per band: one was about twice the reduced budget on the horizon view (lesson 10's development sweep)
  },
});

/**
 * The temporal route each tier's clouds() node runs (the specification's tier table: ultra and high
 * march ½ linear, default and reduced ¼); each temporal field the app gives replaces the tier's, the
 * rest stay the tier's (config/rules.js withNodeDefaults). Configs and reference quality keep route "full".
 */
export const TIER_TEMPORAL = deepFreeze({
  reference: { route: 'full' },
  // ½ linear: a pixel of each 2×2 block per frame, 4-frame phase. A fresh sample comes every 4 frames, so history
  // resampled under motion is dropped faster than default's: at 64×36 the count decay over 2 px, not 4, took the bench
  // path 10.9 → 8.6 % in a development run with the Catmull–Rom history (1.5 px: 8.5 %, 1 px: 9.4 %, noisier; with Keys' cubic 8.74 → 7.36 %); tiers.json's "count decay over 4 px (earlier default)" rows (lesson 10)
  // Every tier carries its history with Keys' six-point cubic (TEMPORAL_DEFAULTS.historyFilter; ultra and high shipped it first).
  // The count decay's length is an angle of view, 3.7° (2.01 px at 64×36 and a 60° field of view, 4.03 at 128×72, 8.05 at 256×144):
  // the best length in pixels grows with the image (bench:tier-motion --floor, ultra on the bench path, best of 2 / 4 / 8 px: 2 px at 64×36,
  // 7.36 against 8.74 % for 4 px; 4 px at 128×72, 5.25 → 4.53 %; 8 px at 256×144, 5.12 → 3.32 %), since the clouds' detail
  // keeps its angle while the pixels shrink, and resampling lags detail near the pixel's scale.
  ultra: { route: 'sparse', scale: 2, motionDegrees: 3.7 },
  high: { route: 'sparse', scale: 2, motionDegrees: 3.7 }, // as ultra (bench path 8.86 → 7.57 % for 3.7° (2.01 px) against 4 px at 64×36, tiers.json 2026-12-24; 2 px gave the same)
  // ¼ linear: 16-frame phase; the count decay stays at 4 px: with Keys' cubic, 3.7° (2.01 px at 64×36) gave 12.17 against 12.06 % on
  // the bench path (bench:tier-motion --floor --tier=default, 2026-12-24; with Catmull–Rom 2 px had gained, 14.4 → 13.6 %). "auto": the full route while a box or grid covers < FULL_ROUTE_BOUND_LIMIT of the image (the
  // lesson-10 A/B of this tier: cheaper, and 0.6–3.4 % against 3.6–8.8 % for sparse 64 frames in); a slab sky stays sparse.
  default: { route: 'auto', scale: 4 },
  // "auto" as default, with its own limit: the full route while a box or grid covers < 0.29 of the image (its A/B,
  // temporal/routeSelection.js: 32 steps make the full route cheaper for longer; 0.2–3.5 % against 1.7–8.8 % for sparse 64 frames in).
  reduced: { route: 'auto', scale: 4 },
});

/**
 * The cloud-shadow settings each tier's clouds() node runs (spreads of SHADOW_DEFAULTS; the app's shadow
 * fields replace the tier's field by field, as for TIER_TEMPORAL); configs and reference quality keep the marched sun. "auto": the shadow
 * product where it can be built (slab weather, sun above 0.05), else the march (majorant/selection.js
 * decideShadowMode, logged in sky.lastDecision). Lesson 10 measures why.
 */
// #region lesson-10-tier-shadow
export const TIER_SHADOW = deepFreeze({
  reference: { mode: 'march' }, // reference marches the sun
  // ultra: 8 short steps near the sample, reaching 1200 m (jittered with the light samples), 256² texels (23 m at ±3 km), and a third cascade to 48 km for horizon views (beyond the second the sun is marched in lightSteps); what the finer product and the longer reach buy: tiers.json's "product 128², short steps to 300 m (earlier default)" rows (lesson 10, "The still floor")
  ultra: { mode: 'auto', shortSteps: 8, shortDistance: 1200, resolution: 256, cascades: 3, extents: [3000, 12000, 48000] },
  high: { mode: 'auto', shortDistance: 600, resolution: 256, cascades: 3, extents: [3000, 12000, 48000] }, // the third cascade and 256² as ultra, its 4 short steps reaching 600 m (against the earlier 128², 300 m: tiers.json's rows, lesson 10)
  default: { mode: 'auto' }, // the product as SHADOW_DEFAULTS builds it (128², 32 slices, ±3 and ±12 km) instead of 4 marched sun steps (tiers.json's wrong variant)
  reduced: { mode: 'auto' }, // as default, instead of 2 marched sun steps
});
// #endregion

/** Minimum sub-pixel ray count per axis for the reference tier (4×4 stratified). */
export const REFERENCE_MIN_SUBPIXEL = 4;

/** Layer defaults: every optional layer field. */
export const LAYER_DEFAULTS = deepFreeze({
  profile: { rampUp: 0.15, rampDown: 0.35 },
  cloudType: 0.5,
  coverage: 1,
  precipitation: 0,
  anvilBias: 0,
  densityScale: 1,
  erosion: 0.5,
  motion: { weather: [0, 0], shape: [0, 0, 0], detail: [0, 0, 0], turbulence: [0, 0, 0] },
  turbulence: { amplitude: 0, scale: 500 },
});

/** ∫₀¹ P(ĥ)(1 + precipitation·(1 − ĥ)) dĥ of a layer: its fully covered, unit-shape column per metre of thickness (Simpson, 2000 panels). */
export function profileColumn(L) {
  const sm = (e0, e1, x) => { const t = Math.min(1, Math.max(0, (x - e0) / (e1 - e0))); return t * t * (3 - 2 * t); };
  const up = Math.max(L.profile.rampUp, 1e-4), down = Math.max(L.profile.rampDown, 1e-4);
  const f = (h) => sm(0, up, h) * (1 - sm(1 - down, 1, h)) * (1 + (L.precipitation ?? 0) * (1 - h));
  const n = 2000;
  let s = f(0) + f(1);
  for (let i = 1; i < n; i++) s += (i % 2 ? 4 : 2) * f(i / n);
  return s / (3 * n);
}

/** The extinction (m⁻¹ at ρ = 1) the layer presets' optical depths are declared for: NODE_DEFAULTS' βs + βa. */
export const PRESET_EXTINCTION = 0.04;

/**
 * A preset layer with the densityScale that gives column optical depth τ (fully covered, shape 1) at
 * PRESET_EXTINCTION; another βt scales τ in proportion, as a denser medium should.
 */
const withOpticalDepth = (tau, L) => ({ ...L, densityScale: tau / (PRESET_EXTINCTION * (L.top - L.base) * profileColumn(L)) });

/**
 * Named layers a user recognises, one per cloud type (after the Nubis talks' type × height gradient:
 * a profile, a cloud type, an erosion and a declared column optical depth each). A layer may name one
 * (`{ preset: 'cumulus', coverage: 0.6 }`) and override any field. Each declares its column optical depth
 * βt·∫ρ dh (fully covered, shape 1) at PRESET_EXTINCTION (LAYER_PRESET_OPTICAL_DEPTH; a unit test integrates it).
 */
export const LAYER_PRESET_OPTICAL_DEPTH = deepFreeze({
  stratus: 12, // a grey sheet that still lets some sun through
  stratocumulus: 10, // rolls bright on top and grey below
  cumulus: 40, // optically thick heaps: dark bases, bright sides
  toweringCumulus: 150, // a storm cell hardly lets the sun through
  cirrus: 0.8, // translucent: the sun shines through
});

export const LAYER_PRESETS = deepFreeze({
  stratus: withOpticalDepth(LAYER_PRESET_OPTICAL_DEPTH.stratus, {
    ...LAYER_DEFAULTS,
    channel: 'r',
    base: 400, top: 900, // low, shallow and flat
    profile: { rampUp: 0.25, rampDown: 0.35 }, // a soft base and top, no towers
    cloudType: 0.1, // stratiform: coverage thins the sheet, it does not cut it into heaps
    shapeScale: 9000, detailScale: 1200, // broad, smooth undulations
    erosion: 0.25, // a sheet keeps its mass
    turbulence: { amplitude: 30, scale: 1200 },
  }),
  stratocumulus: withOpticalDepth(LAYER_PRESET_OPTICAL_DEPTH.stratocumulus, {
    ...LAYER_DEFAULTS,
    channel: 'g',
    base: 2600, top: 3100, // a thin sheet above the cumulus layer
    profile: { rampUp: 0.3, rampDown: 0.35 }, // rounded top and base of a shallow sheet
    cloudType: 0.35, // stratiform: coverage thins the sheet rather than cutting it into heaps
    shapeScale: 7000, detailScale: 900, // broad rolls
    erosion: 0.35, // a sheet keeps most of its mass
  }),
  cumulus: withOpticalDepth(LAYER_PRESET_OPTICAL_DEPTH.cumulus, {
    ...LAYER_DEFAULTS,
    channel: 'r',
    base: 1000, top: 2400, // fair-weather cumulus: base near the lifted condensation level, ~1.4 km deep
    profile: { rampUp: 0.08, rampDown: 0.5 }, // flat base, rounded tops
    cloudType: 0.9, // cumuliform: coverage carves the shape noise into separate heaps
    shapeScale: 5000, detailScale: 700, // heaps of a few hundred metres to a kilometre
    erosion: 0.55, // wispy bases (erosion is strongest at the base)
    turbulence: { amplitude: 60, scale: 900 }, // ragged edges without moving the heaps
  }),
  toweringCumulus: withOpticalDepth(LAYER_PRESET_OPTICAL_DEPTH.toweringCumulus, {
    ...LAYER_DEFAULTS,
    channel: 'r',
    base: 900, top: 7000, // deep convection reaching the mid troposphere
    profile: { rampUp: 0.04, rampDown: 0.2 }, // a flat dark base and a broad top
    cloudType: 1, // towers, not sheets
    anvilBias: 0.8, // coverage widens with height: the anvil
    precipitation: 0.3, // appearance-only: denser low down where rain would form
    shapeScale: 9000, detailScale: 900,
    erosion: 0.45,
    turbulence: { amplitude: 120, scale: 1500 }, // boiling edges
  }),
  cirrus: withOpticalDepth(LAYER_PRESET_OPTICAL_DEPTH.cirrus, {
    ...LAYER_DEFAULTS,
    channel: 'b',
    base: 8500, top: 9300, // high and thin (an ice-cloud look; still the same droplet phase function)
    profile: { rampUp: 0.3, rampDown: 0.3 },
    cloudType: 0.15, // streaks and sheets
    shapeScale: 16000, detailScale: 2500, // long, broad filaments
    erosion: 0.8, // mostly wisps
    turbulence: { amplitude: 300, scale: 3000 }, // sheared, fibrous edges
  }),
});

/**
 * Whole skies a user recognises: a `medium.density` for clouds() (spread it, or pass
 * `{ medium: { density: CLOUD_PRESETS.storm } }`). Y-up slab, a 24 km procedural weather tile.
 */
// #region lesson-07-presets
const sky = (coverage, layers, extra = {}) => ({
  kind: 'weather', shell: { kind: 'slab', up: 'y' },
  weatherMap: { procedural: { seed: 1, octaves: 4, cellsPerTile: 4, coverage, ...extra }, size: [128, 128], extent: [24000, 24000] },
  layers, advection: [10, 0, 4],
});
export const CLOUD_PRESETS = deepFreeze({
  cumulus: sky([0.4, 0, 0, 0], [{ preset: 'cumulus', typeChannel: 'a' }], { typeChannel: 'a' }), // fair weather: separate heaps, some flatter than others
  stratocumulus: sky([0.8, 0, 0, 0], [{ preset: 'stratocumulus', channel: 'r', base: 1400, top: 2000 }]), // a broken sheet of rolls
  overcast: sky([1, 0.7, 0, 0], [{ preset: 'stratus', base: 500, top: 1300, opticalDepth: 30 }, { preset: 'stratocumulus', channel: 'g' }]), // a closed grey deck under a second layer
  cirrus: sky([0.15, 0, 0.55, 0], [{ preset: 'cumulus', coverage: 0.7 }, { preset: 'cirrus' }]), // high wisps over a few small heaps
  storm: sky([0.5, 0.9, 0, 0], [{ preset: 'toweringCumulus' }, { preset: 'stratus', channel: 'g', base: 200, top: 800, precipitation: 0.6 }]), // towers with anvils over a low ragged deck
});
// #endregion

/** clouds()'s shape-noise volume edge (texels): 128³ Perlin–Worley (8 MiB r32float); configs and the CLI keep 64³. */
export const NODE_SHAPE_NOISE_SIZE = 128;

/** Defaults of the macrocell grid (march.macrocells). */
export const MACROCELL_DEFAULTS = deepFreeze({ texelsPerCell: 1, altitudeSlices: 8, windowTexels: 2 });

/** Defaults of the cloud shadow product (shadow). */
export const SHADOW_DEFAULTS = deepFreeze({
  // 128² texels over ±3 km (47 m) and ±12 km; 4 short light steps over the first 300 m carry the
  // detail the product's texels cannot (lesson 06 measures the error against the marched sun).
  mode: 'march', cascades: 2, resolution: 128, slices: 32, extents: [3000, 12000], substeps: 4,
  shortSteps: 4, shortDistance: 300,
  update: 'roundRobin', // after the first full refresh at most one cascade per frame, and only one that is out of date: never every texel every frame
  refreshTexels: 0.125, // a cascade may lag the clouds by an eighth of its texel (5.9 m for ±3 km at 128²) before it is rebuilt: measured ≤ 0.5 % of L at the most lag it allows (clouds-node gate shadow-drift-lag-vs-fresh)
});

/**
 * Defaults of the temporal route (lessons 08–09). Configs keep route "full" (every pixel every
 * frame, no history: what the gates compare with the CPU reference); clouds() uses its tier's TIER_TEMPORAL (NODE_TEMPORAL where a tier has none).
 */
export const TEMPORAL_DEFAULTS = deepFreeze({
  route: 'full',
  scale: 4, // ¼ linear: one of every 16 pixels marched per frame (the specification's default tier)
  responseTime: 2, // s: α = 1 − e^{−Δt/τ} per fresh sample (frame-rate independent); ~15 samples deep at ¼ and 60 fps, since one sample of the default march is ~12 % noisy (lesson 08's 16-frame still row)
  clipGamma: 3, // variance-clip box μ ± γσ of the 3×3 current samples that end where the pixel's ray does (widened to their min/max); a tighter box cuts well-averaged history towards single noisy samples (lesson 08's gate table shows γ 1.25 beside it)
  depthTolerance: 0.1, // relative change of the ray's end (scene depth) that marks a disocclusion
  motionPixels: 4, // px: a history's sample count decays as e^{−|Δp|/λ} with the distance it was reprojected (resampling blurs it); motionDegrees (no default; ultra and high: 3.7) gives λ as an angle of view instead
  maxVelocity: 64, // px per frame: a reprojection moving farther is rejected
  driftPixels: 0.25, // px: a layer drifting relative to the air slides the detail inside its outline past the history; its count decays as e^{−|Δp_d|/λ_d} (lesson 08's drift case 16.3 → 12.4 %; 0.5 px 12.9, 0.125 px 12.3: npm run bench:reprojection)
  // Keys' six-point cubic (Keys 1981, §IV; separable 6×6, 36 history loads): it carries detail of a 4-px period at 0.85 of its speed under
  // small shifts, Catmull–Rom (4×4, the earlier default) at 0.64; the bench path at 64×36 (npm run bench:tier-motion -- --floor): default
  // 14.37 → 12.06 %, reduced 14.95 → 12.85 %, ultra 8.54 → 7.36 %; lesson 08's 192×112 fixture 6.48 → 6.06 % (bench:reprojection). "lanczos3" (6×6) measured worse
  // at 192×112 (lesson 08), "cardinal6" (the cardinal cubic spline, 6 taps) worse there, "cardinal8" (8 taps) better than Catmull–Rom there but not than "keys6" (lesson 10)
  historyFilter: 'keys6',
  clipPixels: 'fresh', // clip only the pixels marched this frame ("all": every pixel, the earlier default): a pixel between the samples keeps its history's detail (lesson 08: 7.52 → 6.06 % on the motion path at 192×112)
  pixelJitter: 'auto', // sub-pixel ray position per visit (4×4 stratified, Bayer order) on the sparse route, so history converges to the pixel's area, not its centre
  reprojection: true, // false: same-UV blend (the wrong variant the gates show failing)
  layerMotion: true, // each weather layer's own drift (motion.weather) moves its clouds' history; false: the common advection only (the wrong variant)
  upsample: 'depthAware', // "bilinear": the blind variant the gates show failing at silhouettes
  hostJitter: 'remove', // a host TAA's sub-pixel view offset (TRAANode: camera.setViewOffset with Halton offsets) is taken out of the camera the clouds follow, so their history is not resampled by it every frame ("follow": the wrong variant lesson 09's gates show missing the still budget)
  teleportDistance: 500, // m per frame: the eye moving farther is a camera cut
  cutAngleDeg: 30, // degrees per frame: the view turning farther is a camera cut
  sunJumpDeg: 5, // degrees per frame: the sun moving farther resets history
  timeJump: 10, // s per frame: the cloud clock jumping farther resets history
});
/** The node's fallback temporal section, the sparse route at ¼; a tier's own (TIER_TEMPORAL: default "auto" at ¼) replaces it (reference quality keeps "full"). */
export const NODE_TEMPORAL = deepFreeze({ route: 'sparse', scale: 4 });

/** The procedural weather map's default recipe (noise/weatherMap.js). */
export const WEATHER_MAP_RECIPE_DEFAULTS = deepFreeze({ seed: 1, octaves: 4, cellsPerTile: 4, coverage: [0.45, 0.35, 0, 0], algorithm: 'pw-v2' });

/**
 * What `clouds(depth, camera)` renders when the app gives nothing: three's Y-up world, one cumulus
 * layer over a procedural weather map, a sun 35° up, the real-time default tier.
 */
export const NODE_DEFAULTS = deepFreeze({
  quality: 'default', // real time: the CLI keeps 'reference'
  sun: { directionToSun: [0.5, 0.6, 0.62], irradiance: 3 }, // about 37° above the horizon
  medium: {
    density: {
      kind: 'weather',
      shell: { kind: 'slab', up: 'y' }, // three's default up axis
      weatherMap: { procedural: { ...WEATHER_MAP_RECIPE_DEFAULTS }, size: [128, 128], extent: [24000, 24000] },
      layers: [{ preset: 'cumulus' }],
      advection: [10, 0, 4], // a light breeze (~11 m/s) so the sky drifts as `time` advances
    },
    betaS: 0.04, // cumulus extinction of a few 10⁻² m⁻¹ at ρ = 1
    betaA: 0, // water droplets barely absorb in the visible
    phase: { kind: 'hg', g: 0.6 }, // forward scattering (silver lining); dual lobe is a declared fit
  },
  march: { maxDistance: 100000 }, // sky pixels march at most 100 km
});
