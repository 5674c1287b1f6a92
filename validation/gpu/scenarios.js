// Browser side of the clouds() node gates: scripted frames through the node as an app drives it
// (camera moves, the clock runs, the sun moves, an occluder moves, the canvas resizes, the tier
// changes), read back for the Node-side comparisons in validation/gates/clouds-node.js.
import { Scene, Color, Mesh, BoxGeometry, MeshBasicMaterial, RenderTarget, FloatType, LinearSRGBColorSpace, Vector3 } from 'three/webgpu';
import { CloudFrame, createConfigCamera } from './CloudFrame.js';
import { readTexture, readVolume } from './readback.js';
import { noiseVolumes } from '../../examples/webgpu-weather-volume-clouds/noise/noiseVolumes.js';
import { debugView } from '../../examples/webgpu-weather-volume-clouds/debug/debugViews.js';
import { TEMPORAL_SCENARIOS } from './temporal.js';
import { BOUNDARY_SCENARIOS } from './boundary.js';
import { MARGINAL_SCENARIOS } from './marginal.js';
import { RESAMPLE_SCENARIOS } from './resample.js';

const nextFrame = () => new Promise((r) => requestAnimationFrame(r));

function sceneFor(config) {
  const scene = new Scene();
  scene.background = new Color().setRGB(...config.background, LinearSRGBColorSpace);
  return scene;
}

/** A frame of `config` ready to render into a float target; `data` is the grid or weather map. */
function open(renderer, config, data, scene = sceneFor(config)) {
  const { width, height } = config.camera;
  renderer.setSize(width, height, false);
  const weather = config.medium.density.kind === 'weather';
  const frame = new CloudFrame(renderer, config, { scene, densityData: weather ? null : data, weatherMapData: weather ? data : null });
  const out = new RenderTarget(width, height, { type: FloatType, depthBuffer: false });
  return { frame, out, async step() { await nextFrame(); frame.render(out); },
    read: () => readTexture(renderer, frame.sky.radianceTarget, width, height), close() { frame.dispose(); out.dispose(); } };
}

/** Move a frame's camera to a config camera pose (position, target, up). */
function pose(camera, cam) {
  camera.position.fromArray(cam.position); camera.up.fromArray(cam.up);
  camera.lookAt(new Vector3().fromArray(cam.target)); camera.updateMatrixWorld();
}

const lerp = (a, b, s) => (s === 1 ? [...b] : a.map((v, i) => v + (b[i] - v) * s));

export const SCENARIOS = {
  ...TEMPORAL_SCENARIOS,
  ...MARGINAL_SCENARIOS,
  ...BOUNDARY_SCENARIOS,
  ...RESAMPLE_SCENARIOS,
  /** Render at the config pose, move the camera over `frames` frames to `to`, read; then a fresh render at `to`. */
  async cameraMotion(renderer, { config, data, to, frames }) {
    const a = open(renderer, config, data);
    await a.step();
    const buildsBefore = a.frame.sky.info.builds;
    for (let k = 1; k <= frames; k++) {
      const s = k / frames;
      pose(a.frame.camera, { position: lerp(config.camera.position, to.position, s), target: lerp(config.camera.target, to.target, s), up: config.camera.up });
      await a.step();
    }
    const moved = await a.read(), builds = a.frame.sky.info.builds - buildsBefore;
    const stale = open(renderer, config, data); await stale.step(); const start = await stale.read(); stale.close();
    a.close();
    const b = open(renderer, { ...config, camera: { ...config.camera, ...to } }, data);
    await b.step();
    const fresh = await b.read(); b.close();
    return { moved, fresh, start, builds };
  },

  /** Render at the config time, set sky.time at run time, render, read (plus the noise for the CPU oracle). */
  async timeAdvance(renderer, { config, data, time }) {
    const a = open(renderer, config, data);
    await a.step();
    const before = await a.read();
    a.frame.sky.time.value = time;
    await a.step();
    const after = await a.read(), d = config.medium.density.noise;
    const shape = await readVolume(renderer, a.frame.sky.textures.shape, d.shape.size), detail = await readVolume(renderer, a.frame.sky.textures.detail, d.detail.size);
    const builds = a.frame.sky.info.builds, macrocellBuilds = a.frame.sky.macrocells?.builds ?? 0;
    a.close();
    return { before, after, shape, detail, builds, macrocellBuilds };
  },

  /** The macrocell route and the altitude-interval route side by side while the clock runs across many grid windows. */
  async macrocellsOverTime(renderer, { macroConfig, plainConfig, data, times, freezeGrid = false }) {
    const a = open(renderer, macroConfig, data), b = open(renderer, plainConfig, data), out = [];
    const { width, height } = macroConfig.camera;
    // The wrong variant: a grid built for its first instant alone and never rebuilt as the clock runs.
    if (freezeGrid) a.frame.sky.macrocells.windowLength = 0;
    for (const t of times) {
      a.frame.sky.time.value = t; b.frame.sky.time.value = t;
      await a.step(); await b.step();
      if (freezeGrid) a.frame.sky.macrocells.window = [times[0], Infinity];
      const counters = await readTexture(renderer, a.frame.sky.counterTarget, width, height);
      let occupiedSkipped = 0, skipped = 0;
      for (let i = 0; i < width * height; i++) { occupiedSkipped += counters[4 * i + 2]; skipped += counters[4 * i + 3]; }
      out.push({ t, macro: await a.read(), plain: await b.read(), occupiedSkipped, skipped, builds: a.frame.sky.macrocells.builds, window: [...a.frame.sky.macrocells.bounded] });
    }
    a.close(); b.close();
    return { steps: out };
  },

  /** The shadow product after the sun or the clock changed at run time, after `frames` frames, and the marched sun for the new state. */
  async shadowChange(renderer, { mapConfig, marchConfig, data, sun = null, time = null, frames }) {
    const a = open(renderer, mapConfig, data);
    await a.step();
    const beforeChange = await a.read();
    if (sun) a.frame.sky.sunDirection.value.fromArray(sun);
    if (time !== null) a.frame.sky.time.value = time;
    const refreshed = [];
    for (let k = 0; k < frames; k++) { await a.step(); refreshed.push(a.frame.sky.shadowMap.cascades.map((c) => ({ sun: c.sun.value.toArray(), builtAt: c.builtAt }))); }
    const mapLit = await a.read();
    a.close();
    const b = open(renderer, marchConfig, data);
    if (time !== null) b.frame.sky.time.value = time;
    await b.step();
    const marched = await b.read(); b.close();
    return { beforeChange, mapLit, marched, refreshed };
  },

  /**
   * The shadow cadence with nothing moving, then with the clock moved by `driftSeconds` (less than the
   * fine cascade's refreshTexels): the refreshes each update dispatched, the lag, and the images; beside
   * them `allConfig` (update "all") for the same frames, and a fresh product and the marched sun at the new time.
   */
  async shadowCadence(renderer, { mapConfig, allConfig, marchConfig, data, frames, driftSeconds }) {
    const run = async (config) => {
      const a = open(renderer, config, data), refreshes = [];
      await a.step();
      for (let k = 0; k < frames; k++) { await a.step(); refreshes.push(a.frame.sky.shadowMap.lastRefreshed); }
      const still = await a.read();
      a.frame.sky.time.value += driftSeconds;
      await a.step();
      const drift = { refreshed: a.frame.sky.shadowMap.lastRefreshed, lag: [...a.frame.sky.shadowMap.lag], image: await a.read() };
      a.close();
      return { refreshes, still, drift };
    };
    const cadence = await run(mapConfig), every = await run(allConfig);
    const c = open(renderer, marchConfig, data);
    c.frame.sky.time.value += driftSeconds; await c.step();
    const marched = await c.read(); c.close();
    return { cadence, every, marched };
  },

  /**
   * The lab's slice views after a frame: each view's slice kernel (as the pipeline runs it) read back,
   * plus the noise volumes for the CPU oracle and the camera the slice is centred on.
   */
  async debugSlices(renderer, { config, data, views, altitude, extent, size }) {
    const a = open(renderer, config, data);
    await a.step();
    const slices = {};
    for (const kind of views) {
      const view = debugView(a.frame.sky, kind, { altitude, extent, size });
      renderer.compute(view.kernel);
      slices[kind] = await readTexture(renderer, view.slice, size, size);
      view.dispose();
    }
    const d = config.medium.density.noise;
    const shape = await readVolume(renderer, a.frame.sky.textures.shape, d.shape.size), detail = await readVolume(renderer, a.frame.sky.textures.detail, d.detail.size);
    a.close();
    return { slices, shape, detail };
  },

  /** A box in the depth buffer, moved between two frames: the clouds behind it must follow it in the same frame. */
  async occluder(renderer, { config, data, box, poses }) {
    const scene = sceneFor(config);
    const mesh = new Mesh(new BoxGeometry(...box), new MeshBasicMaterial({ color: 0x404040 }));
    scene.add(mesh);
    const a = open(renderer, config, data, scene), out = [];
    for (const p of poses) { mesh.position.fromArray(p); mesh.updateMatrixWorld(); await a.step(); out.push(await a.read()); }
    a.close(); mesh.geometry.dispose(); mesh.material.dispose();
    return { frames: out };
  },

  /** 100 resizes and 20 tier switches, then back to the start: renderer.info.memory before and after, and rebuild counts. */
  async memoryCycles(renderer, { config, data, resizes, switches, sizes, qualities }) {
    const snapshot = () => ({ ...renderer.info.memory });
    noiseVolumes.trim();                                  // so the node's noise volumes count as its own
    await nextFrame();
    const base = snapshot();
    const a = open(renderer, config, data);
    await a.step();
    const start = snapshot(), buildsStart = a.frame.sky.info.builds, resources = a.frame.sky.resources().map((r) => r.label);
    for (let k = 0; k < resizes; k++) { const [w, h] = sizes[k % sizes.length]; renderer.setSize(w, h, false); await a.step(); }
    renderer.setSize(config.camera.width, config.camera.height, false);
    await a.step();
    const afterResize = snapshot(), buildsAfterResize = a.frame.sky.info.builds, resizeCount = a.frame.sky.info.resizes;
    for (let k = 0; k < switches; k++) { a.frame.sky.quality = qualities[k % qualities.length]; await a.step(); }
    a.frame.sky.quality = config.quality;
    await a.step();
    const afterSwitch = snapshot(), buildsAfterSwitch = a.frame.sky.info.builds;
    for (let k = 0; k < 10; k++) { a.frame.camera.position.x += 50; a.frame.camera.updateMatrixWorld(); await a.step(); }
    const buildsAfterMotion = a.frame.sky.info.builds;
    a.close();
    noiseVolumes.trim();
    await nextFrame();
    return { resources, base, start, afterResize, afterSwitch, end: snapshot(), buildsStart, buildsAfterResize, buildsAfterSwitch, buildsAfterMotion, resizeCount };
  },

  /**
   * The capability gate on a renderer that is not WebGPU: three's WebGL2 fallback (forceWebGL) must be
   * refused with a typed CloudCapabilityError naming what is missing, and a clouds() node must not build.
   */
  async capabilityRefusal() {
    const { WebGPURenderer } = await import('three/webgpu');
    const { assertWebGPUBackend, CloudCapabilityError } = await import('../../examples/webgpu-weather-volume-clouds/capability.js');
    const gl = new WebGPURenderer({ forceWebGL: true, antialias: false });
    await gl.init();
    const out = { backendIsWebGPU: gl.backend?.isWebGPUBackend === true };
    try { assertWebGPUBackend(gl); out.thrown = null; } catch (e) {
      out.thrown = { name: e.name, typed: e instanceof CloudCapabilityError, capability: e.capability ?? null, message: e.message };
    }
    // No adapter: a renderer without a backend at all is refused the same way, before any GPU call.
    try { assertWebGPUBackend({ backend: null, hasFeature: () => false }); out.noAdapter = null; } catch (e) {
      out.noAdapter = { typed: e instanceof CloudCapabilityError, capability: e.capability ?? null };
    }
    gl.dispose();
    return out;
  },

  /**
   * A lost device is a typed error and the node can be re-created: a second renderer (its own device)
   * renders `config`, its device is destroyed, the next frame must throw CloudDeviceLostError; then a
   * new renderer and node render the same config again (finite output).
   */
  async deviceLoss(renderer, { config, data }) {
    const { createCloudRenderer, CloudDeviceLostError } = await import('../../examples/webgpu-weather-volume-clouds/capability.js');
    const { width, height } = config.camera, out = {};
    const once = async (r) => {
      r.setSize(width, height, false);
      const weather = config.medium.density.kind === 'weather';
      const frame = new CloudFrame(r, config, { scene: sceneFor(config), densityData: weather ? null : data, weatherMapData: weather ? data : null });
      const target = new RenderTarget(width, height, { type: FloatType, depthBuffer: false });
      return { frame, target, render: () => frame.render(target), read: () => readTexture(r, frame.sky.radianceTarget, width, height), close() { frame.dispose(); target.dispose(); } };
    };
    let lostEvents = 0;
    const r1 = await createCloudRenderer({}, { onDeviceLost: () => { lostEvents++; } });
    const a = await once(r1);
    await nextFrame(); a.render();
    const before = await a.read();
    out.finiteBefore = before.every(Number.isFinite);
    r1.backend.device.destroy();
    await r1.backend.device.lost;
    await nextFrame();
    try { a.render(); out.thrown = null; } catch (e) {
      out.thrown = { name: e.name, typed: e instanceof CloudDeviceLostError, reason: e.reason, message: e.message };
    }
    out.lostEvents = lostEvents;
    try { a.close(); r1.dispose(); } catch (e) { out.disposeError = String(e.message ?? e); }
    const r2 = await createCloudRenderer();
    const b = await once(r2);
    await nextFrame(); b.render();
    const after = await b.read();
    out.finiteAfter = after.every(Number.isFinite);
    let diff = 0; for (let i = 0; i < after.length; i++) diff = Math.max(diff, Math.abs(after[i] - before[i]));
    out.maxDiffRecreated = diff;
    b.close(); r2.dispose();
    renderer.setSize(width, height, false);
    return out;
  },

  /** Export the config camera for Node-side ray tests (three's own camera model). */
  cameraMatrices(renderer, { config }) {
    const c = createConfigCamera(config.camera);
    return { world: c.matrixWorld.toArray(), projection: c.projectionMatrix.toArray() };
  },
};
