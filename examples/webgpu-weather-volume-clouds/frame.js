// One frame of the cloud system, explicit about order and ownership:
//   1. host scene → hostTarget (linear HalfFloat colour + float32 depth)      owner: CloudFrame
//   2. CloudMarchNode.updateBefore → compute march → cloudRadiance            owner: the march node
//   3. RenderPipeline: scene·T + L → renderOutput() (tone map + sRGB, once)   owner: the pipeline
import { readTexture } from './readback.js';
import {
  Scene, Color, LinearSRGBColorSpace, RenderTarget, DepthTexture, HalfFloatType, FloatType, RenderPipeline, PerspectiveCamera, Vector3,
  NearestFilter, AgXToneMapping, ACESFilmicToneMapping, NeutralToneMapping, NoToneMapping, SRGBColorSpace,
} from 'three/webgpu';
import { texture, screenUV, renderOutput } from 'three/tsl';
import { CloudMarchNode, createDensityTexture, createWeatherMapTexture, createBlueNoiseTexture } from './march/CloudMarchNode.js';
import { NoiseVolumeCache } from './noise/noiseVolumes.js';
import { MacrocellGrid } from './accel/MacrocellGrid.js';
import { CloudShadowMap } from './shadow/CloudShadowMap.js';
import { weatherDensityNode } from './medium/weatherDensityNode.js';
import { uniform } from 'three/tsl';
import { voidAndCluster, BLUE_NOISE_RECIPE } from './noise/blueNoise.js';

/** One noise cache per renderer: volumes are regenerated only when their recipe changes. */
const noiseCaches = new WeakMap();
export function noiseCacheFor(renderer) {
  let c = noiseCaches.get(renderer);
  if (!c) { c = new NoiseVolumeCache(); noiseCaches.set(renderer, c); }
  return c;
}

/** Drop a renderer's noise cache (its volumes are disposed); the next frame regenerates from the recipe. */
export function resetNoiseCache(renderer) {
  noiseCaches.get(renderer)?.dispose();
  noiseCaches.delete(renderer);
}

let blueNoiseValues = null;
/** The project's blue-noise tile (void-and-cluster, BLUE_NOISE_RECIPE), generated once per page. */
export function blueNoiseTile() {
  blueNoiseValues ??= voidAndCluster(BLUE_NOISE_RECIPE.size, { seed: BLUE_NOISE_RECIPE.seed, sigma: BLUE_NOISE_RECIPE.sigma });
  return { values: blueNoiseValues, size: BLUE_NOISE_RECIPE.size };
}
import { compositeCloudOverScene } from './composite/cloudComposite.js';

export const TONE_MAPPINGS = { agx: AgXToneMapping, aces: ACESFilmicToneMapping, neutral: NeutralToneMapping, none: NoToneMapping };

/** A three camera matching the config's pinhole model (camera-model.js). */
export function createConfigCamera(cam) {
  const camera = new PerspectiveCamera(cam.fovYDeg, cam.width / cam.height, cam.near, cam.far);
  camera.up.fromArray(cam.up);
  camera.position.fromArray(cam.position);
  camera.lookAt(new Vector3().fromArray(cam.target));
  camera.updateMatrixWorld();
  return camera;
}

export class CloudFrame {
  /**
   * @param {import('three/webgpu').WebGPURenderer} renderer initialized, capability-checked
   * @param {object} config normalized config
   * @param {{ scene: import('three/webgpu').Scene, densityData?: Float32Array }} options
   */
  constructor(renderer, config, { scene, densityData = null, weatherMapData = null, debugSkipped = false }) {
    const { width, height } = config.camera;
    this.renderer = renderer; this.config = config; this.scene = scene;
    this.camera = createConfigCamera(config.camera);
    this.hostTarget = new RenderTarget(width, height, { type: HalfFloatType, depthBuffer: true });
    this.hostTarget.texture.minFilter = this.hostTarget.texture.magFilter = NearestFilter;
    this.hostTarget.depthTexture = new DepthTexture(width, height, FloatType);   // depth32float
    const dens = config.medium.density;
    /** Textures this frame created (and disposes); noise volumes belong to the per-renderer cache. */
    this.ownedTextures = [];
    const textures = {};
    if (dens.kind === 'grid') this.ownedTextures.push(textures.density = createDensityTexture(densityData, dens.dims));
    if (dens.kind === 'weather') {
      this.ownedTextures.push(textures.weatherMap = createWeatherMapTexture(weatherMapData, dens.weatherMap.size));
      const cache = noiseCacheFor(renderer);
      textures.shape = cache.get(renderer, { kind: 'shape', ...dens.noise.shape }).texture;
      textures.detail = cache.get(renderer, { kind: 'detail', ...dens.noise.detail }).texture;
    }
    if (config.march.offset === 'blueNoise') {
      const bn = blueNoiseTile();
      this.ownedTextures.push(textures.blueNoise = createBlueNoiseTexture(bn.values, bn.size));
    }
    /** Lesson 05: conservative macrocells, rebuilt (on the GPU) whenever the weather state changes. */
    this.macrocells = config.march.emptySpaceSkipping === 'macrocells' ? new MacrocellGrid(dens, config.march, textures.weatherMap) : null;
    if (this.macrocells) textures.macrocells = this.macrocells.texture;
    this.textures = textures;
    /** Lesson 06: the cloud shadow product, marched by its own kernel on its own cadence. */
    this.shadow = dens.kind === 'weather' && config.shadow.mode === 'map'
      ? new CloudShadowMap(config, weatherDensityNode(dens, textures, { time: uniform(dens.time) }).sample) : null;
    this.march = new CloudMarchNode({ config, textures, sceneDepth: this.hostTarget.depthTexture,
      macrocellLayout: this.macrocells?.layout ?? null, debugSkipped, shadowMap: this.shadow });
    this.pipeline = new RenderPipeline(renderer);
    this.pipeline.outputColorTransform = false;          // renderOutput() below is the single output transform
    const composite = compositeCloudOverScene(texture(this.hostTarget.texture, screenUV), this.march);
    this.pipeline.outputNode = renderOutput(composite, TONE_MAPPINGS[config.output.toneMapping], SRGBColorSpace);
    renderer.toneMappingExposure = config.output.exposure;
  }

  /** Step 1 alone: the host scene into hostTarget (colour + depth the march reads), and the
   *  acceleration/lighting products the march reads, each on its own cadence. */
  renderHost() {
    const r = this.renderer, previous = r.getRenderTarget();
    this.shadow?.update(r);                     // before the host pass: scene receivers sample it
    r.setRenderTarget(this.hostTarget);
    r.render(this.scene, this.camera);
    r.setRenderTarget(previous);
    this.macrocells?.update(r, this.config.medium.density);
  }

  /** Render the host scene, march the clouds and composite into `target` (null = canvas). */
  render(target = null) {
    const r = this.renderer;
    this.renderHost();
    r.setRenderTarget(target);
    this.pipeline.render();
    r.setRenderTarget(null);
  }

  /** Re-run only the march for another frame index (the blue-noise offset); the host pass is unchanged. */
  marchFrame(frameIndex) {
    this.march.uniforms.frameIndex.value = frameIndex;
    this.renderer.compute(this.march.marchKernel);
  }

  dispose() {
    this.hostTarget.dispose(); this.march.dispose(); this.macrocells?.dispose(); this.shadow?.dispose(); for (const t of this.ownedTextures) t.dispose(); this.pipeline.dispose();
  }
}

/**
 * Render one config through a CloudFrame into a float target and read everything back:
 * `radiance` (rgba: L.rgb, T), `preview` (the tone-mapped composite), `counters` (density fetches per
 * pixel), `probes`, and `frames` (radiance for each extra frame index, when asked).
 * @param {import('three/webgpu').WebGPURenderer} renderer
 * @param {object} config normalized config
 * @param {{ scene?: import('three/webgpu').Scene, densityData?: Float32Array, weatherMapData?: Float32Array,
 *   frames?: number[], keep?: boolean, debugSkipped?: boolean }} [options] keep: return the live CloudFrame
 *   (caller disposes it); debugSkipped: compile the check that counts occupied samples a macrocell skip jumped over
 */
export async function renderAndRead(renderer, config, options = {}) {
  const { width, height } = config.camera;
  renderer.setSize(width, height, false);
  const scene = options.scene ?? new Scene();
  if (!options.scene) scene.background = new Color().setRGB(...config.background, LinearSRGBColorSpace);
  const frame = new CloudFrame(renderer, config, { scene, densityData: options.densityData, weatherMapData: options.weatherMapData, debugSkipped: options.debugSkipped });
  const out = new RenderTarget(width, height, { type: FloatType, depthBuffer: false });
  await new Promise((r) => requestAnimationFrame(r));          // FRAME-update nodes run once per animation frame
  frame.render(out);
  const radiance = await readTexture(renderer, frame.march.radianceTarget, width, height);
  const preview = await readTexture(renderer, out.texture, width, height);
  const cnt = await readTexture(renderer, frame.march.counterTarget, width, height);
  const n = width * height, counters = new Float32Array(n), probes = new Float32Array(n), occupiedSkipped = new Float32Array(n), skipped = new Float32Array(n);
  for (let i = 0; i < n; i++) { counters[i] = cnt[4 * i]; probes[i] = cnt[4 * i + 1]; occupiedSkipped[i] = cnt[4 * i + 2]; skipped[i] = cnt[4 * i + 3]; }
  const frames = [];
  for (const f of options.frames ?? []) {
    frame.marchFrame(f);
    frames.push(await readTexture(renderer, frame.march.radianceTarget, width, height));
  }
  out.dispose();
  if (!options.keep) frame.dispose();
  return { width, height, radiance, preview, counters, probes, occupiedSkipped, skipped, frames, frame: options.keep ? frame : null };
}
