// The render CLI's and the gates' app: a render-CLI config (a JSON pinhole camera, a fixed size, a tone
// map for the preview) turned into an ordinary three.js frame that uses the library exactly as an app
// does — pass(scene, camera) → clouds(depth, camera, params) → sky.over(colour) → the pipeline's one
// output transform. It is a thin wrapper: every cloud resource belongs to the node.
import {
  Scene, Color, LinearSRGBColorSpace, RenderTarget, FloatType, RenderPipeline, PerspectiveCamera, Vector3,
  AgXToneMapping, ACESFilmicToneMapping, NeutralToneMapping, NoToneMapping, SRGBColorSpace,
} from 'three/webgpu';
import { pass, renderOutput, toneMapping, uniform, vec4, mrt, output, velocity } from 'three/tsl';
import { traa } from 'three/addons/tsl/display/TRAANode.js';
import { clouds } from '../../examples/webgpu-weather-volume-clouds/CloudsNode.js';
import { readTexture } from './readback.js';

export const TONE_MAPPINGS = { agx: AgXToneMapping, aces: ACESFilmicToneMapping, neutral: NeutralToneMapping, none: NoToneMapping };
const nextFrame = () => new Promise((r) => requestAnimationFrame(r));

/** A three camera matching the config's pinhole model (camera-model.js). */
export function createConfigCamera(cam) {
  const camera = new PerspectiveCamera(cam.fovYDeg, cam.width / cam.height, cam.near, cam.far);
  camera.up.fromArray(cam.up);
  camera.position.fromArray(cam.position);
  camera.lookAt(new Vector3().fromArray(cam.target));
  camera.updateMatrixWorld();
  return camera;
}

/**
 * The node's params for a normalized config: everything but camera/output/background, the data in
 * place of its files, the cost counters compiled in, the sky marched to the camera's far plane.
 */
export function paramsFromConfig(config, { densityData = null, weatherMapData = null, debugSkipped = false, counters = true } = {}) {
  const { camera, output, background, debug, ...rest } = config;
  const p = structuredClone(rest), d = p.medium.density;
  if (d.kind === 'grid') { delete d.file; d.data = densityData; }
  if (d.kind === 'weather' && d.weatherMap.file) { delete d.weatherMap.file; d.weatherMap.data = weatherMapData; }
  p.debug = { counters, occupiedSkipCheck: counters && (!!debugSkipped || !!debug?.occupiedSkipCheck) };
  return p;
}

export class CloudFrame {
  /**
   * @param {import('three/webgpu').WebGPURenderer} renderer initialized, capability-checked, sized to the config camera
   * @param {object} config normalized config
   * @param {{ scene: Scene, densityData?: Float32Array, weatherMapData?: Float32Array, debugSkipped?: boolean }} options
   */
  constructor(renderer, config, { scene, densityData = null, weatherMapData = null, debugSkipped = false, counters = true, hostTAA = false }) {
    this.renderer = renderer; this.config = config; this.scene = scene;
    this.camera = createConfigCamera(config.camera);
    this.scenePass = pass(scene, this.camera);
    this.scenePass.renderTarget.depthTexture.type = FloatType;        // depth32float, as the CPU reference assumes
    this.sky = clouds(this.scenePass.getTextureNode('depth'), this.camera, paramsFromConfig(config, { densityData, weatherMapData, debugSkipped, counters }));
    this.sky.advanceFrameIndex = false;                               // a still frame: config.march.frameIndex
    this.pipeline = new RenderPipeline(renderer);
    this.pipeline.outputColorTransform = false;                       // renderOutput() below is the single output transform
    // three's ToneMappingNode returns its input unchanged for NoToneMapping, exposure included, so
    // "none" applies the exposure here (the numeric output-transform gate of lesson 01 caught it).
    // hostTAA: three's TRAANode after the clouds, as an app adds it (it jitters the camera before the pipeline).
    if (hostTAA) this.scenePass.setMRT(mrt({ output, velocity }));
    const over = this.sky.over(this.scenePass.getTextureNode('output'));
    const composite = hostTAA === true ? traa(over, this.scenePass.getTextureNode('depth'), this.scenePass.getTextureNode('velocity'), this.camera) : over;
    const mode = TONE_MAPPINGS[config.output.toneMapping], exposure = uniform(config.output.exposure);
    const mapped = mode === NoToneMapping ? vec4(composite.rgb.mul(exposure), composite.a) : toneMapping(mode, exposure, composite);
    this.pipeline.outputNode = renderOutput(mapped, NoToneMapping, SRGBColorSpace);
  }

  /** The scene pass, the clouds and the composite into `target` (null = canvas). */
  render(target = null) {
    const r = this.renderer;
    r.setRenderTarget(target);
    this.pipeline.render();
    r.setRenderTarget(null);
  }

  /** Re-run only the march for another frame index (the blue-noise offset); nothing else changes. */
  marchFrame(frameIndex) {
    this.sky.state.setFrameIndex(frameIndex);
    this.renderer.compute(this.sky.marchKernel);
  }

  dispose() { this.sky.dispose(); this.scenePass.dispose(); this.pipeline.dispose(); }
}

/**
 * Render one config through a CloudFrame into a float target and read everything back:
 * `radiance` (rgba: L.rgb, T), `preview` (the tone-mapped composite), `counters` (density fetches per
 * pixel), `probes`, and `frames` (radiance for each extra frame index, when asked).
 * @param {{ scene?: Scene, densityData?: Float32Array, weatherMapData?: Float32Array, frames?: number[], keep?: boolean, debugSkipped?: boolean }} [options]
 *   keep: return the live CloudFrame (caller disposes it); debugSkipped: count occupied samples a macrocell skip jumped over
 */
export async function renderAndRead(renderer, config, options = {}) {
  const { width, height } = config.camera;
  renderer.setSize(width, height, false);
  const scene = options.scene ?? new Scene();
  if (!options.scene) scene.background = new Color().setRGB(...config.background, LinearSRGBColorSpace);
  const frame = new CloudFrame(renderer, config, { scene, densityData: options.densityData, weatherMapData: options.weatherMapData, debugSkipped: options.debugSkipped });
  const out = new RenderTarget(width, height, { type: FloatType, depthBuffer: false });
  await nextFrame();                      // FRAME-update nodes run once per animation frame
  frame.render(out);
  const radiance = await readTexture(renderer, frame.sky.radianceTarget, width, height);
  const preview = await readTexture(renderer, out.texture, width, height);
  const cnt = await readTexture(renderer, frame.sky.counterTarget, width, height);
  const n = width * height, counters = new Float32Array(n), probes = new Float32Array(n), occupiedSkipped = new Float32Array(n), skipped = new Float32Array(n);
  for (let i = 0; i < n; i++) { counters[i] = cnt[4 * i]; probes[i] = cnt[4 * i + 1]; occupiedSkipped[i] = cnt[4 * i + 2]; skipped[i] = cnt[4 * i + 3]; }
  const frames = [];
  for (const f of options.frames ?? []) {
    frame.marchFrame(f);
    frames.push(await readTexture(renderer, frame.sky.radianceTarget, width, height));
  }
  out.dispose();
  if (!options.keep) frame.dispose();
  return { width, height, radiance, preview, counters, probes, occupiedSkipped, skipped, frames, frame: options.keep ? frame : null };
}
