// The browser side of the harness: one renderer, reused across fixtures. Each call renders a
// normalized config through the library's CloudFrame and returns readbacks as base64 floats.
import { Scene, REVISION, RenderTarget, FloatType } from 'three/webgpu';
import { createCloudRenderer } from '../../examples/webgpu-weather-volume-clouds/capability.js';
import { noiseVolumes } from '../../examples/webgpu-weather-volume-clouds/noise/noiseVolumes.js';
import { CloudFrame, renderAndRead } from './CloudFrame.js';
import { SCENARIOS } from './scenarios.js';
import { readVolume, readVolumeXYZ, scopedErrors, gpuDone, toBase64, fromBase64 } from './readback.js';

const nextFrame = () => new Promise((r) => requestAnimationFrame(r));

export function createLab() {
  let renderer = null;
  const uncaptured = [];
  async function init() {
    if (renderer) return;
    renderer = await createCloudRenderer({ trackTimestamp: true });
    renderer.onError = (info) => uncaptured.push(`${info.type}: ${info.message}`.slice(0, 400));
    renderer.backend.device.addEventListener?.('uncapturederror', (e) => uncaptured.push('uncaptured: ' + e.error.message));
    renderer.setPixelRatio(1);
  }
  /** Float32Arrays in a scenario's result travel as { f32: base64 }. */
  const encode = (v) => (v instanceof Float32Array ? { f32: toBase64(v) } : Array.isArray(v) ? v.map(encode)
    : v && typeof v === 'object' ? Object.fromEntries(Object.entries(v).map(([k, x]) => [k, encode(x)])) : v);
  return {
    /** Run a scripted scenario (scenarios.js) and return its readbacks. */
    async scenario(name, args) {
      await init();
      uncaptured.length = 0;
      const input = { ...args, data: args.data ? new Float32Array(fromBase64(args.data).buffer) : null };
      const { value, errors } = await scopedErrors(renderer, () => SCENARIOS[name](renderer, input));
      return { result: encode(value ?? null), errors: [...errors, ...uncaptured] };
    },
    async adapter() {
      await init();
      const info = renderer.backend.device.adapterInfo ?? renderer.backend.adapter?.info ?? {};
      return { vendor: info.vendor ?? '', architecture: info.architecture ?? '', device: info.device ?? '',
        description: info.description ?? '', features: [...renderer.backend.device.features].sort(), revision: REVISION };
    },
    /**
     * Paired timings: build every config's frame, then dispatch their march kernels round-robin,
     * `frames` rounds, reading the GPU timestamp of each dispatch (so drift hits all variants alike).
     * @returns {Promise<{ samplesMs: number[][], errors: string[] }>}
     */
    async timePaired(configs, gridB64, frames = 7, what = null) {
      await init();
      uncaptured.length = 0;
      const data = gridB64 ? new Float32Array(fromBase64(gridB64).buffer) : null;
      const samplesMs = configs.map(() => []);
      const { errors } = await scopedErrors(renderer, async () => {
        const warm = new RenderTarget(configs[0].camera.width, configs[0].camera.height, { type: FloatType, depthBuffer: false });
        const built = configs.map((config) => {
          const weather = config.medium.density.kind === 'weather';
          renderer.setSize(config.camera.width, config.camera.height, false);
          return new CloudFrame(renderer, config, { scene: new Scene(), densityData: weather ? null : data, weatherMapData: weather ? data : null });
        });
        for (const f of built) { await nextFrame(); f.render(warm); await gpuDone(renderer); }   // warm-up: compile, host depth, first march
        for (let k = 0; k < frames; k++) for (let i = 0; i < built.length; i++) {
          await nextFrame();
          // what[i]: 'march' (default) or 'shadow' (one cascade refresh of the shadow product).
          const sh = built[i].sky.shadowMap;
          renderer.compute(what?.[i] === 'shadow' ? sh.cascades[k % sh.cascades.length].kernel : built[i].sky.marchKernel);
          await gpuDone(renderer);
          samplesMs[i].push(await renderer.resolveTimestampsAsync('compute'));
        }
        for (const f of built) f.dispose();
        warm.dispose();
      });
      return { samplesMs, errors: [...errors, ...uncaptured] };
    },
    /**
     * @param {object} config normalized config
     * @param {string|null} gridB64 base64 little-endian float32 grid, or rgba32float weather map (kind 'weather')
     * @param {{ timingFrames?: number, readNoise?: boolean, frames?: number[] }} opts
     *   frames: render these frame indices (blue-noise offset) and return each radiance readback
     */
    async render(config, gridB64, opts = {}) {
      await init();
      uncaptured.length = 0;
      const { width, height } = config.camera;
      const data = gridB64 ? new Float32Array(fromBase64(gridB64).buffer) : null;
      const weather = config.medium.density.kind === 'weather';
      if (opts.freshNoise) noiseVolumes.reset();            // regenerate the volumes from their recipe
      const generationsBefore = noiseVolumes.generations;
      const result = { width, height };
      const { errors } = await scopedErrors(renderer, async () => {
        const r = await renderAndRead(renderer, config, { densityData: weather ? null : data, weatherMapData: weather ? data : null,
          frames: opts.frames, keep: true, debugSkipped: opts.debugSkipped });
        const frame = r.frame;
        result.radiance = toBase64(r.radiance); result.preview = toBase64(r.preview);
        result.counters = toBase64(r.counters); result.probes = toBase64(r.probes);
        result.occupiedSkipped = toBase64(r.occupiedSkipped); result.skipped = toBase64(r.skipped);
        const shadow = frame.sky.shadowMap, macrocells = frame.sky.macrocells;
        if (shadow && opts.readShadow) {
          const { res, slices } = shadow.geometry;
          result.shadowCascades = [];
          for (const c of shadow.cascades) result.shadowCascades.push(toBase64(await readVolumeXYZ(renderer, c.texture, [res, res, slices])));
        }
        if (macrocells) { result.macrocellBuilds = macrocells.builds; result.macrocellWindow = macrocells.bounded; result.macrocells = toBase64(await readVolumeXYZ(renderer, macrocells.texture, macrocells.layout.cells)); }
        if (opts.frames) result.frames = r.frames.map(toBase64);
        result.dispatches = frame.sky.info.dispatches;
        result.noiseGenerations = noiseVolumes.generations - generationsBefore;
        if (weather && opts.readNoise) {
          const { shape, detail } = config.medium.density.noise;
          result.shape = toBase64(await readVolume(renderer, frame.sky.textures.shape, shape.size));
          result.detail = toBase64(await readVolume(renderer, frame.sky.textures.detail, detail.size));
        }
        // Timings: GPU timestamps of the march dispatch alone, repeated frames (relative work on SwiftShader).
        const n = opts.timingFrames ?? 0, samples = [];
        for (let k = 0; k < n; k++) {
          await nextFrame();
          renderer.compute(frame.sky.marchKernel);
          await gpuDone(renderer);
          samples.push(await renderer.resolveTimestampsAsync('compute'));
        }
        if (n) result.timings = { method: 'webgpu timestamp-query (compute pass, march kernel only)', samplesMs: samples };
        frame.dispose();
      });
      result.errors = [...errors, ...uncaptured];
      return result;
    },
  };
}
