// Browser side of the temporal gates and the frame bench (lessons 08–09): one node driven through a
// scripted sequence of frames (camera poses, the cloud clock, an occluder, resets, an injected NaN),
// its full-resolution output read back at chosen frames beside a converged reference of the same
// frame (the "full" route averaged over blue-noise offsets), with whole-frame GPU timestamps.
import { Scene, Color, Mesh, BoxGeometry, MeshBasicMaterial, RenderTarget, FloatType, LinearSRGBColorSpace, Vector3 } from 'three/webgpu';
import { CloudFrame } from './CloudFrame.js';
import { readTexture, gpuDone } from './readback.js';

const nextFrame = () => new Promise((r) => requestAnimationFrame(r));

function pose(camera, f) {
  camera.position.fromArray(f.position); if (f.up) camera.up.fromArray(f.up);
  camera.lookAt(new Vector3().fromArray(f.target)); camera.updateMatrixWorld();
}

/** A node of `config` over `scene`, stepped by hand: frame index, clock and Δt are the script's. */
function makeFrame(renderer, config, data, scene, counters) {
  const weather = config.medium.density.kind === 'weather';
  const frame = new CloudFrame(renderer, config, { scene, weatherMapData: weather ? data : null, densityData: weather ? null : data, counters });
  frame.sky.advanceFrameIndex = false;
  return frame;
}

/** GPU ms of the last submitted frame: every compute and render pass. */
async function frameMs(renderer) {
  await gpuDone(renderer);
  if (!renderer.backend.trackTimestamp) return null;        // a lesson page's renderer: no timestamps asked for
  return (await renderer.resolveTimestampsAsync('compute')) + (await renderer.resolveTimestampsAsync('render'));
}

export const TEMPORAL_SCENARIOS = {
  /**
   * @param {{ config, data, frames: Array<{ position, target, up?, time, frameIndex, read?, reset?, nan?, box? }>,
   *   reference?: { config, offsets: number }, box?: number[], dt: number, counters?: boolean }} a
   */
  async temporalSequence(renderer, { config, variants = null, data, frames, reference = null, box = null, dt, counters = false }) {
    const configs = variants ?? [config];
    const { width: W, height: H } = configs[0].camera;
    renderer.setSize(W, H, false);
    const scene = new Scene();
    scene.background = new Color().setRGB(...configs[0].background, LinearSRGBColorSpace);
    const mesh = box ? new Mesh(new BoxGeometry(...box), new MeshBasicMaterial({ color: 0x404040 })) : null;
    if (mesh) { mesh.position.set(0, -1e7, 0); scene.add(mesh); }
    const tests = configs.map((c) => { const t = makeFrame(renderer, c, data, scene, counters); t.sky.frameDeltaTime = dt; return t; });
    const ref = reference ? makeFrame(renderer, reference.config, data, scene, false) : null;
    const out = new RenderTarget(W, H, { type: FloatType, depthBuffer: false });
    const runs = configs.map(() => ({ reads: [], ms: [], fetches: [] }));
    const refs = [];
    for (let k = 0; k < frames.length; k++) {
      const f = frames[k];
      if (mesh) { if (f.box) mesh.position.fromArray(f.box); else mesh.position.set(0, -1e7, 0); mesh.updateMatrixWorld(); }
      for (let v = 0; v < tests.length; v++) {
        const test = tests[v], run = runs[v];
        pose(test.camera, f);
        test.sky.time.value = f.time;
        test.sky.state.setFrameIndex(f.frameIndex);
        if (f.reset) test.sky.resetHistory('camera-cut');
        const irradiance = test.sky.sunIrradiance.value.clone();
        if (f.nan) test.sky.sunIrradiance.value.set(NaN, NaN, NaN);            // a poisoned frame: every cloud sample is NaN
        await nextFrame();
        test.render(out);
        run.ms.push(await frameMs(renderer));
        if (f.nan) test.sky.sunIrradiance.value.copy(irradiance);
        if (counters && f.count) {
          const ct = test.sky.counterTarget, c = await readTexture(renderer, ct, ct.image.width, ct.image.height);
          let s = 0; for (let i = 0; i < c.length; i += 4) s += c[i];
          run.fetches.push(s / (W * H));
        }
        if (!f.read) continue;
        const r = { index: k, out: await readTexture(renderer, test.sky.outputTarget, W, H), lastReset: test.sky.history?.info.lastReset ?? null };
        if (f.nan) r.latticeNonFinite = (await readTexture(renderer, test.sky.radianceTarget, test.sky.radianceTarget.image.width, test.sky.radianceTarget.image.height)).reduce((n, x) => n + (Number.isFinite(x) ? 0 : 1), 0);
        if (test.sky.history) {
          const aux = await readTexture(renderer, test.sky.history.auxTexture, W, H);
          const reasons = new Float32Array(W * H), lnEnd = new Float32Array(W * H); for (let i = 0; i < W * H; i++) { reasons[i] = aux[4 * i + 2]; lnEnd[i] = aux[4 * i]; }
          r.reasons = reasons; r.lnEnd = lnEnd;
        }
        run.reads.push(r);
      }
      if (ref && f.read) {
        pose(ref.camera, f); ref.sky.time.value = f.time;
        // Two half sums (even and odd offsets): their half difference has the variance of the mean, so the
        // reference's own noise can be told apart from the route's error (temporal-common.js).
        const halves = [new Float64Array(W * H * 4), new Float64Array(W * H * 4)];
        for (let o = 0; o < reference.offsets; o++) {
          ref.sky.state.setFrameIndex(1000 + o);
          await nextFrame(); ref.render(out);
          const v = await readTexture(renderer, ref.sky.outputTarget, W, H), h = halves[o % 2];
          for (let i = 0; i < v.length; i++) h[i] += v[i];
        }
        const n = reference.offsets, nA = Math.ceil(n / 2), nB = Math.max(1, Math.floor(n / 2));
        refs.push({ mean: Float32Array.from(halves[0], (a, i) => (a + halves[1][i]) / n),
          halfDiff: n > 1 ? Float32Array.from(halves[0], (a, i) => (a / nA - halves[1][i] / nB) / 2) : null });
      }
    }
    runs.forEach((run, v) => { run.reads.forEach((r, i) => { if (refs[i]) { r.ref = refs[i].mean; r.refNoise = refs[i].halfDiff; } }); run.info = { resets: tests[v].sky.history?.info.resets ?? 0, builds: tests[v].sky.info.builds }; });
    for (const t of tests) t.dispose();
    ref?.dispose(); out.dispose();
    if (mesh) { mesh.geometry.dispose(); mesh.material.dispose(); }
    return variants ? { runs } : runs[0];
  },
};
