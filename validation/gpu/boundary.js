// Browser side of the lesson-11 gates: the clouds() node standalone and bound to a
// CloudBoundaryScheduler, read back for validation/gates/lesson-11.js.
import { RenderTarget, FloatType, Scene, Color, LinearSRGBColorSpace, Vector3 } from 'three/webgpu';
import { CloudFrame } from './CloudFrame.js';
import { readTexture } from './readback.js';
import { physicsContext } from '../../examples/webgpu-weather-volume-clouds/boundary/context.js';
import { physicsInstant } from '../../examples/webgpu-weather-volume-clouds/boundary/time.js';
import { environmentForcingSnapshot } from '../../examples/webgpu-weather-volume-clouds/boundary/forcing.js';
import { lightingTransportSnapshot } from '../../examples/webgpu-weather-volume-clouds/boundary/lighting.js';
import { CloudBoundaryScheduler } from '../../examples/webgpu-weather-volume-clouds/boundary/scheduler.js';
import { CameraViewPublisher } from '../../examples/webgpu-weather-volume-clouds/boundary/presentation.js';

const nextFrame = () => new Promise((r) => requestAnimationFrame(r));

function open(renderer, config, data) {
  const { width, height } = config.camera;
  renderer.setSize(width, height, false);
  const scene = new Scene(); scene.background = new Color().setRGB(...config.background, LinearSRGBColorSpace);
  const frame = new CloudFrame(renderer, config, { scene, weatherMapData: data });
  const out = new RenderTarget(width, height, { type: FloatType, depthBuffer: false });
  return { frame, async step() { await nextFrame(); frame.render(out); }, read: () => readTexture(renderer, frame.sky.outputTarget, width, height), close() { frame.dispose(); out.dispose(); } };
}

const CONTEXT = physicsContext({ contextId: 'lab', version: 1, clockId: 'sim' });
const at = (s) => physicsInstant('sim', s);
const withDensity = (config, patch) => ({ ...config, medium: { ...config.medium, density: { ...config.medium.density, ...patch } } });

export const BOUNDARY_SCENARIOS = {
  /**
   * Standalone vs bound: (a) standalone at `time`; (b) bound to a scheduler fed the node's own
   * standalone snapshots; (c) bound with the wind changing at time/2 (hold) — compared on the Node side
   * with standalone renders at the equivalent constant wind D(t)/t and at the last wind alone; (d) bound
   * with an atmospheric factor T not yet applied, beside standalone renders at E·T and E·T².
   */
  async boundaryBinding(renderer, { config, data, time, wind2, transmittance }) {
    const out = {};
    const render = async (cfg, bind) => {
      const a = open(renderer, cfg, data);
      if (bind) { const s = bind(a.frame.sky); a.frame.sky.bindBoundary(s); }
      else a.frame.sky.time.value = time;
      await a.step();
      const img = await a.read(), info = { builds: a.frame.sky.info.builds, advection: [...a.frame.sky.params.medium.density.advection], offset: [...a.frame.sky.state.displacementOffset] };
      a.close();
      return { img, info };
    };
    const scheduler = (sky) => new CloudBoundaryScheduler({ context: CONTEXT, params: sky.rawParams, mode: 'appearance' });
    out.standalone = await render(config, null);
    // (b) the node's own snapshots at 0 and at `time`
    out.boundSame = await render(config, (sky) => {
      const s = scheduler(sky);
      sky.time.value = 0; const s0 = sky.standaloneSnapshots(CONTEXT, 0); s.step({ instant: at(0), ...s0 });
      sky.time.value = time; const s1 = sky.standaloneSnapshots(CONTEXT, 1); s.step({ instant: at(time), ...s1 });
      s.lastPresentation = s.present(at(time));
      out.snapshots = { forcing: s1.forcing, lighting: s1.lighting };
      return s;
    });
    // (c) the wind changes at time/2: D(time) = v1·time/2 + v2·time/2 under the hold policy
    const v1 = config.medium.density.advection, sun = config.sun;
    out.boundVarying = await render(config, (sky) => {
      const s = scheduler(sky);
      const light = (t, rev) => lightingTransportSnapshot({ context: CONTEXT, snapshotId: 'sky', revision: rev, sampleInstant: at(t), directionToSun: sun.directionToSun.map((x) => x / Math.hypot(...sun.directionToSun)), solarIrradiance: sun.irradiance });
      const wind = (t, v, rev) => environmentForcingSnapshot({ context: CONTEXT, snapshotId: 'wind', revision: rev, sampleInstant: at(t), airVelocity: v });
      s.step({ instant: at(0), forcing: wind(0, v1, 0), lighting: light(0, 0) });
      s.step({ instant: at(time / 2), forcing: wind(time / 2, wind2, 1), lighting: light(time / 2, 0) });
      s.step({ instant: at(time), forcing: wind(time, wind2, 2), lighting: light(time, 0) });
      s.lastPresentation = s.present(at(time));
      out.displacement = [...s.lastPresentation.render.airDisplacement];
      return s;
    });
    const Deq = out.displacement.map((x) => x / time);
    out.standaloneEquivalent = await render(withDensity(config, { advection: Deq }), null);
    out.standaloneLastWind = await render(withDensity(config, { advection: wind2 }), null);
    // (d) an atmospheric factor, not yet in the channel's value: applied once
    out.boundAttenuated = await render(config, (sky) => {
      const s = scheduler(sky);
      const dir = sun.directionToSun.map((x) => x / Math.hypot(...sun.directionToSun));
      const lighting = lightingTransportSnapshot({ context: CONTEXT, snapshotId: 'sky', revision: 0, sampleInstant: at(time), directionToSun: dir, solarIrradiance: sun.irradiance,
        factors: [{ factorId: 'atmosphere.transmittance', version: 3, transmittance }] });
      sky.time.value = time;
      s.step({ instant: at(time), forcing: sky.standaloneSnapshots(CONTEXT).forcing, lighting });
      s.lastPresentation = s.present(at(time));
      return s;
    });
    // Starting at `time` the displacement is 0 (not advection·time): compare against a standalone render at time 0 with the same clock for layer motion (none here).
    const scaled = (k) => ({ ...config, sun: { ...sun, irradiance: sun.irradiance.map((e, c) => e * transmittance[c] ** k) }, medium: { ...config.medium, density: { ...config.medium.density, time: 0, advection: [0, 0, 0] } } });
    const a1 = open(renderer, scaled(1), data); await a1.step(); out.standaloneOnce = { img: await a1.read() }; a1.close();
    const a2 = open(renderer, scaled(2), data); await a2.step(); out.standaloneTwice = { img: await a2.read() }; a2.close();
    return out;
  },

  /**
   * The temporal pass reads its previous/current camera from a CameraViewPublication: `frames` frames
   * of a yawing camera with (a) the node's own publications, (b) app-published ones (same values), (c)
   * a publication whose previous view is always the current (the wrong variant: no camera motion).
   */
  async boundaryCameraView(renderer, { config, data, frames, yawDeg }) {
    const run = async (mode) => {
      const a = open(renderer, config, data), cam = a.frame.camera, pub = new CameraViewPublisher({ source: 'lab-camera' });
      a.frame.sky.frameDeltaTime = 1 / 30;
      for (let k = 0; k < frames; k++) {
        a.frame.sky.state.setFrameIndex(k);             // the same lattice order in every run
        cam.rotateOnWorldAxis(new Vector3(0, 0, 1), (yawDeg * Math.PI) / 180); cam.updateMatrixWorld();
        a.frame.sky.time.value = k / 30;
        if (mode === 'app') a.frame.sky.cameraView = pub.publish(cam, at(k / 30));
        if (mode === 'frozen') { pub.cut(); a.frame.sky.cameraView = pub.publish(cam, at(k / 30)); }
        await a.step();
      }
      const img = await a.read(); a.close();
      return img;
    };
    const own = await run('own'), app = await run('app'), frozen = await run('frozen');
    // A publication set once and reused: the next frame must refuse it (typed, naming the field). Last,
    // since it throws out of a render.
    const a = open(renderer, config, data), pub = new CameraViewPublisher();
    a.frame.sky.cameraView = pub.publish(a.frame.camera, at(0));
    await a.step();
    let stale = null;
    try { await a.step(); } catch (e) { stale = { name: e.name, field: e.field ?? null, code: e.code ?? null }; }
    a.close();
    return { own, app, frozen, stale };
  },
};
