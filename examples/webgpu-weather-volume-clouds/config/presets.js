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

/** The reference tier: brute force, no approximations. Other tiers spread it. */
const REFERENCE_PRESET = {
  primarySteps: 128,
  lightSteps: 32,
  subpixel: 4,
  offset: 'fixed',
  adaptive: false,
  maxStepStretch: 4,
  emptyDensity: 1e-3,
  earlyExit: false,
  radianceBudget: 1e-4,
  emptySpaceSkipping: 'altitudeIntervals',
  maxLightDistance: 20000,
  approximations: { multipleScattering: false, powder: false, ambient: false },
};

/**
 * Quality presets (the march settings a tier starts from; a config's `march` overrides them field by
 * field). Adding a tier is one entry, e.g.
 * `fast: { ...REFERENCE_PRESET, primarySteps: 64, approximations: { ...REFERENCE_PRESET.approximations, powder: true } }`.
 */
export const QUALITY_PRESETS = deepFreeze({
  reference: { ...REFERENCE_PRESET },
  high: {
    ...REFERENCE_PRESET,
    subpixel: 1, // one ray per pixel: the blue-noise offset plus temporal accumulation replaces 4x4 supersampling
    primarySteps: 96, // adaptive steps stretch over empty air, so fewer are needed for the same in-cloud spacing
    lightSteps: 6, // short sun march: the shadow term is low-frequency and clamped to maxLightDistance
    offset: 'blueNoise', // jittered first sample turns step banding into unstructured, filterable noise
    adaptive: true, // grow steps while density stays below emptyDensity
    earlyExit: true, // stop once the remaining contribution is below radianceBudget
  },
  default: {
    ...REFERENCE_PRESET,
    subpixel: 1, // one ray per pixel, as in high
    primarySteps: 64, // real-time budget: two thirds of high's primary steps
    lightSteps: 4, // real-time budget: the fewest sun steps that still resolve self-shadowing of a layer
    offset: 'blueNoise', // hides the coarser step banding as noise
    adaptive: true, // spend steps inside clouds, not in empty air
    earlyExit: true, // opaque cores end the ray early
  },
});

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

/**
 * Named layers a user recognises; a layer may name one (`{ preset: 'cumulus', coverage: 0.6 }`) and
 * override any field. Altitudes do not overlap, so both can be used together.
 */
export const LAYER_PRESETS = deepFreeze({
  cumulus: {
    ...LAYER_DEFAULTS,
    channel: 'r',
    base: 1000, top: 2400, // fair-weather cumulus: base near the lifted condensation level, ~1.4 km deep
    profile: { rampUp: 0.08, rampDown: 0.5 }, // flat base, rounded tops
    cloudType: 0.9, // cumuliform: coverage carves the shape noise into separate heaps
    shapeScale: 5000, detailScale: 700, // heaps of a few hundred metres to a kilometre
    erosion: 0.55, // wispy bases (erosion is strongest at the base)
    turbulence: { amplitude: 60, scale: 900 }, // ragged edges without moving the heaps
  },
  stratocumulus: {
    ...LAYER_DEFAULTS,
    channel: 'g',
    base: 2600, top: 3100, // a thin sheet above the cumulus layer
    profile: { rampUp: 0.3, rampDown: 0.35 }, // rounded top and base of a shallow sheet
    cloudType: 0.35, // stratiform: coverage thins the sheet rather than cutting it into heaps
    shapeScale: 7000, detailScale: 900, // broad rolls
    erosion: 0.35, // a sheet keeps most of its mass
  },
});

/** Defaults of the macrocell grid (march.macrocells). */
export const MACROCELL_DEFAULTS = deepFreeze({ texelsPerCell: 1, altitudeSlices: 8, windowTexels: 2 });

/** Defaults of the cloud shadow product (shadow). */
export const SHADOW_DEFAULTS = deepFreeze({
  // 128² texels over ±3 km (47 m) and ±12 km; 4 short light steps over the first 300 m carry the
  // detail the product's texels cannot (lesson 06 measures the error against the marched sun).
  mode: 'march', cascades: 2, resolution: 128, slices: 32, extents: [3000, 12000], substeps: 4,
  shortSteps: 4, shortDistance: 300,
  update: 'roundRobin', // one cascade per frame after the first full refresh: the product is amortized, never every texel every frame
});

/** The procedural weather map's default recipe (noise/weatherMap.js). */
export const WEATHER_MAP_RECIPE_DEFAULTS = deepFreeze({ seed: 1, octaves: 4, cellsPerTile: 4, coverage: [0.45, 0.35, 0, 0] });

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
