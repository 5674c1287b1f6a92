// The reference scenes for multiple scattering and sky light: each a render-CLI config (grid density,
// so Mitsuba 3 and our march see the same trilinear voxels) plus the sky model, at column optical
// depths ~2 and ~20, albedo 0.99–1, HG g = 0.8 and a dual lobe. Mitsuba renders them by hand
// (validation/mitsuba/render.py, outputs committed in refs/ with recipe, spp and hash); the gates and
// the fit read the committed images, so `npm test` needs no Python.
//
//   node validation/mitsuba/scenes.js      writes scenes/<id>.json (what render.py reads)
import { readFileSync, writeFileSync, mkdirSync } from 'node:fs';
import { fileURLToPath, pathToFileURL } from 'node:url';
import { dirname, join, relative } from 'node:path';

const HERE = dirname(fileURLToPath(import.meta.url));
const FIXTURES = join(HERE, '..', 'fixtures');

export const DUAL_LOBE = { kind: 'dualLobe', g1: 0.8, g2: -0.3, w1: 0.7, w2: 0.3 };
export const HG = { kind: 'hg', g: 0.8 };

/** Largest vertical column ∫ρ dz (m) of a grid: the optical depth is quoted for it (τ = βt · this). */
export function maxColumn(data, dims, boundsMin, boundsMax) {
  const [nx, ny, nz] = dims, dz = (boundsMax[2] - boundsMin[2]) / nz;
  let best = 0;
  for (let y = 0; y < ny; y++) for (let x = 0; x < nx; x++) {
    let s = 0;
    for (let z = 0; z < nz; z++) s += data[x + nx * (y + ny * z)];
    best = Math.max(best, s * dz);
  }
  return best;
}

const GRIDS = {
  blob: { file: 'blob32.f32', dims: [32, 32, 32], boundsMin: [0, 0, 1000], boundsMax: [1000, 1000, 2000] },
  slab: { file: 'ms-slab.f32', dims: [64, 64, 24], boundsMin: [0, 0, 1000], boundsMax: [4000, 4000, 2200] },
};

const VIEWS = {
  blob: { camera: { position: [-459, -934, 955], target: [450, 520, 1500], up: [0, 0, 1], fovXDeg: 26, width: 40, height: 40, near: 0.1, far: 1e6 },
    sun: [0.45, -0.35, 0.82] },
  'slab-below': { camera: { position: [1500, 1200, 300], target: [3200, 2600, 1600], up: [0, 0, 1], fovXDeg: 60, width: 48, height: 32, near: 0.1, far: 1e6 },
    sun: [0.55, 0.35, 0.76] },
  'slab-above': { camera: { position: [600, 500, 3600], target: [2200, 2100, 1500], up: [0, 0, 1], fovXDeg: 60, width: 48, height: 32, near: 0.1, far: 1e6 },
    sun: [-0.5, 0.3, 0.81] },
};

/** Sky light of a scene: isotropic radiance from the upper hemisphere (W m⁻² sr⁻¹) and a Lambertian ground's albedo. */
const NO_SKY = { radiance: [0, 0, 0], groundAlbedo: 0 };
const SKY = { radiance: [0.25, 0.32, 0.45], groundAlbedo: 0.1 };

/**
 * Radiance of a Lambertian ground of albedo A lit by the unshadowed sun (E, cosine μ0 to the up axis)
 * and the sky: A (E μ0⁺ + π L_sky)/π — the model's lower-hemisphere radiance, given to Mitsuba as is.
 */
export const groundRadiance = (albedo, E, mu0, sky) => sky.map((L, c) => (albedo * (E[c] * Math.max(mu0, 0) + Math.PI * L)) / Math.PI);

/**
 * @typedef {{ id: string, grid: keyof GRIDS, view: keyof VIEWS, tau: number, albedo: number, phase: object, sky: object, role: string }} MsScene
 * @type {MsScene[]}
 */
export const MS_SCENES = [
  { id: 'blob-tau2-hg', grid: 'blob', view: 'blob', tau: 2, albedo: 0.99, phase: HG, sky: NO_SKY, role: 'fit' },
  { id: 'blob-tau20-hg', grid: 'blob', view: 'blob', tau: 20, albedo: 1, phase: HG, sky: NO_SKY, role: 'fit' },
  { id: 'blob-tau20-dual', grid: 'blob', view: 'blob', tau: 20, albedo: 0.99, phase: DUAL_LOBE, sky: NO_SKY, role: 'fit' },
  { id: 'slab-below-tau2-hg', grid: 'slab', view: 'slab-below', tau: 2, albedo: 1, phase: HG, sky: NO_SKY, role: 'fit' },
  { id: 'slab-below-tau20-hg', grid: 'slab', view: 'slab-below', tau: 20, albedo: 0.99, phase: HG, sky: NO_SKY, role: 'fit' },
  { id: 'slab-above-tau20-dual', grid: 'slab', view: 'slab-above', tau: 20, albedo: 1, phase: DUAL_LOBE, sky: NO_SKY, role: 'fit' },
  { id: 'slab-below-tau20-dual', grid: 'slab', view: 'slab-below', tau: 20, albedo: 0.99, phase: DUAL_LOBE, sky: NO_SKY, role: 'holdout' },
  { id: 'blob-tau2-dual', grid: 'blob', view: 'blob', tau: 2, albedo: 1, phase: DUAL_LOBE, sky: NO_SKY, role: 'holdout' },
  { id: 'slab-below-tau20-hg-sky', grid: 'slab', view: 'slab-below', tau: 20, albedo: 0.99, phase: HG, sky: SKY, role: 'sky' },
  { id: 'blob-tau20-hg-sky', grid: 'blob', view: 'blob', tau: 20, albedo: 1, phase: HG, sky: SKY, role: 'sky' },
];

const gridData = (g) => new Float32Array(readFileSync(join(FIXTURES, GRIDS[g].file)).buffer.slice(0));

/** The scene as a render-CLI config (quality "high", converged march numbers; lighting added by the caller). */
export function sceneConfig(scene, { lighting = {}, quality = 'high' } = {}) {
  const g = GRIDS[scene.grid], v = VIEWS[scene.view];
  const betaT = scene.tau / maxColumn(gridData(scene.grid), g.dims, g.boundsMin, g.boundsMax);
  const n = Math.hypot(...v.sun), sun = v.sun.map((x) => x / n);
  const betaS = betaT * scene.albedo, betaA = betaT - betaS;
  return {
    camera: { ...v.camera },
    sun: { directionToSun: sun, irradiance: [3, 3, 3] },
    medium: { density: { kind: 'grid', ...g, file: g.file }, betaS: [betaS, betaS, betaS], betaA: [betaA, betaA, betaA], phase: { ...scene.phase } },
    quality,
    march: { primarySteps: 256, lightSteps: 64, subpixel: 2, offset: 'fixed', adaptive: false, earlyExit: false, emptySpaceSkipping: 'none' },
    lighting,
    background: [0, 0, 0],
    output: { toneMapping: 'agx', exposure: 4 },
  };
}

/** What render.py needs: the config's numbers, the grid path, the sky, the Mitsuba settings. */
export function mitsubaScene(scene) {
  const c = sceneConfig(scene);
  const mu0 = c.sun.directionToSun[2];
  return { id: scene.id, role: scene.role, tau: scene.tau, albedo: scene.albedo, config: c,
    gridPath: relative(HERE, join(FIXTURES, GRIDS[scene.grid].file)),
    sky: { ...scene.sky, groundRadiance: groundRadiance(scene.sky.groundAlbedo, c.sun.irradiance, mu0, scene.sky.radiance) } };
}

if (process.argv[1] && import.meta.url === pathToFileURL(process.argv[1]).href) {
  mkdirSync(join(HERE, 'scenes'), { recursive: true });
  for (const s of MS_SCENES) writeFileSync(join(HERE, 'scenes', `${s.id}.json`), JSON.stringify(mitsubaScene(s), null, 1) + '\n');
  console.log(`wrote ${MS_SCENES.length} scenes to ${join(HERE, 'scenes')}`);
}
