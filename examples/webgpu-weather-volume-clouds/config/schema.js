// The structural half of the cloud config as a JSON Schema (draft 2020-12): types, ranges, enums,
// required keys, unknown keys and static defaults. `npm run schema` writes it to
// cloud-config.schema.json (for editors: "$schema" in a config file gives completion and checks) and
// compiles it with ajv into structure.generated.js (a standalone validator, so the package needs no
// ajv at run time). Cross-field physics rules stay hand-written in rules.js.
//
// Annotations: `x-kind` says which typed error code a failure maps to (structure.js), `x-why` is the
// parenthetical the message adds. Units: metres, m⁻¹, W m⁻², degrees, seconds.
import { QUALITY_PRESETS, LAYER_PRESETS, LAYER_DEFAULTS, SHADOW_DEFAULTS, MACROCELL_DEFAULTS, WEATHER_MAP_RECIPE_DEFAULTS, MULTIPLE_SCATTERING_FIT, SKY_LIGHT_FIT, COLUMN_STEPS, TEMPORAL_DEFAULTS } from './presets.js';

export const LIMITS = Object.freeze({
  maxImageSize: 4096, maxGridDim: 1024, primarySteps: [1, 4096], lightSteps: [1, 1024], maxSubsteps: 256, subpixel: [1, 16],
  parallelEpsilon: 1e-6, fovRelativeTolerance: 1e-9, weightsSumTolerance: 1e-6, maxWeatherMapSize: 4096, maxLayers: 4,
  maxRelativeMotion: 50, maxAdvection: 200, bandMergeTolerance: 1e-9, noiseSize: [8, 256], noiseOctaves: [1, 6],
  maxSeed: 2 ** 31 - 1, multipleScatteringOctaves: [1, 8], maxStepStretch: [1, 16], maxCoverageScale: 10,
});

export const TONE_MAPPINGS = Object.freeze(['agx', 'aces', 'neutral', 'none']);
export const DENSITY_KINDS = Object.freeze(['grid', 'box', 'weather']);
export const PHASE_KINDS = Object.freeze(['hg', 'isotropic', 'dualLobe', 'cornetteShanks']);
export const SHELL_KINDS = Object.freeze(['slab', 'sphere']);
export const WEATHER_CHANNELS = Object.freeze(['r', 'g', 'b', 'a']);

const finite = (why = '', extra = {}) => ({ type: 'number', 'x-kind': 'finite', 'x-why': why, ...extra });
const nonNegative = (why = '', extra = {}) => ({ type: 'number', minimum: 0, 'x-kind': 'nonNegative', 'x-why': why, ...extra });
const positive = (why = '', extra = {}) => ({ type: 'number', exclusiveMinimum: 0, 'x-kind': 'positive', 'x-why': why, ...extra });
const positiveLength = (why, extra = {}) => ({ type: 'number', exclusiveMinimum: 0, 'x-kind': 'positiveLength', 'x-why': why, ...extra });
const positiveInteger = (max, extra = {}) => ({ type: 'integer', minimum: 1, maximum: max, 'x-kind': 'positiveInteger', ...extra });
const integer = (lo, hi, extra = {}) => ({ type: 'integer', minimum: lo, ...(hi === undefined ? {} : { maximum: hi }), 'x-kind': 'integer', ...extra });
const closed = (lo, hi, why = '', extra = {}) => ({ type: 'number', minimum: lo, maximum: hi, 'x-kind': 'interval', 'x-why': why, ...extra });
const open = (lo, hi, why = '', extra = {}) => ({ type: 'number', exclusiveMinimum: lo, exclusiveMaximum: hi, 'x-kind': 'interval', 'x-why': why, ...extra });
const halfOpen = (why, extra = {}) => ({ type: 'number', exclusiveMinimum: 0, maximum: 1, 'x-kind': 'interval', 'x-why': why, ...extra });
const bool = (dflt, description) => ({ type: 'boolean', default: dflt, description });
const oneOfValues = (values, extra = {}) => ({ enum: [...values], 'x-kind': 'enum', ...extra });
const vec = (n, items, what, extra = {}) => ({ type: 'array', items, minItems: n, maxItems: n, 'x-kind': 'vector', 'x-what': what, ...extra });
const finiteVec = (n, what, extra = {}) => vec(n, finite(), what ?? `an array of ${n} finite numbers`, extra);
const velocity = (n, extra = {}) => vec(n, finite(' (m/s)'), `an array of ${n} finite numbers (m/s)`, extra);
const rgb = (description, extra = {}) => ({ type: ['number', 'array'], minimum: 0, items: nonNegative(), minItems: 3, maxItems: 3,
  'x-kind': 'rgb', 'x-what': 'a finite number >= 0 or an [r, g, b] array of them', description, ...extra });
const object = (properties, required = [], extra = {}) => ({ type: 'object', additionalProperties: false, properties, required, ...extra });
const tagged = (kind, properties, required = []) => object({ kind: { const: kind }, ...properties }, ['kind', ...required]);
const union = (branches, description) => ({ type: 'object', properties: { kind: { type: 'string', 'x-kind': 'enum' } }, required: ['kind'],
  discriminator: { propertyName: 'kind' }, oneOf: branches, description });

const camera = object({
  position: finiteVec(3, null, { description: 'Eye position (m).' }),
  target: finiteVec(3, null, { description: 'Point looked at (m).' }),
  up: finiteVec(3, null, { default: [0, 0, 1], description: 'Up vector (need not be unit length).' }),
  fovXDeg: open(0, 180, ' (horizontal field of view in degrees)'),
  fovYDeg: open(0, 180, ' (vertical field of view in degrees)'),
  width: positiveInteger(LIMITS.maxImageSize), height: positiveInteger(LIMITS.maxImageSize),
  near: positive('', { description: 'Near plane (m); rays start there.' }), far: positive('', { description: 'Far plane (m); rays end there.' }),
}, ['position', 'target', 'width', 'height', 'near', 'far'], { description: 'Pinhole camera of the render CLI (the clouds() node reads the app\'s three camera instead). Exactly one of fovXDeg / fovYDeg.' });

const sun = object({
  directionToSun: finiteVec(3, null, { description: 'Direction towards the sun (normalized).' }),
  irradiance: rgb('Collimated solar irradiance E normal to the beam (W m⁻²).'),
}, ['directionToSun', 'irradiance']);

const sky = object({
  radiance: rgb('Isotropic sky radiance over the upper hemisphere (W m⁻² sr⁻¹).', { default: 0 }),
  groundAlbedo: closed(0, 1, ' (Lambertian ground under the clouds, lit by the unshadowed sun and sky)', { default: 0 }),
  groundRadiance: rgb('Instead of groundAlbedo: the lower hemisphere\'s radiance (W m⁻² sr⁻¹).'),
}, [], { description: 'Sky and ground light, read by lighting.skyLight (clouds() also takes a THREE.HemisphereLight: radiance = colour × intensity / π).' });

const bounds = { boundsMin: finiteVec(3), boundsMax: finiteVec(3) };
const file = (description) => ({ type: 'string', 'x-kind': 'path', description });

const motion = object({
  weather: velocity(2, { default: [0, 0], description: 'Weather-map drift relative to the common advection (m/s, map u/v).' }),
  shape: velocity(3, { default: [0, 0, 0] }), detail: velocity(3, { default: [0, 0, 0] }), turbulence: velocity(3, { default: [0, 0, 0] }),
}, [], { description: 'Bounded relative motion (|v| <= 50 m/s) on top of the common advection.' });

const layerProperties = {
  preset: oneOfValues(Object.keys(LAYER_PRESETS), { description: 'A named layer whose fields this layer overrides.' }),
  index: integer(0, undefined, { description: 'Position among the layers (default: array position).' }),
  channel: oneOfValues(WEATHER_CHANNELS, { 'x-why': " (the weather-map channel holding this layer's coverage)" }),
  base: nonNegative(' (m, altitude of the layer base)'), top: finite(' (m, altitude of the layer top)'),
  profile: object({ rampUp: closed(0, 1, ' (fraction of the layer thickness)', { default: LAYER_DEFAULTS.profile.rampUp }),
    rampDown: closed(0, 1, ' (fraction of the layer thickness)', { default: LAYER_DEFAULTS.profile.rampDown }) }),
  cloudType: closed(0, 1, ' (0 stratiform ... 1 cumuliform)', { default: LAYER_DEFAULTS.cloudType }),
  typeChannel: oneOfValues(WEATHER_CHANNELS, { 'x-why': ' (a weather-map channel holding the cloud type per texel, instead of cloudType)' }),
  coverage: closed(0, 1, ' (multiplier of the weather channel)', { default: LAYER_DEFAULTS.coverage }),
  precipitation: closed(0, 1, '', { default: 0, description: 'Appearance-only density bias towards the base (no physical emission).' }),
  anvilBias: closed(0, 1, '', { default: 0 }),
  densityScale: positive('', { default: 1, description: 'ρ multiplier of the layer.' }),
  opticalDepth: positive(' (column optical depth at unit coverage and shape)', { description: 'Instead of densityScale: the vertical optical depth βt·∫ρ dh of a fully covered column (shape 1); densityScale is derived from it and the medium.' }),
  shapeScale: positiveLength(' (m, period of the shape noise)'), detailScale: positiveLength(' (m, period of the detail noise)'),
  erosion: closed(0, 1, ' (how much detail noise erodes the shape)', { default: LAYER_DEFAULTS.erosion }),
  motion,
  turbulence: object({ amplitude: nonNegative(' (m)', { default: 0, description: 'Largest displacement of the shape/detail lookups (m).' }),
    scale: positiveLength(' (m, period of the turbulence field)', { default: LAYER_DEFAULTS.turbulence.scale }) }),
};
/** Layer fields a layer must give unless it names a preset (which supplies them). */
export const LAYER_REQUIRED = Object.freeze(['channel', 'base', 'top', 'shapeScale', 'detailScale']);
const layer = object(layerProperties, [], { description: 'One weather layer: its own altitude, profile, coverage channel, noise and motion.',
  if: { properties: { preset: false } }, then: { required: [...LAYER_REQUIRED] } });

const noiseOctave = (d) => object({ size: integer(LIMITS.noiseSize[0], LIMITS.noiseSize[1], { default: d.size, description: 'Texels per edge (power of two).' }),
  seed: integer(0, LIMITS.maxSeed, { default: d.seed }), octaves: integer(LIMITS.noiseOctaves[0], LIMITS.noiseOctaves[1], { default: d.octaves }) });

const weatherMap = object({
  file: file('Little-endian float32 RGBA map (nx·ny·4 floats, x fastest), relative to the config file.'),
  procedural: object({ seed: integer(0, LIMITS.maxSeed, { default: WEATHER_MAP_RECIPE_DEFAULTS.seed }),
    octaves: integer(1, 6, { default: WEATHER_MAP_RECIPE_DEFAULTS.octaves }), cellsPerTile: integer(1, 64, { default: WEATHER_MAP_RECIPE_DEFAULTS.cellsPerTile }),
    coverage: vec(4, closed(0, 1), 'an array of 4 fractions in [0, 1] (covered share of the map per channel)', { default: [...WEATHER_MAP_RECIPE_DEFAULTS.coverage] }),
    typeChannel: oneOfValues(WEATHER_CHANNELS, { 'x-why': ' (the channel generated as a cloud-type field instead of coverage)' }),
    algorithm: oneOfValues(['pw-v2', 'fbm-v1'], { default: 'pw-v2', description: 'pw-v2: Perlin–Worley coverage; fbm-v1: value-noise fBm (older fixtures).' }) },
  [], { description: 'Generate the map in the library (noise/weatherMap.js): tileable Perlin–Worley coverage per channel, optionally a cloud-type channel.' }),
  data: { type: 'object', 'x-kind': 'runtime', description: 'clouds() only: a Float32Array of nx·ny·4 coverages in [0, 1].' },
  texture: { type: 'object', 'x-kind': 'runtime', description: 'clouds() only: an rgba float THREE.Texture the app owns.' },
  size: vec(2, positiveInteger(LIMITS.maxWeatherMapSize), `an array of 2 positive integers <= ${LIMITS.maxWeatherMapSize} ([nx, ny] texels)`),
  format: oneOfValues(['rgba32float'], { default: 'rgba32float', 'x-why': ' (only rgba32float is supported: four little-endian float32 channels per texel)' }),
  origin: finiteVec(2, "an array of 2 finite numbers (m, world position of texel (0, 0)'s corner)", { default: [0, 0] }),
  extent: vec(2, positive(), 'an array of 2 finite numbers > 0 (m per tile; the map repeats)'),
}, ['size', 'extent'], { description: 'Exactly one source: file, procedural, data or texture.' });

const density = union([
  tagged('grid', { file: file('Little-endian float32 volume (x fastest), relative to the config file.'),
    data: { type: 'object', 'x-kind': 'runtime', description: 'clouds() only: a Float32Array of dims[0]·dims[1]·dims[2] densities (x fastest).' },
    dims: vec(3, positiveInteger(LIMITS.maxGridDim), `an array of 3 positive integers <= ${LIMITS.maxGridDim}`), ...bounds }, ['dims', 'boundsMin', 'boundsMax']),
  tagged('box', { value: nonNegative('', { default: 1 }), ...bounds }, ['boundsMin', 'boundsMax']),
  tagged('weather', {
    shell: union([tagged('slab', { up: oneOfValues(['z', 'y'], { default: 'z' }) }),
      tagged('sphere', { planetRadius: positive(' (m)'), planetCenter: finiteVec(3, null, { description: 'Default: the surface at the origin, [0, 0, −R] (up z) or [0, −R, 0] (up y).' }),
        up: oneOfValues(['z', 'y'], { default: 'z', description: 'The world axis the weather map is projected along (z: onto x-y; y: onto x-z).' }) }, ['planetRadius'])],
    'Slab (planar, Z-up or Y-up) or planet sphere. Default { kind: "slab", up: "z" } (clouds(): up "y").'),
    weatherMap,
    layers: { type: 'array', items: layer, minItems: 1, maxItems: LIMITS.maxLayers, 'x-kind': 'layers' },
    advection: velocity(3, { default: [0, 0, 0], description: 'Common macro advection of every layer (m/s, |v| <= 200).' }),
    time: nonNegative(' (s)', { default: 0 }),
    coverageScale: closed(0, LIMITS.maxCoverageScale, ' (multiplier of every layer\'s coverage)', { default: 1 }),
    noise: object({ shape: noiseOctave({ size: 64, seed: 17, octaves: 3 }), detail: noiseOctave({ size: 32, seed: 29, octaves: 3 }) },
      [], { description: 'Generated Perlin–Worley shape and Worley detail volumes. Shape size default 64 (render CLI), 128 for clouds().' }),
    bands: { type: 'array', items: finiteVec(2), 'x-kind': 'vector', 'x-what': 'an array of [base, top] pairs', description: 'Derived (recomputed); accepted so normalized output re-validates.' },
  }, ['weatherMap', 'layers']),
], 'Density ρ (dimensionless): σs = ρ·βs, σa = ρ·βa.');

const phase = union([tagged('hg', { g: open(-1, 1, ' (Henyey-Greenstein asymmetry)') }, ['g']), tagged('isotropic', {}),
  tagged('dualLobe', { g1: open(0, 1, ' (forward lobe)'), g2: open(-1, 0, ' (backward lobe)'), w1: nonNegative(), w2: nonNegative() }, ['g1', 'g2', 'w1', 'w2']),
  tagged('cornetteShanks', { g: open(-1, 1, ' (Cornette-Shanks asymmetry)') }, ['g'])], 'Phase function (sr⁻¹), normalized.');

const medium = object({ density, betaS: rgb('Scattering coefficient at ρ = 1 (m⁻¹).'), betaA: rgb('Absorption coefficient at ρ = 1 (m⁻¹).'), phase },
  ['density', 'betaS', 'betaA']);

const lighting = object({
  columnSteps: integer(1, 16, { default: COLUMN_STEPS, description: 'Samples of the optical depth straight up and straight down (sky light and escape-weighted octaves).' }),
  multipleScattering: object({ enabled: bool(false, 'Octave multiple-scattering approximation (refused in reference quality).'),
    octaves: integer(1, 8, { default: MULTIPLE_SCATTERING_FIT.octaves }), a: halfOpen(' (extinction factor per octave)', { default: MULTIPLE_SCATTERING_FIT.a }),
    b: halfOpen(' (scattering factor per octave)', { default: MULTIPLE_SCATTERING_FIT.b }), c: closed(0, 1, ' (phase asymmetry factor per octave)', { default: MULTIPLE_SCATTERING_FIT.c }),
    escapeWeighted: bool(MULTIPLE_SCATTERING_FIT.escapeWeighted, 'Weight octave i by P^i, P = (1 − e^{−κτ↑})(1 − e^{−κτ↓}) (false: classic octaves).'),
    kappa: positive(' (κ of the escape weighting, per unit vertical optical depth)', { default: MULTIPLE_SCATTERING_FIT.kappa }) }),
  powder: object({ enabled: bool(false, 'Powder darkening approximation (refused in reference quality).'),
    strength: closed(0, 1, ' (blend weight of the powder term)', { default: 1 }) }),
  skyLight: object({ enabled: bool(false, 'Sky and ground light approximation (refused in reference quality).'),
    diffusion: positive(' (k of the diffuse transmission 1/(1 + kτ))', { default: SKY_LIGHT_FIT.diffusion }),
    anisotropy: closed(0, 1, ' (share of the phase asymmetry the hemispheric light keeps)', { default: SKY_LIGHT_FIT.anisotropy }) }),
}, [], { description: 'Declared lighting approximations, refused in reference quality; the real-time tiers turn on the fitted ones (lesson 07).' });

const shadow = object({
  mode: oneOfValues(['march', 'map', 'auto'], { default: SHADOW_DEFAULTS.mode, description: '"march": sun rays marched per sample; "map": the cloud shadow product; "auto" (the clouds() node\'s real-time tiers): the product where it can be built (slab weather, sun above 0.05), else the march, decided by the node and logged in sky.lastDecision.' }),
  cascades: integer(1, 4, { default: SHADOW_DEFAULTS.cascades }), resolution: integer(8, 2048, { default: SHADOW_DEFAULTS.resolution, description: 'Texels per cascade side (power of two).' }),
  slices: integer(2, 256, { default: SHADOW_DEFAULTS.slices }), extents: { type: 'array', items: positive(), 'x-kind': 'vector', 'x-what': 'an array of cascade half-widths in metres', default: [...SHADOW_DEFAULTS.extents] },
  substeps: integer(1, 16, { default: SHADOW_DEFAULTS.substeps }), shortSteps: integer(0, 8, { default: SHADOW_DEFAULTS.shortSteps }),
  shortDistance: positive(' (m)', { default: SHADOW_DEFAULTS.shortDistance }),
  update: oneOfValues(['all', 'roundRobin'], { default: SHADOW_DEFAULTS.update, description: 'Cadence: every cascade per frame, or after the first full refresh at most one per frame, and only one that is out of date (refreshTexels).' }),
  refreshTexels: nonNegative(' (texels of the cascade)', { default: SHADOW_DEFAULTS.refreshTexels, description: 'roundRobin refreshes a cascade once the clouds or the sun\'s footprint moved it by more than this many of its texels (0: whenever anything moved).' }),
});

const march = object({
  primarySteps: positiveInteger(LIMITS.primarySteps[1]), lightSteps: positiveInteger(LIMITS.lightSteps[1]), subpixel: positiveInteger(LIMITS.subpixel[1]),
  offset: oneOfValues(['fixed', 'blueNoise']),
  lightOffset: oneOfValues(['fixed', 'blueNoise'], { description: 'Where the sun and column samples sit in their intervals: "fixed" at the midpoints; "blueNoise" at a per-pixel offset advanced every frame by its own sequence, so temporal accumulation averages their bias out (lesson 10, "Jittered light samples"). Default: as march.offset (the default and reduced tiers keep "fixed").' }),
  frameIndex: integer(0, Number.MAX_SAFE_INTEGER, { default: 0 }),
  adaptive: { type: 'boolean' }, maxStepStretch: closed(LIMITS.maxStepStretch[0], LIMITS.maxStepStretch[1], ' (largest step as a multiple of the base step)'),
  emptyDensity: nonNegative(), earlyExit: { type: 'boolean' }, radianceBudget: positive(),
  thickSteps: oneOfValues(['split', 'splitAtSample', 'splitEnds', 'midpoint'], { description: '"split": a step whose density at its centre makes it thicker than maxStepOpticalDepth is split into substeps, each with its own density sample and sun march, the sun optical depth linear across each substep (lesson 01; lesson 04, "The split step under jitter" and "Which steps split"); wrong variants, for teaching: "splitAtSample", the same split decided at the jittered sample (the average over offsets runs low where a step straddles a cloud\'s edge); "splitEnds", decided at the sample with the sun marched only at the step\'s two fixed ends and one line over the whole step, whose departure from a curved sun optical depth is about m² larger (both one-signed, so a jittered average keeps either); "midpoint", one source per step.' }),
  maxStepOpticalDepth: positive(' (optical depth σt·h above which a step is split)'),
  maxSubsteps: integer(2, LIMITS.maxSubsteps, { description: 'Most substeps one split step takes; at least 2, as a substep takes the slope of the sun optical depth from its neighbours (one source per step is thickSteps "midpoint").' }),
  emptySpaceSkipping: oneOfValues(['altitudeIntervals', 'macrocells', 'none', 'auto'], { description: '"auto": the clouds() node picks macrocells or altitude intervals from the occupied-cell fraction of the weather map (majorant/selection.js) and logs why in sky.lastDecision.' }), maxLightDistance: positive(' (m)'),
  maxDistance: positive(' (m)', { description: 'Farthest a ray marches where no geometry is drawn (default: camera.far for configs, 100 km for clouds()).' }),
  macrocells: object({ texelsPerCell: integer(1, 64, { default: MACROCELL_DEFAULTS.texelsPerCell }), altitudeSlices: integer(1, 64, { default: MACROCELL_DEFAULTS.altitudeSlices }),
    windowTexels: positive(' (weather-map texels the fastest layer may travel before the grid is rebuilt)', { default: MACROCELL_DEFAULTS.windowTexels }) }),
}, [], { description: 'March settings; every field defaults to the quality preset.' });

const T = TEMPORAL_DEFAULTS;
const temporal = object({
  route: oneOfValues(['full', 'reduced', 'sparse', 'auto'], { default: T.route, description: '"full": every pixel every frame, no history; "reduced": a 1/scale grid upsampled by depth each frame, no history; "sparse": one jittered pixel of each scale×scale block per frame, full-resolution history with reprojection; "auto" (clouds() node): "full" while the clouds\' projected bound covers less of the image than the tier\'s measured limit (TIER_ROUTE_BOUND_LIMITS: default 0.16, reduced 0.29; ultra and high 0, always "sparse"), else "sparse", decided every frame and logged in sky.lastDecision.temporalRoute (temporal/routeSelection.js).' }),
  scale: oneOfValues([2, 4], { default: T.scale, description: 'Linear divisor of the marched grid (2: ¼ of the pixels, 4: 1/16).' }),
  responseTime: positive(' (s, the history time constant τ of α = 1 − e^{−Δt/τ})', { default: T.responseTime }),
  clipGamma: nonNegative(' (width of the variance-clip box in standard deviations)', { default: T.clipGamma }),
  depthTolerance: positive(' (relative change of the ray end that is a disocclusion)', { default: T.depthTolerance }),
  maxVelocity: positive(' (pixels per frame)', { default: T.maxVelocity }),
  driftPixels: closed(1e-6, 1e6, ' (pixels: how far the noise inside a weather layer slides against its outline before a history\'s sample count decays by e; the layer\'s map (motion.weather) carries the outline, the air plus motion.shape or motion.detail the noise; no slide, no decay)', { default: T.driftPixels }),
  motionPixels: positive(' (pixels: the reprojection distance over which a history\'s sample count decays by e; not with motionDegrees, and left out of the normalized params when that is given)', { default: T.motionPixels }),
  motionDegrees: open(0, 180, ' (degrees of view: the same decay length as an angle, turned into pixels every frame with the camera\'s focal length, so it grows with the image; given, it replaces motionPixels, and giving both is an error; no default, the ultra and high tiers set 3.7)'),
  historyFilter: oneOfValues(['catmullRom', 'lanczos3', 'keys6', 'cardinal6', 'cardinal8'], { default: T.historyFilter, description: 'How the reprojected history is resampled: "catmullRom" 4×4 taps, "lanczos3" 6×6 taps (sharper per resample, 2.25× the history loads), "keys6" 6×6 taps (Keys\' third-order cubic: exact speed for smooth content, no gain at any frequency), "cardinal6" 6×6 taps (the cardinal cubic spline, linear exact), "cardinal8" 8×8 taps (the cardinal cubic spline, cubic exact, 4× the history loads).' }),
  clipPixels: oneOfValues(['all', 'fresh'], { default: T.clipPixels, description: 'Which pixels the variance clip applies to: "all", or "fresh" (only the pixels marched this frame, whose own sample is evidence).' }),
  pixelJitter: oneOfValues(['auto', 'stratified', 'centre'], { default: T.pixelJitter, description: 'Where one ray per pixel goes: "stratified" one of 4×4 sub-pixel cell centres per visit of the pixel (Bayer order), so accumulated frames converge to the pixel\'s area average (the reference tier\'s 4×4 rule); "centre" the pixel centre; "auto" stratified on the sparse route (which has history), centre otherwise.' }),
  layerMotion: bool(T.layerMotion, 'Reproject each weather layer\'s clouds with its own drift relative to the air (motion.weather) on top of the common advection; false uses the advection only (a wrong variant, for teaching).'),
  reprojection: bool(T.reprojection, 'Reproject history along the cloud\'s own motion; false blends the same UV (a wrong variant, for teaching).'),
  upsample: oneOfValues(['depthAware', 'bilinear'], { default: T.upsample, description: '"bilinear" ignores scene depth (a wrong variant, for teaching).' }),
  hostJitter: oneOfValues(['remove', 'follow'], { default: T.hostJitter, description: 'A host TAA\'s jitter (a whole-frame view offset under one pixel, as three\'s TRAANode sets with camera.setViewOffset): "remove" follows the camera without it, so a still camera keeps a still cloud history; "follow" marches and reprojects with it (a wrong variant, for teaching: the history is resampled by the jitter every frame). A view offset over a part of a larger frame is always followed.' }),
  teleportDistance: positive(' (m per frame)', { default: T.teleportDistance }), cutAngleDeg: open(0, 180, ' (degrees per frame)', { default: T.cutAngleDeg }),
  sunJumpDeg: open(0, 180, ' (degrees per frame)', { default: T.sunJumpDeg }), timeJump: positive(' (s per frame)', { default: T.timeJump }),
}, [], { description: 'Temporal reconstruction (lessons 08–09): which pixels are marched per frame and how history is reprojected and rejected.' });

const output = object({ toneMapping: oneOfValues(TONE_MAPPINGS, { default: 'agx' }), exposure: positive('', { default: 1 }) },
  [], { description: 'Render CLI only: the tone map and exposure of its preview (the clouds() node never tone-maps).' });

const debug = object({ counters: bool(false, 'Compile the per-pixel cost counters (cloudCounters).'),
  occupiedSkipCheck: bool(false, 'Count occupied samples a macrocell skip jumped over (needs counters; must stay 0).') });

const SECTIONS = { camera, sun, sky, medium, lighting, shadow, march, temporal, output, debug };
const CLI_ONLY = ['camera', 'output', 'background'];
const rootProperties = (section) => ({ $schema: { type: 'string' }, $comment: { type: 'string' }, camera: section('camera'), sun: section('sun'), sky: section('sky'), medium: section('medium'),
  lighting: section('lighting'), shadow: section('shadow'), quality: oneOfValues(Object.keys(QUALITY_PRESETS)), march: section('march'), temporal: section('temporal'),
  output: section('output'), background: rgb('Render CLI only: linear radiance behind the clouds.'), debug: section('debug') });
const paramsOnly = (props) => Object.fromEntries(Object.entries(props).filter(([k]) => !CLI_ONLY.includes(k)));
const inline = (name) => SECTIONS[name];
const header = (id, title) => ({ $schema: 'https://json-schema.org/draft/2020-12/schema', $id: `https://webgpu-volumetric-clouds.invalid/${id}.schema.json`, title });

/** The render-CLI config (camera required), self-contained: what editors read. */
export const CONFIG_SCHEMA = { ...header('cloud-config', 'Volumetric cloud config (render CLI)'), ...object(rootProperties(inline), ['camera', 'sun', 'medium']) };

/** The clouds() node's params: the same without camera, output and background (the app owns those); every section optional. */
export const PARAMS_SCHEMA = { ...header('cloud-params', 'Volumetric cloud params (clouds() node)'), ...object(paramsOnly(rootProperties(inline))) };

/**
 * The same two schemas for compilation: sections are separate schemas ($id `cloud-<section>`) that both
 * roots reference, so the generated validator holds each section once. Error schemaPaths then read
 * `cloud-<section>/properties/…` or `config/…`, resolved by `schemaAt()`.
 */
export function compilationSchemas() {
  const ref = (name) => ({ $ref: `cloud-${name}` });
  return {
    sections: Object.entries(SECTIONS).map(([name, schema]) => ({ $id: `cloud-${name}`, ...schema })),
    config: { $id: 'config', ...object(rootProperties(ref), ['camera', 'sun', 'medium']) },
    params: { $id: 'params', ...object(paramsOnly(rootProperties(ref))) },
  };
}

/**
 * The schema node an ajv error's schemaPath points at, or null. The standalone validator reports
 * paths relative to the schema function that failed: a section's (`cloud-<section>`, found from
 * the first segment of the instance path) or the root's.
 */
export function schemaAt(schemaPath, root, instancePath) {
  const s = compilationSchemas(), section = instancePath.split('/')[1];
  let node = section in SECTIONS ? s.sections.find((x) => x.$id === `cloud-${section}`) : s[root];
  for (const seg of schemaPath.replace(/^#\/?/, '').split('/').filter(Boolean)) {
    if (node == null) return null;
    node = node[seg.replace(/~1/g, '/').replace(/~0/g, '~')];
  }
  return node ?? null;
}
