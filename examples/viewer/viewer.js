// A live cloud viewer for the lesson pages, the quickstart's big sibling: an ordinary three.js app —
// a renderer presenting to a canvas at the page's width, a Y-up scene in metres with a ground and a
// DirectionalLight sun, OrbitControls, a RenderPipeline — plus clouds() exactly as the README adds
// them, a lil-gui panel (animation, wind, sun, coverage, tier, and the lesson's own controls) and a
// line of numbers (GPU ms, density fetches per pixel). Each lesson passes its params and controls.
// Behind the clouds: three's SkyMesh (a Preetham-style analytic sky, not a full atmosphere), its sun
// tied to the cloud sun and its painted 2-D clouds off; it writes no depth, so the clouds see the
// far plane there. Its HemisphereLight is the clouds' sky and ground light (`sky` input).
//
// Dynamic resolution: on a slow device the render scale drops (down to 1/8) until a frame takes
// < 60 ms, and rises again when there is headroom; `?scale=s` in the URL fixes it.
import * as THREE from 'three/webgpu';
import { pass } from 'three/tsl';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { SkyMesh } from 'three/addons/objects/SkyMesh.js';
import GUI from 'three/addons/libs/lil-gui.module.min.js';
import { clouds, createCloudRenderer, CloudCapabilityError, NODE_DEFAULTS } from 'webgpu-volumetric-clouds';
import { createStats } from './stats.js';
import { viewerTestHooks } from './hooks.js';

const DEG = Math.PI / 180;
const isObj = (v) => v !== null && typeof v === 'object' && !Array.isArray(v) && !ArrayBuffer.isView(v) && !v.isTexture && !v.isObject3D;
/** A patch value that removes the key, so the node's own default for it (e.g. the tier's) applies again. */
export const UNSET = Symbol('unset');
/** Deep merge for params patches (objects merge, arrays and values replace, UNSET removes). */
// A patch object over a missing (or non-object) value merges into {}, so an UNSET inside it removes nothing instead of being passed on.
export const mergeParams = (a, b) => (isObj(b) ? Object.fromEntries([...new Set([...Object.keys(isObj(a) ? a : {}), ...Object.keys(b)])]
  .filter((k) => b[k] !== UNSET).map((k) => [k, k in b ? mergeParams(isObj(a) ? a[k] : undefined, b[k]) : a[k]])) : b === undefined ? a : b);

/**
 * @param {HTMLElement} container
 * @param {object} o
 * @param {object} [o.params] clouds() params (the viewer supplies the sun)
 * @param {{ position: number[], target: number[], fov?: number, near?: number, far?: number }} [o.view]
 * @param {{ elevation?: number, azimuth?: number, intensity?: number }} [o.sun] degrees, W m⁻²
 * @param {{ speed?: number, direction?: number }} [o.wind] m/s, degrees from +x toward +z
 * @param {{ min: number, max: number }} [o.altitude] a camera-altitude slider (m), for lessons about below / inside / above
 * @param {(scene: THREE.Scene) => void} [o.scene] extra geometry
 * @param {(gui: GUI, viewer: object) => void} [o.controls] the lesson's own panel entries
 * @param {{ label: string, patch: (on: boolean) => object, on?: boolean }} [o.technique] the lesson's before/after switch
 * @param {(viewer: object) => void} [o.afterUpdate] after a params change (e.g. rebind a shadow receiver after a rebuild)
 * @param {(viewer: object, dt: number) => void} [o.beforeRender] every frame before the render (e.g. an environment coordinator's tick)
 * @param {{ label: string, low: number, high: number, apply: (viewer: object, value: number) => void, expect: string }} [o.probe]
 *   one panel parameter and what the lesson says it does (checked by the viewer gates)
 * @param {(viewer: object) => Promise<Array<{ id: string, metric: string, value: number, threshold: number, pass: boolean }>>} [o.checks]
 *   the lesson's own checks of the running viewer (run by the viewer gates after the probe; the viewer must be left as found)
 */
export async function createViewer(container, o = {}) {
  const wrap = document.createElement('div'); wrap.className = 'viewer';
  const stage = document.createElement('div'); stage.className = 'viewer-stage';
  const line = document.createElement('p'); line.className = 'viewer-stats';
  const panel = document.createElement('div'); panel.className = 'viewer-panel';
  wrap.append(stage, line, panel); container.append(wrap);

  let renderer;
  try { renderer = await createCloudRenderer({ trackTimestamp: true }); } catch (e) {
    if (e instanceof CloudCapabilityError) line.textContent = `This viewer needs WebGPU: ${e.message}`;
    throw e;
  }
  const fixedScale = Number(new URLSearchParams(location.search).get('scale')) || null;
  const viewer = { renderer, scale: fixedScale ?? Math.min(devicePixelRatio, 1), fixedScale, paused: false, timeSpeed: 1, simTime: 0, frames: 0, options: o };
  const width = () => Math.max(160, Math.floor(stage.clientWidth || container.clientWidth || 640));
  const height = () => Math.max(120, Math.round(width() * 9 / 16));
  renderer.setPixelRatio(viewer.scale);
  renderer.setSize(width(), height());
  stage.append(renderer.domElement);

  // An ordinary Y-up scene in metres.
  const scene = new THREE.Scene();
  scene.background = new THREE.Color().setRGB(0.3, 0.5, 0.85, THREE.LinearSRGBColorSpace);
  const v = { position: [0, 80, 0], target: [2000, 900, -3000], fov: 60, near: 1, far: 50000, ...o.view };
  const camera = new THREE.PerspectiveCamera(v.fov, width() / height(), v.near, v.far);
  camera.position.fromArray(v.position);
  const controls = new OrbitControls(camera, renderer.domElement);
  controls.target.fromArray(v.target); controls.update(); controls.saveState();   // reset() returns to the lesson's view
  const ground = new THREE.Mesh(new THREE.PlaneGeometry(2e5, 2e5), new THREE.MeshStandardNodeMaterial({ color: new THREE.Color().setRGB(0.09, 0.11, 0.06, THREE.LinearSRGBColorSpace) }));
  ground.rotation.x = -Math.PI / 2;
  const hemisphere = new THREE.HemisphereLight(0x9ab8e8, 0x3a3020, 0.6);
  scene.add(ground, hemisphere);
  const sun = new THREE.DirectionalLight(0xffffff, o.sun?.intensity ?? 3);
  scene.add(sun, sun.target);
  const skyMesh = new SkyMesh();
  skyMesh.scale.setScalar(v.far);            // a unit box: its corners stay at 0.87·far, inside the frustum
  skyMesh.cloudCoverage.value = 0;           // the volumetric clouds replace its painted ones
  skyMesh.frustumCulled = false;
  scene.add(skyMesh);
  o.scene?.(scene);
  viewer.sunAngles = { elevation: o.sun?.elevation ?? 35, azimuth: o.sun?.azimuth ?? 140 };
  const placeSun = () => {
    const e = viewer.sunAngles.elevation * DEG, a = viewer.sunAngles.azimuth * DEG;
    const toSun = new THREE.Vector3(Math.cos(e) * Math.sin(a), Math.sin(e), Math.cos(e) * Math.cos(a));
    sun.target.position.copy(camera.position);
    sun.position.copy(toSun).multiplyScalar(1000).add(camera.position);
    skyMesh.sunPosition.value.copy(toSun);   // the sky's sun is the cloud sun
  };
  placeSun();

  // The clouds, as the README adds them, with the cost counters compiled for the panel's numbers.
  viewer.wind = { speed: o.wind?.speed ?? 10, direction: o.wind?.direction ?? 20 };
  const windPatch = () => ({ medium: { density: { advection: [viewer.wind.speed * Math.cos(viewer.wind.direction * DEG), 0, viewer.wind.speed * Math.sin(viewer.wind.direction * DEG)] } } });
  viewer.params = mergeParams(o.params ?? {}, { debug: { counters: true } });
  // A lesson that names no density gets the node's default sky (so the wind patch has a weather density to blow).
  if (!viewer.params.medium?.density) viewer.params = mergeParams(viewer.params, { medium: { density: structuredClone(NODE_DEFAULTS.medium.density) } });
  if ((viewer.params.medium?.density?.kind ?? 'weather') === 'weather') viewer.params = mergeParams(viewer.params, windPatch());
  if (o.technique) viewer.params = mergeParams(viewer.params, o.technique.patch(o.technique.on ?? true));
  const scenePass = pass(scene, camera);
  const sky = clouds(scenePass.getTextureNode('depth'), camera, { ...viewer.params, sun, sky: hemisphere });
  const pipeline = new THREE.RenderPipeline(renderer);
  pipeline.outputNode = sky.over(scenePass.getTextureNode());
  Object.assign(viewer, { scene, camera, controls, sun, hemisphere, skyMesh, sky, scenePass, pipeline, placeSun, windPatch });
  /**
   * Apply a params patch (merged); the node decides whether it is a uniform change or a rebuild.
   * Invalid params (e.g. layers moved into each other) are shown under the canvas and not applied.
   */
  viewer.update = (patch) => {
    const next = mergeParams(viewer.params, patch);
    try { sky.setParams({ ...next, sun, sky: hemisphere }); } catch (e) {
      viewer.lastError = e.errors ? e.errors.map((x) => x.message).join('; ') : String(e.message ?? e);
      return false;
    }
    viewer.params = next; viewer.lastError = null;
    o.afterUpdate?.(viewer);
    return true;
  };

  // The panel: the same for every lesson, then the lesson's own controls.
  const gui = new GUI({ container: panel, title: o.title ?? 'Clouds' });
  const anim = gui.addFolder('Animation');
  anim.add(viewer, 'paused').name('pause');
  anim.add(viewer, 'timeSpeed', 0, 200, 1).name('time speed (×)');
  if ((viewer.params.medium?.density?.kind ?? 'weather') === 'weather') {
    // The wind blows a weather density; a lesson may swap in a box or grid (lesson 10), which has none.
    const blow = () => viewer.params.medium.density.kind === 'weather' && viewer.update(windPatch());
    anim.add(viewer.wind, 'speed', 0, 60, 1).name('wind (m/s)').onChange(blow);
    anim.add(viewer.wind, 'direction', 0, 360, 1).name('wind direction (°)').onChange(blow);
  }
  if (o.altitude) {   // a fly control for lessons about being below, inside or above the clouds
    const cam = gui.addFolder('Camera');
    const fly = { altitude: camera.position.y };
    cam.add(fly, 'altitude', o.altitude.min, o.altitude.max, 10).name('camera altitude (m)').onChange((y) => {
      const dy = y - camera.position.y;
      camera.position.y += dy; controls.target.y += dy; controls.update(); placeSun();
    });
  }
  const sunFolder = gui.addFolder('Sun');
  sunFolder.add(viewer.sunAngles, 'elevation', 1, 89, 0.5).name('elevation (°)').onChange(placeSun);
  sunFolder.add(viewer.sunAngles, 'azimuth', 0, 360, 1).name('azimuth (°)').onChange(placeSun);
  sunFolder.add(sun, 'intensity', 0, 20, 0.1).name('irradiance (W m⁻²)');
  const look = gui.addFolder('Clouds');
  if (viewer.params.medium?.density?.kind !== 'box' && viewer.params.medium?.density?.kind !== 'grid') look.add(sky.coverage, 'value', 0, 3, 0.01).name('coverage ×');
  look.add({ quality: sky.params.quality }, 'quality', ['reference', 'ultra', 'high', 'default', 'reduced']).name('tier').onChange((q) => viewer.update({ quality: q }));
  if (o.technique) gui.add({ on: o.technique.on ?? true }, 'on').name(o.technique.label).onChange((on) => viewer.update(o.technique.patch(on)));
  o.controls?.(gui.addFolder('This lesson'), viewer);
  viewer.gui = gui;

  const stats = createStats(line, { renderer, sky, viewer });
  viewer.stats = stats;
  let lastFrame = performance.now(), slow = 0, fast = 0;
  viewer.loop = (now) => {
    const dt = Math.min(0.1, (now - lastFrame) / 1000);
    if (!viewer.fixedScale) {   // dynamic resolution, with hysteresis
      if (dt > 0.06) { slow++; fast = 0; } else if (dt < 0.03) { fast++; slow = 0; }
      if (slow > 5 && viewer.scale > 0.125) { viewer.scale = Math.max(0.125, viewer.scale * 0.75); renderer.setPixelRatio(viewer.scale); slow = 0; }
      if (fast > 60 && viewer.scale < Math.min(devicePixelRatio, 2)) { viewer.scale = Math.min(devicePixelRatio, 2, viewer.scale * 1.25); renderer.setPixelRatio(viewer.scale); fast = 0; }
    }
    lastFrame = now;
    if (!viewer.paused) viewer.simTime += dt * viewer.timeSpeed;
    sky.time.value = viewer.simTime;
    controls.update();
    o.beforeRender?.(viewer, viewer.paused ? 0 : dt * viewer.timeSpeed);
    skyMesh.position.copy(camera.position);   // the sky box follows the camera (it is at infinity)
    pipeline.render();
    viewer.frames++;
    stats.tick(now);
  };
  renderer.setAnimationLoop(viewer.loop);
  const resize = () => {
    camera.aspect = width() / height(); camera.updateProjectionMatrix();
    renderer.setSize(width(), height());
  };
  addEventListener('resize', resize);
  viewer.dispose = () => {
    renderer.setAnimationLoop(null); removeEventListener('resize', resize);
    gui.destroy(); controls.dispose(); sky.dispose(); scenePass.dispose(); pipeline.dispose(); renderer.dispose(); wrap.remove();
  };
  Object.assign(viewer, viewerTestHooks(viewer));
  return viewer;
}
