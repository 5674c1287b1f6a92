// Lesson 11 viewer: the clouds bound to an environment boundary. A small coordinator (environment.js)
// owns the clock, a gusting wind and the sun with its atmospheric transmittance; every 0.25 s of
// simulated time it publishes snapshots, the scheduler latches them, evolves the cloud state, derives
// the causal precipitation and commits; the node renders the committed state; a rain consumer
// (rain.js) reads only the committed emission. The line under the panel shows the generations.
import { CloudBoundaryScheduler, physicsInstant } from 'webgpu-volumetric-clouds';
import { createViewer } from '../../examples/viewer/viewer.js';
import { EnvironmentCoordinator } from './environment.js';
import { RainConsumer } from './rain.js';

export default async (container) => {
  let env = null, scheduler = null, rain = null;
  const info = document.createElement('p'); info.className = 'viewer-stats';
  const lesson = { atmosphere: 0.25, bound: true };
  const viewer = await createViewer(container, {
    title: '11 — The environment boundary',
    params: { quality: 'default' },   // the node's default sky: one cumulus layer (W_cap ≈ 0.13 kg m⁻² fully covered: it rains)
    view: { position: [0, 120, 0], target: [3000, 900, -4000] },
    sun: { elevation: 30, azimuth: 140 },
    wind: { speed: 12, direction: 20 },
    scene: (scene) => { rain = new RainConsumer(scene); },
    beforeRender(v, dt) {
      if (!env) return;
      env.atmosphereOpticalDepth = lesson.atmosphere;
      // The panel's coverage is an authored weather input. The bound node writes the committed value back
      // into sky.coverage every frame, so a difference here is a panel edit: hand it over and step now.
      if (v.sky.coverage.value !== scheduler.committed.density.coverageScale) { scheduler.coverageScale = v.sky.coverage.value; env.nextStep = 0; }
      const tick = env.tick(dt);
      if (tick) scheduler.step(tick);
      scheduler.present(physicsInstant('sim', env.time));
      rain.consume(scheduler.committedEmission(), env.time);
      rain.update(v.camera, dt);
      const c = scheduler.committed, e = c.emission;
      info.textContent = `t ${env.time.toFixed(1)} s · density gen ${c.versions.density} · emission gen ${c.versions.emission} · lighting gen ${c.versions.lightingInput}`
        + ` · wind ${Math.hypot(...c.density.airVelocity).toFixed(1)} m/s · rain ${e ? (e.totalMass / (e.emissionInterval.end - e.emissionInterval.start)).toFixed(0) : 0} kg/s over the tile`
        + ` · delivered ${rain.ledger.delivered.toExponential(2)} kg`;
    },
    controls(gui, v) {
      gui.add(lesson, 'atmosphere', 0, 1, 0.01).name('air optical depth τ').onChange(() => { if (env) env.nextStep = 0; });   // publish at once
      gui.add(lesson, 'bound').name('bound (off: standalone)').onChange((on) => (on ? v.sky.bindBoundary(scheduler) : v.sky.unbindBoundary()));
    },
    probe: { label: 'air optical depth τ (0.8 → 0)', low: 0.8, high: 0, expect: 'radiance-up', apply: (v, x) => { lesson.atmosphere = x; env.nextStep = 0; } },
  });
  env = new EnvironmentCoordinator({ sun: viewer.sun, wind: viewer.wind });
  scheduler = new CloudBoundaryScheduler({ context: env.context, params: viewer.sky.rawParams, mode: 'causal' });
  const first = env.tick(0);
  scheduler.step(first); scheduler.present(first.instant);
  viewer.sky.bindBoundary(scheduler);
  Object.assign(viewer, { environment: env, scheduler, rain });
  container.querySelector('.viewer')?.append(info);
  return viewer;
};
