// Browser side of the temporal gates and the frame bench (lessons 08–09): one node driven through a
// scripted sequence of frames (camera poses, the cloud clock, an occluder, resets, an injected NaN),
// its full-resolution output read back at chosen frames beside a converged reference of the same
// frame (the "full" route averaged over blue-noise offsets), with whole-frame GPU timestamps.
import { Scene, Color, Mesh, BoxGeometry, MeshBasicMaterial, RenderTarget, FloatType, LinearSRGBColorSpace, Vector3 } from 'three/webgpu';
import { CloudFrame } from './CloudFrame.js';
import { readTexture, gpuDone } from './readback.js';
import { noCloudTexture } from '../../examples/webgpu-weather-volume-clouds/state/hostJitter.js';

const nextFrame = () => new Promise((r) => requestAnimationFrame(r));

function pose(camera, f) {
  camera.position.fromArray(f.position); if (f.up) camera.up.fromArray(f.up);
  camera.lookAt(new Vector3().fromArray(f.target)); camera.updateMatrixWorld();
  // A host TAA's jitter as three's TRAANode sets it: a whole-frame view offset [width, height, dx, dy] (px).
  if (f.viewOffset) { const [w, h, dx, dy] = f.viewOffset; camera.setViewOffset(w, h, dx, dy, w, h); } else if (camera.view?.enabled) camera.clearViewOffset();
}

/** A node of `config` over `scene`, stepped by hand: frame index, clock and Δt are the script's. */
function makeFrame(renderer, config, data, scene, counters, hostTAA = false) {
  const weather = config.medium.density.kind === 'weather';
  const frame = new CloudFrame(renderer, config, { scene, weatherMapData: weather ? data : null, densityData: weather ? null : data, counters, hostTAA });
  frame.sky.advanceFrameIndex = false;
  return frame;
}

/** Wrap a node's bound (a harness fault, never the library's): see temporalSequence's scissorFaults. */
function scissorFault(sky, fault) {
  const bound = sky._projectedBound.bind(sky);
  sky._projectedBound = (...a) => {
    const b = bound(...a), r = b.rect;
    if (fault === 'inset' && r) { const qx = (r[2] - r[0]) >> 2, qy = (r[3] - r[1]) >> 2; b.rect = [r[0] + qx, r[1] + qy, r[2] - qx, r[3] - qy]; }
    // After the first whole-image dispatch: only the union with the last rectangle is dropped.
    if (fault === 'noUnion' && sky._parts.scissor?.last) sky._parts.scissor.last = [];
    return b;
  };
}

/**
 * The wrong variant of the skipped-frame lookup (a harness fault, never the library's): before its
 * first march the node would show a zeroed target (L = 0, T = 0) instead of no cloud (T = 1). The
 * node makes its no-cloud texture once (`_noCloud`), so a zeroed one set beforehand is what it shows.
 */
function zeroedFirstFrame(sky) {
  const t = noCloudTexture(); t.image.data.fill(0); t.name = 'zeroedTarget'; t.needsUpdate = true;
  sky._noCloud = t;
}

/** GPU ms of the last submitted frame: every compute and render pass. */
async function frameMs(renderer) {
  await gpuDone(renderer);
  if (!renderer.backend.trackTimestamp) return null;        // a lesson page's renderer: no timestamps asked for
  return (await renderer.resolveTimestampsAsync('compute')) + (await renderer.resolveTimestampsAsync('render'));
}

/** A small deterministic generator for the soak's random cuts (mulberry32). */
const rng = (seed) => () => { seed |= 0; seed = (seed + 0x6D2B79F5) | 0; let t = Math.imul(seed ^ (seed >>> 15), 1 | seed); t = (t + Math.imul(t ^ (t >>> 7), 61 | t)) ^ t; return ((t ^ (t >>> 14)) >>> 0) / 4294967296; };

export const TEMPORAL_SCENARIOS = {
  /**
   * Soak: `frames` frames of the scripted path through one node on a temporal route, with random
   * camera cuts (teleports), tier switches every `switchEvery` frames and NaN frames injected at
   * `nanAt`; every `readEvery` frames the output is read and counted (non-finite, T outside [0, 1],
   * L < 0). renderer.info.memory after the first frame and at the end, and the reset causes seen.
   */
  async soak(renderer, { config, frames, readEvery, switchEvery, qualities, cutProbability, nanAt = [], seed = 7, dt }) {
    const { width: W, height: H } = config.camera;
    renderer.setSize(W, H, false);
    const scene = new Scene();
    scene.background = new Color().setRGB(...config.background, LinearSRGBColorSpace);
    const test = makeFrame(renderer, config, null, scene, false);
    test.sky.frameDeltaTime = dt;
    const out = new RenderTarget(W, H, { type: FloatType, depthBuffer: false });
    const rand = rng(seed), c = config.camera;
    let bad = 0, reads = 0, cuts = 0, switches = 0, start = null, offset = [0, 0, 0];
    for (let k = 0; k < frames; k++) {
      if (k > 0 && rand() < cutProbability) { offset = [(rand() - 0.5) * 20000, 0, (rand() - 0.5) * 20000]; cuts++; }
      if (k > 0 && k % switchEvery === 0) { test.sky.quality = qualities[(k / switchEvery) % qualities.length]; switches++; }
      const yaw = 0.002 * k, pos = c.position.map((v, i) => v + offset[i] + (i === 0 ? k : 0));
      const fwd = c.target.map((v, i) => v - c.position[i]), rot = [fwd[0] * Math.cos(yaw) + fwd[2] * Math.sin(yaw), fwd[1], -fwd[0] * Math.sin(yaw) + fwd[2] * Math.cos(yaw)];
      pose(test.camera, { position: pos, target: pos.map((v, i) => v + rot[i]), up: c.up });
      test.sky.time.value = k * dt;
      test.sky.state.setFrameIndex(k);
      const irradiance = test.sky.sunIrradiance.value.clone();
      if (nanAt.includes(k)) test.sky.sunIrradiance.value.set(NaN, NaN, NaN);
      await nextFrame();
      test.render(out);
      if (nanAt.includes(k)) test.sky.sunIrradiance.value.copy(irradiance);
      if (k === 0) { await gpuDone(renderer); start = { ...renderer.info.memory }; }
      if (k % readEvery === readEvery - 1) {
        const v = await readTexture(renderer, test.sky.outputTarget, W, H);
        reads++;
        for (let i = 0; i < W * H; i++) {
          const L = [v[4 * i], v[4 * i + 1], v[4 * i + 2]], T = v[4 * i + 3];
          if (![...L, T].every(Number.isFinite) || T < 0 || T > 1 || L.some((x) => x < 0)) bad++;
        }
      }
    }
    if (test.sky.quality !== config.quality) { test.sky.quality = config.quality; await nextFrame(); test.render(out); }   // the start's tier, to compare memory
    await gpuDone(renderer);
    const end = { ...renderer.info.memory }, resets = test.sky.history?.info.resets ?? 0, builds = test.sky.info.builds;
    test.dispose(); out.dispose();
    return { bad, reads, cuts, switches, resets, builds, start, end };
  },

  /**
   * @param {{ config, data, frames: Array<{ position, target, up?, time, frameIndex, read?, reset?, nan?, box? }>,
   *   reference?: { config, offsets: number }, box?: number[], dt: number, counters?: boolean }} a
   */
  async temporalSequence(renderer, { config, variants = null, data, frames, reference = null, box = null, dt, counters = false, scissorFaults = null, hostTAA = null, zeroedFirst = null }) {
    const configs = variants ?? [config];
    const { width: W, height: H } = configs[0].camera;
    renderer.setSize(W, H, false);
    const scene = new Scene();
    scene.background = new Color().setRGB(...configs[0].background, LinearSRGBColorSpace);
    const mesh = box ? new Mesh(new BoxGeometry(...box), new MeshBasicMaterial({ color: 0x404040 })) : null;
    if (mesh) { mesh.position.set(0, -1e7, 0); scene.add(mesh); }
    // Main-thread time of each node's construction (its kernels' node graphs; the pipelines compile on its first frame).
    const buildMs = [];
    const tests = configs.map((c, v) => { const t0 = performance.now(), t = makeFrame(renderer, c, data, scene, counters, hostTAA?.[v] ?? false); buildMs.push(performance.now() - t0); t.sky.frameDeltaTime = dt; return t; });
    // Wrong variants of the full route's scissor (lesson 10), per variant: "inset" marches only the central
    // half of the bound's rectangle; "noUnion" forgets the last frame's, so the pixels the bound left keep it.
    tests.forEach((t, v) => { const fault = scissorFaults?.[v]; if (fault) scissorFault(t.sky, fault); if (zeroedFirst?.[v]) zeroedFirstFrame(t.sky); });
    const ref = reference ? makeFrame(renderer, reference.config, data, scene, false) : null;
    const out = new RenderTarget(W, H, { type: FloatType, depthBuffer: false });
    const runs = configs.map((_, v) => ({ reads: [], ms: [], cpuMs: [], buildMs: buildMs[v], switchesAt: [], fetches: [] }));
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
        const t0 = performance.now();
        test.render(out);
        run.cpuMs.push(performance.now() - t0);   // main-thread time of the frame's encoding (a rebuild's node build and pipeline creation land here)
        run.switchesAt.push(test.sky.info.routeSwitches ?? 0);
        run.ms.push(await frameMs(renderer));
        if (f.nan) test.sky.sunIrradiance.value.copy(irradiance);
        if (counters && f.count) {
          const ct = test.sky.counterTarget, c = await readTexture(renderer, ct, ct.image.width, ct.image.height);
          let s = 0; for (let i = 0; i < c.length; i += 4) s += c[i];
          run.fetches.push(s / (W * H));
          const sm = test.sky.shadowMap;        // the shadow product's refresh reads density too (its own kernel, no counter target)
          (run.shadowFetches ??= []).push(sm ? (sm.lastRefreshed * sm.fetchesPerCascade) / (W * H) : 0);
        }
        if (!f.read) continue;
        // A node that has not marched yet (a skipped first frame) has written no output target: nothing to read there.
        const r = { index: k, out: test.sky.info.dispatches ? await readTexture(renderer, test.sky.outputTarget, W, H) : null, lastReset: test.sky.history?.info.lastReset ?? null };
        if (f.readFinal) r.final = await readTexture(renderer, out.texture, W, H);    // the frame as the app shows it (after the composite and any host TAA)
        if (f.nan) r.latticeNonFinite = (await readTexture(renderer, test.sky.radianceTarget, test.sky.radianceTarget.image.width, test.sky.radianceTarget.image.height)).reduce((n, x) => n + (Number.isFinite(x) ? 0 : 1), 0);
        if (test.sky.history && r.out) {
          const aux = await readTexture(renderer, test.sky.history.auxTexture, W, H);
          const reasons = new Float32Array(W * H), lnEnd = new Float32Array(W * H); for (let i = 0; i < W * H; i++) { reasons[i] = aux[4 * i + 2]; lnEnd[i] = aux[4 * i]; }
          r.reasons = reasons; r.lnEnd = lnEnd;
        }
        run.reads.push(r);
      }
      // A read whose pose, clock and occluder equal the last reference's (a still camera, the clock held) has
      // the same converged reference: reuse it rather than march its offsets again.
      const refKey = JSON.stringify([f.position, f.target, f.up ?? null, f.time, f.box ?? null]);
      if (ref && f.read && refs.length && refs.at(-1).key === refKey) refs.push(refs.at(-1));
      else if (ref && f.read) {
        pose(ref.camera, f); ref.sky.time.value = f.time;
        // Two half sums (the first and the second half of the offsets): their half difference has the variance
        // of the mean, so the reference's own noise can be told apart from the route's error
        // (temporal-common.js). Halves, not even/odd offsets: with pixelJitter "stratified" each run of 16
        // consecutive frames is one full 4×4 sub-pixel cycle, and even/odd halves would hold different
        // sub-pixel cells, whose real difference would be taken for noise. Halves of 16 offsets fail the same way
        // (8 of the 16 cells each): there the half difference is not the reference's noise and is not returned
        // (refNoise null). Measured on lesson 10's thick view: 1.13 % "noise" at 16 offsets, 0.29 % at 32.
        const halves = [new Float64Array(W * H * 4), new Float64Array(W * H * 4)], nA = Math.ceil(reference.offsets / 2);
        for (let o = 0; o < reference.offsets; o++) {
          ref.sky.state.setFrameIndex(1000 + o);
          await nextFrame(); ref.render(out);
          const v = await readTexture(renderer, ref.sky.outputTarget, W, H), h = halves[o < nA ? 0 : 1];
          for (let i = 0; i < v.length; i++) h[i] += v[i];
        }
        const n = reference.offsets, nB = Math.max(1, n - nA);
        refs.push({ key: refKey, mean: Float32Array.from(halves[0], (a, i) => (a + halves[1][i]) / n),
          halfDiff: n > 1 && !(reference.config.temporal?.pixelJitter === 'stratified' && n % 32) ? Float32Array.from(halves[0], (a, i) => (a / nA - halves[1][i] / nB) / 2) : null });
      }
    }
    runs.forEach((run, v) => { run.reads.forEach((r, i) => { if (refs[i]) { r.ref = refs[i].mean; r.refNoise = refs[i].halfDiff; } }); run.info = { resets: tests[v].sky.history?.info.resets ?? 0, builds: tests[v].sky.info.builds, dispatches: tests[v].sky.info.dispatches,
      route: tests[v].sky.params.temporal?.route ?? 'full', routeSwitches: tests[v].sky.info.routeSwitches, routeDecision: tests[v].sky.lastDecision?.temporalRoute ?? null, skippedFrames: tests[v].sky.info.skippedFrames, lastSkip: tests[v].sky.lastSkip?.reason ?? null, lastSkipDispatches: tests[v].sky.lastSkip?.dispatches ?? null }; });
    for (const t of tests) t.dispose();
    ref?.dispose(); out.dispose();
    if (mesh) { mesh.geometry.dispose(); mesh.material.dispose(); }
    return variants ? { runs } : runs[0];
  },
};
