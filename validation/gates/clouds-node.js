// Gates of the clouds() node as an app drives it, GPU readbacks against the CPU oracle or a fresh
// render: the camera moves, the clock runs (advection, per-layer motion, turbulence), the sun moves
// under the shadow product, an occluder moves in the depth buffer, the camera sits 6.4e6 m from the
// origin, and resizes / tier switches leave renderer.info.memory where it started.
import { loadConfigFile } from '../fixtures.js';
import { gate, compareImages, compareWithReference, referenceGates, sig } from './common.js';
import { relativeRmse, maxAbsError, splitRadianceT } from '../metrics.js';
import { renderReferenceParallel } from '../reference/parallel.js';
import { rayBox } from '../reference/integrator.js';
import { validateCloudConfig } from '../../examples/webgpu-weather-volume-clouds/config/index.js';
import { cameraBasis, rayDirection } from '../../examples/webgpu-weather-volume-clouds/camera-model.js';
import { majorantWindow } from '../../examples/webgpu-weather-volume-clouds/majorant/macrocellLayout.js';

export const LESSON = 'clouds-node';

const normalize = (raw, patch = () => {}) => {
  const c = structuredClone(raw); patch(c);
  const r = validateCloudConfig(c);
  if (!r.ok) throw new Error(r.errors.map((e) => e.message).join('; '));
  return r.normalized;
};
const steps = (c) => ({ primarySteps: c.march.primarySteps, lightSteps: c.march.lightSteps, subpixel: c.march.subpixel });
const noGpuErrors = (id, r) => gate(`${id}-no-gpu-errors`, 'WebGPU validation errors', r.errors.length, 0, r.errors.length === 0, r.errors.join(' | ') || undefined);
/** Translation by whole periods of every tiling texture of the fixtures (weather 16 km, shape 3 km, detail 700 m, turbulence 600 m): 19 × 336 km. */
export const FAR_OFFSET = 19 * 336000;

export async function runGates({ lab, log }) {
  const gates = [], tables = [], rows = [];

  // 1. The camera moves over frames: the frame equals a fresh render from the final pose, no rebuild.
  log('  camera motion (weather-coverage-30, macrocells, 6 frames)');
  const cov = loadConfigFile('validation/fixtures/weather-coverage-30.json');
  const moving = normalize(cov.config, (c) => { c.quality = 'high'; c.march = { ...c.march, emptySpaceSkipping: 'macrocells', offset: 'fixed' }; });
  const to = { position: [moving.camera.position[0] + 320, moving.camera.position[1] - 180, moving.camera.position[2] + 90],
    target: moving.camera.target.map((v, i) => v + [900, 400, -150][i]) };
  const cm = await lab.scenario('cameraMotion', { config: moving, data: cov.weatherMap, to, frames: 6 });
  const dMoved = relativeRmse(splitRadianceT(cm.moved).L, splitRadianceT(cm.fresh).L), dT = maxAbsError(splitRadianceT(cm.moved).T, splitRadianceT(cm.fresh).T);
  const dStale = relativeRmse(splitRadianceT(cm.start).L, splitRadianceT(cm.fresh).L);
  gates.push(gate('camera-motion-equals-fresh-render', 'relative RMSE of L, after 6 frames of motion vs a fresh render at the final pose', dMoved, 1e-6, dMoved <= 1e-6));
  gates.push(gate('camera-motion-transmittance', 'max |ΔT|, moved vs fresh', dT, 1e-6, dT <= 1e-6));
  gates.push(gate('camera-motion-stale-pose-is-caught', 'relative RMSE of L, start pose vs final pose (a node that ignored the camera; must exceed 1e-6)', dStale, 1e-6, dStale > 1e-6));
  gates.push(gate('camera-motion-no-rebuilds', 'kernel builds during 6 frames of camera motion', cm.builds, 0, cm.builds === 0));
  gates.push(noGpuErrors('camera-motion', cm));

  // 2. The clock runs at run time: advection, per-layer weather/shape/detail motion and turbulence,
  //    GPU = CPU oracle at that time (Y-up slab).
  log('  time advance (weather-motion-yup, t = 120 s)');
  const yup = loadConfigFile('validation/fixtures/weather-motion-yup.json');
  const T = 120;
  const ta = await lab.scenario('timeAdvance', { config: yup.config, data: yup.weatherMap, time: T });
  const data = { weatherMap: yup.weatherMap, shape: ta.shape, detail: ta.detail };
  const atT = normalize(yup.config, (c) => { c.medium.density.time = T; });
  const refT = await renderReferenceParallel(atT, data, steps(atT)), ref0 = await renderReferenceParallel(yup.config, data, steps(yup.config));
  const cT = compareImages(ta.after, refT), cWrong = compareImages(ta.after, ref0), moved = relativeRmse(splitRadianceT(ta.after).L, splitRadianceT(ta.before).L);
  const TOL = 0.005;   // the GPU–CPU difference at the same time is ~7e-4 (float32 vs float64): a dropped motion term must show above this
  gates.push(gate('time-advance-gpu-vs-cpu', `relative RMSE of L, GPU after sky.time = ${T} s vs CPU oracle at ${T} s`, cT.rmse, TOL, cT.rmse <= TOL));
  gates.push(gate('time-advance-coverage', 'relative RMSE of 1 − T, same', cT.covRmse, TOL, cT.covRmse <= TOL));
  gates.push(gate('time-advance-flux-bias', '|flux bias| of L, same', Math.abs(cT.bias), 0.005, Math.abs(cT.bias) <= 0.005));
  gates.push(gate('time-advance-wrong-time-is-caught', `relative RMSE of L, GPU at ${T} s vs CPU at 0 s (must exceed ${TOL})`, cWrong.rmse, TOL, cWrong.rmse > TOL));
  // Each motion term on its own: the CPU oracle with that term zeroed must miss the GPU image.
  for (const [k, kind] of [[0, 'weather'], [0, 'shape'], [0, 'detail'], [0, 'turbulence'], [1, 'weather'], [1, 'shape']]) {
    const variant = normalize(atT, (c) => { const m = c.medium.density.layers[k].motion; m[kind] = m[kind].map(() => 0); });
    const e = compareImages(ta.after, await renderReferenceParallel(variant, data, steps(variant))).rmse;
    gates.push(gate(`time-advance-layer${k}-${kind}-motion-is-caught`, `relative RMSE of L, GPU vs CPU with layer ${k}'s ${kind} motion dropped (must exceed ${TOL})`, e, TOL, e > TOL));
  }
  gates.push(gate('time-advance-clouds-moved', `relative RMSE of L between t = 0 and t = ${T} s (the clock moves the clouds; must exceed ${TOL})`, moved, TOL, moved > TOL));
  gates.push(gate('time-advance-no-rebuild', 'kernel builds over the run (1 = the first)', ta.builds, 1, ta.builds === 1));
  gates.push(noGpuErrors('time-advance', ta));
  rows.push(['time advance (Y-up slab, motion + turbulence)', `t = ${T} s`, sig(cT.rmse), sig(cWrong.rmse)]);

  // 2a. A Y-up planet (three's axes): GPU vs the CPU oracle.
  log('  Y-up planet (weather-sphere-below with y and z swapped)');
  const zPlanet = loadConfigFile('validation/fixtures/weather-sphere-below.json');
  const swap = (v) => [v[0], v[2], v[1]];
  const yPlanet = normalize(zPlanet.config, (c) => {
    c.camera.position = swap(c.camera.position); c.camera.target = swap(c.camera.target); c.camera.up = [0, 1, 0];
    c.sun.directionToSun = swap(c.sun.directionToSun); c.medium.density.advection = swap(c.medium.density.advection);
    c.medium.density.shell = { ...c.medium.density.shell, planetCenter: swap(c.medium.density.shell.planetCenter), up: 'y' };
  });
  const yp = await compareWithReference(lab, { ...zPlanet, config: yPlanet }, yPlanet, steps(yPlanet));
  gates.push(...referenceGates('planet-yup', yp, { rmse: 0.01, bias: 0.005, label: 'CPU oracle' }));
  rows.push(['Y-up planet (sphere shell, up "y")', 'GPU vs CPU', sig(yp.rmse), '—']);

  // 2b. Macrocells stay conservative while the clock runs: the picture equals the altitude-interval
  //     route and no occupied sample is skipped, across many rebuilds of the grid's time window.
  log('  macrocells over time (weather-coverage-30, windows of 2 texels of travel)');
  const macroT = normalize(cov.config, (c) => { c.quality = 'high'; c.march = { ...c.march, subpixel: 1, offset: 'fixed', emptySpaceSkipping: 'macrocells' }; c.debug = { counters: true, occupiedSkipCheck: true }; });
  const plainT = normalize(macroT, (c) => { c.march.emptySpaceSkipping = 'altitudeIntervals'; c.debug = { counters: false, occupiedSkipCheck: false }; });
  const times = [0, 35, 140, 900, 3600, 86400];
  const mt = await lab.scenario('macrocellsOverTime', { macroConfig: macroT, plainConfig: plainT, data: cov.weatherMap, times });
  let worstL = 0, occupied = 0, skippedTotal = 0;
  for (const st of mt.steps) {
    worstL = Math.max(worstL, relativeRmse(splitRadianceT(st.macro).L, splitRadianceT(st.plain).L));
    occupied += st.occupiedSkipped; skippedTotal += st.skipped;
  }
  const builds = mt.steps.at(-1).builds;
  // The window logic on the CPU: a build at t0 covers [t0, t0 + W]; the next build happens at the first time past it.
  const W = majorantWindow(macroT.medium.density, macroT.march.macrocells.windowTexels);
  let expectedBuilds = 0, end = -Infinity;
  for (const t of times) if (t > end) { expectedBuilds++; end = t + W; }
  gates.push(gate('macrocells-over-time-picture-unchanged', `worst relative RMSE of L, macrocells vs altitude intervals, at t = ${times.join(', ')} s`, worstL, 1e-4, worstL <= 1e-4));
  gates.push(gate('macrocells-over-time-no-occupied-sample-skipped', 'skipped lattice samples with ρ > 0 over every frame (debug counter)', occupied, 0, occupied === 0 && skippedTotal > 0));
  gates.push(gate('macrocells-over-time-rebuilds', `grid builds over ${times.length} frames: one each time the clock leaves the ${W.toFixed(0)} s window (expected ${expectedBuilds})`, builds, expectedBuilds, builds === expectedBuilds));
  gates.push(noGpuErrors('macrocells-over-time', mt));
  const frozen = await lab.scenario('macrocellsOverTime', { macroConfig: macroT, plainConfig: plainT, data: cov.weatherMap, times, freezeGrid: true });
  const frozenSkipped = frozen.steps.reduce((a, st) => a + st.occupiedSkipped, 0);
  gates.push(gate('macrocells-frozen-grid-is-caught', 'occupied samples skipped by a grid built for its first instant and never rebuilt (must exceed 0)', frozenSkipped, 0, frozenSkipped > 0));
  rows.push(['macrocells while the clock runs', `t up to ${times.at(-1)} s, ${builds} grid builds`, sig(worstL), '—']);

  // 3. The sun moves, and the clock runs, under the shadow product: after one refresh per cascade it
  //    agrees with the marched sun for the new state.
  log('  sun move and clock under the shadow product (weather-below)');
  const wb = loadConfigFile('validation/fixtures/weather-below.json');
  const sunB = [-0.5, 0.35, 0.79];
  const tier = (c, mode, sun) => { c.quality = 'high'; c.march = { primarySteps: 64, lightSteps: 16, subpixel: 1, offset: 'fixed', adaptive: false, earlyExit: false }; c.shadow = { mode }; if (sun) c.sun.directionToSun = sun; };
  const mapConfig = normalize(wb.config, (c) => tier(c, 'map'));
  const marchB = normalize(wb.config, (c) => tier(c, 'march', sunB)), marchA = normalize(wb.config, (c) => tier(c, 'march'));
  const n = mapConfig.shadow.cascades;
  const sm = await lab.scenario('shadowChange', { mapConfig, marchConfig: marchB, data: wb.weatherMap, sun: marchB.sun.directionToSun, frames: n });
  const eB = relativeRmse(splitRadianceT(sm.mapLit).L, splitRadianceT(sm.marched).L), eStale = relativeRmse(splitRadianceT(sm.beforeChange).L, splitRadianceT(sm.marched).L);
  const allNewSun = sm.refreshed.at(-1).every((c) => c.sun.every((v, i) => Math.abs(v - marchB.sun.directionToSun[i]) < 1e-6));
  gates.push(gate('sun-move-product-vs-marched-sun', 'relative RMSE of L, shadow product after the sun moved vs the marched sun in the new direction', eB, 0.02, eB <= 0.02));
  gates.push(gate('sun-move-stale-product-is-caught', 'the same against the image lit by the old sun (must exceed 0.02)', eStale, 0.02, eStale > 0.02));
  gates.push(gate('sun-move-every-cascade-refreshed', `cascades carrying the new sun after ${n} frames (round robin)`, allNewSun ? 1 : 0, 1, allNewSun));
  gates.push(noGpuErrors('sun-move', sm));
  rows.push(['sun moves (shadow product, round robin)', `${n} frames`, sig(eB), sig(eStale)]);
  const TT = 150;
  const st = await lab.scenario('shadowChange', { mapConfig, marchConfig: marchA, data: wb.weatherMap, time: TT, frames: n });
  const eT = relativeRmse(splitRadianceT(st.mapLit).L, splitRadianceT(st.marched).L), eTStale = relativeRmse(splitRadianceT(st.beforeChange).L, splitRadianceT(st.marched).L);
  const allNewTime = st.refreshed.at(-1).every((c) => c.builtAt === TT);
  gates.push(gate('clock-product-vs-marched-sun', `relative RMSE of L, shadow product after sky.time = ${TT} s vs the marched sun at ${TT} s`, eT, 0.02, eT <= 0.02));
  gates.push(gate('clock-stale-product-is-caught', `the same against the image at t = 0 (must exceed 0.02)`, eTStale, 0.02, eTStale > 0.02));
  gates.push(gate('clock-every-cascade-refreshed', `cascades built at t = ${TT} s after ${n} frames (round robin)`, allNewTime ? 1 : 0, 1, allNewTime));
  gates.push(noGpuErrors('clock-shadow', st));
  rows.push(['the clock runs (shadow product, round robin)', `${n} frames`, sig(eT), sig(eTStale)]);

  // 3b. Nothing moves: the cadence dispatches no refresh (update "all", the wrong variant, refreshes
  //     every cascade every frame); the clock moved by 95 % of the fine cascade's refreshTexels worth of
  //     wind: still none, and what the lag costs is ≤ 0.5 % (one eighth of the default tier's 4 % budget).
  log('  shadow cadence: still, then a drift below refreshTexels (weather-below)');
  const wind = Math.hypot(...wb.config.medium.density.advection), fineTexel = (2 * mapConfig.shadow.extents[0]) / mapConfig.shadow.resolution;
  const driftSeconds = (0.95 * mapConfig.shadow.refreshTexels * fineTexel) / wind, K = 6;   // the most lag the cadence lets the fine cascade keep
  const allConfig = normalize(wb.config, (c) => { tier(c, 'map'); c.shadow.update = 'all'; });
  const sc = await lab.scenario('shadowCadence', { mapConfig, allConfig, marchConfig: marchA, data: wb.weatherMap, frames: K, driftSeconds });
  const stillRefreshes = sc.cadence.refreshes.reduce((a, b) => a + b, 0), allRefreshes = sc.every.refreshes.reduce((a, b) => a + b, 0);
  const eStill = relativeRmse(splitRadianceT(sc.cadence.still).L, splitRadianceT(sc.every.still).L);
  const eLag = relativeRmse(splitRadianceT(sc.cadence.drift.image).L, splitRadianceT(sc.every.drift.image).L);
  const eLagMarched = relativeRmse(splitRadianceT(sc.cadence.drift.image).L, splitRadianceT(sc.marched).L);
  gates.push(gate('shadow-still-no-refresh', `cascade refreshes over ${K} frames with nothing moving, after the first full refresh (roundRobin)`, stillRefreshes, 0, stillRefreshes === 0));
  gates.push(gate('shadow-still-all-cadence-is-caught', `the same with update "all" (must be ${K} × ${n})`, allRefreshes, K * n, allRefreshes === K * n));
  gates.push(gate('shadow-still-same-image', 'relative RMSE of L, roundRobin (no refresh) vs "all" (refreshed every frame), nothing moving', eStill, 1e-6, eStill <= 1e-6));
  gates.push(gate('shadow-drift-below-tolerance-no-refresh', `cascades refreshed after the clock moved ${driftSeconds.toFixed(2)} s (fine cascade lag ${sc.cadence.drift.lag[0].toFixed(3)} texels < refreshTexels ${mapConfig.shadow.refreshTexels})`, sc.cadence.drift.refreshed, 0, sc.cadence.drift.refreshed === 0 && sc.cadence.drift.lag[0] > 0 && sc.cadence.drift.lag[0] < mapConfig.shadow.refreshTexels));
  gates.push(gate('shadow-drift-lag-vs-fresh', 'relative RMSE of L, the lagging product vs one refreshed at the new time (≤ 1/8 of the default tier\'s budget)', eLag, 5e-3, eLag <= 5e-3));
  gates.push(gate('shadow-drift-lag-vs-marched-sun', 'relative RMSE of L, the lagging product vs the marched sun at the new time (the fresh product\'s gate)', eLagMarched, 0.02, eLagMarched <= 0.02));
  gates.push(noGpuErrors('shadow-cadence', sc));
  rows.push(['the clock moves less than refreshTexels (shadow product, no refresh)', `${driftSeconds.toFixed(2)} s`, sig(eLagMarched), '—']);

  // 4. An occluder in the app's depth buffer hides the clouds behind it, in the frame it moves.
  log('  occluder (lesson 01 slab, a box moving in front of it)');
  gates.push(...await occluderGates(lab));

  // 5. A camera 6.4e6 m from the origin renders the image it renders at the origin (camera-relative maths).
  log('  far from the origin (Y-up slab translated in x; planet translated in z)');
  for (const [id, fx, axis] of [['slab-yup', yup, 0], ['planet', loadConfigFile('validation/fixtures/weather-sphere-below.json'), 2]]) {
    const shift = (c, s) => { c.camera.position[axis] += s; c.camera.target[axis] += s;
      const d = c.medium.density;
      if (d.shell.kind === 'sphere') d.shell.planetCenter = d.shell.planetCenter.map((v, i) => (i === axis ? v + s : v));
      else d.weatherMap.origin[0] += s; };
    const near = await lab.render(fx.config, fx.weatherMap);
    const far = await lab.render(normalize(fx.config, (c) => shift(c, FAR_OFFSET)), fx.weatherMap);
    // What float32 world coordinates would lose there: the camera off by one float32 ulp at 6.4e6 m (0.5 m).
    const ulp = await lab.render(normalize(fx.config, (c) => { c.camera.position[axis] += 0.5; c.camera.target[axis] += 0.5; }), fx.weatherMap);
    const e = relativeRmse(splitRadianceT(far.radiance).L, splitRadianceT(near.radiance).L);
    const eUlp = relativeRmse(splitRadianceT(ulp.radiance).L, splitRadianceT(near.radiance).L);
    gates.push(gate(`far-from-origin-${id}`, `relative RMSE of L, camera ${FAR_OFFSET / 1e6} × 10⁶ m from the origin vs at the origin`, e, 1e-5, e <= 1e-5));
    gates.push(gate(`far-from-origin-${id}-half-metre-is-caught`, 'the same for the camera moved 0.5 m (one float32 ulp at that distance; must exceed 1e-5)', eUlp, 1e-5, eUlp > 1e-5));
    rows.push([`camera ${FAR_OFFSET} m from the origin (${id})`, '—', sig(e), sig(eUlp)]);
  }

  // 6. Resizes and tier switches return renderer.info.memory to its start; motion rebuilds nothing.
  log('  100 resizes, 20 tier switches (weather-coverage-30)');
  const cyc = normalize(cov.config, (c) => { c.quality = 'high'; c.march = { ...c.march, subpixel: 1, emptySpaceSkipping: 'macrocells' }; c.shadow = { mode: 'map' }; });
  const qualities = ['default', 'high'], switches = 20;
  const mc = await lab.scenario('memoryCycles', { config: cyc, data: cov.weatherMap, resizes: 100, switches,
    sizes: [[64, 40], [33, 17], [120, 70], [40, 24]], qualities });
  // Every change of tier is one rebuild; setting the tier it already has is none.
  const sequence = [cyc.quality, ...Array.from({ length: switches }, (_, k) => qualities[k % qualities.length]), cyc.quality];
  const changes = sequence.slice(1).filter((q, k) => q !== sequence[k]).length;
  const KEYS = ['textures', 'texturesSize', 'renderTargets', 'programs', 'uniformBuffers', 'storageAttributes', 'geometries', 'attributes'];
  const diff = (a, b) => KEYS.filter((k) => a[k] !== b[k]).map((k) => `${k} ${a[k]} → ${b[k]}`);
  const dResize = diff(mc.start, mc.afterResize), dSwitch = diff(mc.start, mc.afterSwitch), dEnd = diff(mc.base, mc.end);
  gates.push(gate('resize-100-memory-returns', `renderer.info.memory fields changed after 100 resizes (${mc.resizeCount} reallocations)`, dResize.length, 0, dResize.length === 0, dResize.join('; ') || undefined));
  gates.push(gate('resize-100-no-rebuild', 'kernel builds caused by 100 resizes', mc.buildsAfterResize - mc.buildsStart, 0, mc.buildsAfterResize === mc.buildsStart));
  gates.push(gate('quality-switch-20-memory-returns', 'renderer.info.memory fields changed after 20 tier switches and back', dSwitch.length, 0, dSwitch.length === 0, dSwitch.join('; ') || undefined));
  gates.push(gate('quality-switch-20-rebuilds', `kernel builds caused by ${changes} changes of tier (one each)`, mc.buildsAfterSwitch - mc.buildsAfterResize, changes, mc.buildsAfterSwitch - mc.buildsAfterResize === changes));
  gates.push(gate('camera-motion-10-no-rebuild', 'kernel builds caused by 10 frames of camera motion', mc.buildsAfterMotion - mc.buildsAfterSwitch, 0, mc.buildsAfterMotion === mc.buildsAfterSwitch));
  const allocated = mc.start.textures - mc.base.textures, expected = mc.resources.length + 3;
  gates.push(gate('gpu-textures-are-the-registry', `GPU textures the frame allocated (renderer.info.memory) vs the node's resources() (${mc.resources.length}: ${mc.resources.join(', ')}) + the app's 3 targets`, allocated, expected, allocated === expected));
  gates.push(gate('dispose-memory-returns', 'renderer.info.memory fields changed from before the node to after its dispose()', dEnd.length, 0, dEnd.length === 0, dEnd.join('; ') || undefined));
  gates.push(noGpuErrors('memory-cycles', mc));
  tables.push({ title: 'The node under change (GPU readback vs the CPU oracle or a fresh render; each wrong variant must fail the same tolerance)',
    columns: ['scenario', 'change', 'error (relative RMSE of L)', 'wrong variant'], rows });
  tables.push({ title: 'renderer.info.memory around 100 resizes and 20 tier switches (weather-coverage-30, high tier, macrocells, shadow product)',
    columns: ['moment', ...KEYS], rows: [['before the node', ...KEYS.map((k) => mc.base[k])], ['first frame', ...KEYS.map((k) => mc.start[k])],
      ['after 100 resizes', ...KEYS.map((k) => mc.afterResize[k])], ['after 20 switches and back', ...KEYS.map((k) => mc.afterSwitch[k])], ['after dispose()', ...KEYS.map((k) => mc.end[k])]] });
  return { gates, tables, images: [], bundles: [] };
}

/** Lesson 01's slab behind a box that moves between two frames. */
async function occluderGates(lab) {
  const fx = loadConfigFile('lessons/01-beer-lambert/scene.json');
  const config = normalize(fx.config, (c) => { c.camera.width = 48; c.camera.height = 30; });
  const box = [700, 700, 900], poses = [[-700, -4000, 350], [700, -4000, 350]];
  const r = await lab.scenario('occluder', { config, data: null, box, poses });
  const cam = config.camera, basis = cameraBasis(cam), W = cam.width, H = cam.height;
  const covered = (pose, x, y) => {
    const d = rayDirection(basis, x + 0.5, y + 0.5, W, H);
    const [t0, t1] = rayBox(basis.origin, d, pose.map((v, i) => v - box[i] / 2), pose.map((v, i) => v + box[i] / 2));
    return t1 > t0 && t0 > cam.near ? d : null;
  };
  const last = r.frames[1];
  let hidden = 0, leaked = 0, vacated = 0, empty = 0;
  for (let y = 0; y < H; y++) for (let x = 0; x < W; x++) {
    const k = 4 * (y * W + x), L = last[k] + last[k + 1] + last[k + 2], Tr = last[k + 3];
    if (covered(poses[1], x, y)) { hidden++; if (L > 1e-6 || Tr < 1 - 1e-6) leaked++; }
    else if (covered(poses[0], x, y)) {
      const d = rayDirection(basis, x + 0.5, y + 0.5, W, H);
      if (d[2] > 0.05) { vacated++; if (!(L > 0) || !(Tr < 1)) empty++; }
    }
  }
  return [
    gate('occluder-hides-clouds', `pixels behind the box (at its new position) with any cloud radiance or attenuation, of ${hidden}`, leaked, 0, leaked === 0 && hidden > 20),
    gate('occluder-vacated-pixels-show-clouds', `pixels the box left (looking up into the slab) without clouds in the same frame, of ${vacated}`, empty, 0, empty === 0 && vacated > 10),
    noGpuErrors('occluder', r),
  ];
}
