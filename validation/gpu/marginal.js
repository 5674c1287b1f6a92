// Browser side of `npm run bench:marginal`: what the clouds add to an app's frame. One host scene (a
// lit ground and boxes, the app's own pass and output transform) rendered with the clouds and
// without them, alternated frame by frame in one run (ABBA order, so a drift of the machine falls
// on both), whole-frame GPU timestamps of every pass of each frame.
import {
  Scene, Color, Mesh, BoxGeometry, PlaneGeometry, MeshStandardMaterial, DirectionalLight, HemisphereLight,
  LinearSRGBColorSpace, RenderPipeline, RenderTarget, UnsignedByteType, NoToneMapping, SRGBColorSpace,
} from 'three/webgpu';
import { renderOutput, toneMapping, uniform } from 'three/tsl';
import { CloudFrame, TONE_MAPPINGS } from './CloudFrame.js';
import { gpuDone, readTexture } from './readback.js';

const nextFrame = () => new Promise((r) => requestAnimationFrame(r));

/** The host: a 20 km lit ground and 64 boxes 150 m – 3 km from the camera, in the view's half-space. */
function hostScene(config) {
  const scene = new Scene();
  scene.background = new Color().setRGB(...config.background, LinearSRGBColorSpace);
  const ground = new Mesh(new PlaneGeometry(20000, 20000), new MeshStandardMaterial({ color: 0x556b2f, roughness: 1 }));
  ground.rotation.x = -Math.PI / 2;
  scene.add(ground, new HemisphereLight(0x9db4d0, 0x3a3a2a, 1.5));
  const sun = new DirectionalLight(0xffffff, 3); sun.position.fromArray(config.sun.directionToSun); scene.add(sun);
  const box = new BoxGeometry(1, 1, 1), mat = new MeshStandardMaterial({ color: 0x8a8070, roughness: 0.8 });
  const [cx, , cz] = config.camera.position, [tx, , tz] = config.camera.target, heading = Math.atan2(tz - cz, tx - cx);
  for (let i = 0; i < 64; i++) {
    const r = 150 + (2850 * ((i * 0.618034) % 1)), a = heading + (((i * 0.754877) % 1) - 0.5) * 1.6;   // low-discrepancy spread
    const m = new Mesh(box, mat), h = 20 + 180 * ((i * 0.5698) % 1);
    m.scale.set(30 + 40 * ((i * 0.3819) % 1), h, 30 + 40 * ((i * 0.2451) % 1));
    m.position.set(cx + r * Math.cos(a), h / 2, cz + r * Math.sin(a));
    scene.add(m);
  }
  return scene;
}

/**
 * GPU ms of every pass submitted since the last call. r185's resolveTimestampsAsync(type) returns the
 * last value again when no pass of that type ran, so a frame without compute must not ask for it.
 */
async function frameMs(renderer, compute) {
  await gpuDone(renderer);
  return (compute ? await renderer.resolveTimestampsAsync('compute') : 0) + (await renderer.resolveTimestampsAsync('render'));
}

export const MARGINAL_SCENARIOS = {
  /**
   * `pairs` pairs of frames of `config`'s view, clouds on and off (ABBA), the clock advancing `dt` per
   * pair, after `warm` unmeasured pairs (pipelines compiled, history and shadow product built); then
   * `countFrames` frames counted (density fetches per output pixel).
   * @returns {{ onMs: number[], offMs: number[], onWall: number[], offWall: number[], builds: number, fetchesPerOutputPixel: number|null }}
   */
  async marginalCost(renderer, { config, pairs, warm = 4, dt, countFrames = 0 }) {
    const { width: W, height: H } = config.camera;
    renderer.setSize(W, H, false);
    const scene = hostScene(config);
    const on = new CloudFrame(renderer, config, { scene, counters: false });
    on.sky.frameDeltaTime = dt;
    // Off: the same pass and the same single output transform, no clouds.
    const off = new RenderPipeline(renderer);
    off.outputColorTransform = false;
    off.outputNode = renderOutput(toneMapping(TONE_MAPPINGS[config.output.toneMapping], uniform(config.output.exposure), on.scenePass.getTextureNode()), NoToneMapping, SRGBColorSpace);
    // Both into an rgba8 target of the frame's size (SwiftShader's presentation would time the swap chain, not the work).
    const target = new RenderTarget(W, H, { type: UnsignedByteType, depthBuffer: false });
    const onMs = [], offMs = [], onWall = [], offWall = [];
    let frame = 0;
    const draw = async (clouds) => {
      await nextFrame();
      const t = performance.now();
      if (clouds) { on.sky.time.value = frame * dt; on.sky.state.setFrameIndex(frame++); on.render(target); }
      else { renderer.setRenderTarget(target); off.render(); renderer.setRenderTarget(null); }
      await gpuDone(renderer);
      const wall = performance.now() - t;
      return [await frameMs(renderer, clouds), wall];
    };
    for (let k = 0; k < warm + pairs; k++) {
      const order = k % 2 ? [false, true] : [true, false];
      const ms = [await draw(order[0]), await draw(order[1])];
      if (k < warm) continue;
      const a = order.indexOf(true), b = order.indexOf(false);
      onMs.push(ms[a][0]); offMs.push(ms[b][0]); onWall.push(ms[a][1]); offWall.push(ms[b][1]);
    }
    const builds = on.sky.info.builds;
    on.dispose(); off.dispose();
    // The work itself, without a clock: the same frames through a node with the cost counters compiled
    // in (production kernels have none), density fetches of the march (its counter target) and of the
    // shadow product's refresh, per output pixel, over `countFrames` frames after the first.
    const fetches = [];
    if (countFrames) {
      const counted = new CloudFrame(renderer, config, { scene, counters: true });
      counted.sky.frameDeltaTime = dt;
      for (let k = 0; k <= countFrames; k++) {
        await nextFrame();
        counted.sky.time.value = k * dt; counted.sky.state.setFrameIndex(k); counted.render(target);
        if (k === 0) continue;                                   // the first frame builds every cascade
        const ct = counted.sky.counterTarget, c = await readTexture(renderer, ct, ct.image.width, ct.image.height);
        let sum = 0; for (let i = 0; i < c.length; i += 4) sum += c[i];
        const sm = counted.sky.shadowMap;
        fetches.push((sum + (sm ? sm.lastRefreshed * sm.fetchesPerCascade : 0)) / (W * H));
      }
      counted.dispose();
    }
    target.dispose();
    scene.traverse((o) => { o.geometry?.dispose(); o.material?.dispose(); });
    return { onMs, offMs, onWall, offWall, builds, fetchesPerOutputPixel: fetches.length ? fetches.reduce((a, b) => a + b, 0) / fetches.length : null };
  },
};
