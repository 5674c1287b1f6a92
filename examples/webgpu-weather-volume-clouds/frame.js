// One frame of the cloud system, explicit about order and ownership:
//   1. host scene → hostTarget (linear HalfFloat colour + float32 depth)      owner: CloudFrame
//   2. BeerLambertMarchNode.updateBefore → compute march → cloudRadiance       owner: the march node
//   3. RenderPipeline: scene·T + L → renderOutput() (tone map + sRGB, once)   owner: the pipeline
import {
  RenderTarget, DepthTexture, HalfFloatType, FloatType, RenderPipeline, PerspectiveCamera, Vector3,
  NearestFilter, AgXToneMapping, ACESFilmicToneMapping, NeutralToneMapping, NoToneMapping, SRGBColorSpace,
} from 'three/webgpu';
import { texture, screenUV, renderOutput } from 'three/tsl';
import { BeerLambertMarchNode, createDensityTexture } from './march/BeerLambertMarchNode.js';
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
  constructor(renderer, config, { scene, densityData = null }) {
    const { width, height } = config.camera;
    this.renderer = renderer; this.config = config; this.scene = scene;
    this.camera = createConfigCamera(config.camera);
    this.hostTarget = new RenderTarget(width, height, { type: HalfFloatType, depthBuffer: true });
    this.hostTarget.texture.minFilter = this.hostTarget.texture.magFilter = NearestFilter;
    this.hostTarget.depthTexture = new DepthTexture(width, height, FloatType);   // depth32float
    const kind = config.medium.density.kind;
    this.densityTexture = kind === 'grid' ? createDensityTexture(densityData, config.medium.density.dims) : null;
    this.march = new BeerLambertMarchNode({ width, height, densityKind: kind, densityTexture: this.densityTexture,
      sceneDepth: this.hostTarget.depthTexture }).setConfig(config);
    this.pipeline = new RenderPipeline(renderer);
    this.pipeline.outputColorTransform = false;          // renderOutput() below is the single output transform
    const composite = compositeCloudOverScene(texture(this.hostTarget.texture, screenUV), this.march);
    this.pipeline.outputNode = renderOutput(composite, TONE_MAPPINGS[config.output.toneMapping], SRGBColorSpace);
    renderer.toneMappingExposure = config.output.exposure;
  }

  /** Render the host scene, march the clouds and composite into `target` (null = canvas). */
  render(target = null) {
    const r = this.renderer;
    r.setRenderTarget(this.hostTarget);
    r.render(this.scene, this.camera);
    r.setRenderTarget(target);
    this.pipeline.render();
    r.setRenderTarget(null);
  }

  dispose() {
    this.hostTarget.dispose(); this.march.dispose(); this.densityTexture?.dispose(); this.pipeline.dispose();
  }
}
