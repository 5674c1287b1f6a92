// Lesson 09 viewer: the reduced route (one pixel per block, no history) upsampled to full resolution,
// depth-aware or blind bilinear, with a dark mast in front of the clouds so the silhouette shows what
// the guide buys; the panel also switches to the sparse route of lesson 08, and turns on three's
// TRAANode after the clouds (the README's wiring), with the clouds following the camera without its
// jitter or, the wrong variant, with it. The probe: the reduced route's fetches per output pixel fall
// against marching every pixel. The viewer's own checks: under the TAA the camera is jittered and the
// clouds' camera is not ("follow" is).
import * as THREE from 'three/webgpu';
import { mrt, output, velocity } from 'three/tsl';
import { traa } from 'three/addons/tsl/display/TRAANode.js';
import { createViewer } from '../../examples/viewer/viewer.js';

const route = (on) => ({ temporal: on ? { route: 'reduced', scale: 4, upsample: 'depthAware' } : { route: 'full' } });

/**
 * three's TRAANode after the clouds, on or off: the scene pass writes velocity for it from the start,
 * so the toggle only swaps the pipeline's output. One TRAANode serves the viewer's life: three r185's
 * TRAANode.dispose() leaves the render target traa() made for its input (convertToTexture) and its
 * previous-depth texture, so a node per toggle leaked a render target and 3 textures each time (the
 * viewer gate's memory check caught it). Turned on again, its history is stale until its colour clamp
 * and the depth test let it go (a few frames). Its targets are allocated on its first frame: the viewer
 * gates run the checks below (which turn it on) before the panel's memory cycle, so the cycle compares
 * like with like.
 */
export function hostTAA(v) {
  v.scenePass.setMRT(mrt({ output, velocity }));
  const depth = v.scenePass.getTextureNode('depth'), motion = v.scenePass.getTextureNode('velocity');   // asking makes the pass's velocity texture, which the MRT writes
  const plain = v.pipeline.outputNode;
  v.pipeline.needsUpdate = true;
  let node = null;
  const dispose = v.dispose;
  v.dispose = () => { node?.dispose(); node?.beautyNode.renderTarget?.dispose(); dispose(); };
  return (on) => {
    if (on) node ??= traa(plain, depth, motion, v.camera);
    v.pipeline.outputNode = on ? node : plain;
    v.pipeline.needsUpdate = true;     // outputNode is a plain property: the pipeline rebuilds on this flag
    // r185's setViewOffset sets camera.aspect to the jitter frame's ratio (NaN on TRAANode's first frame)
    // and clearViewOffset leaves it: give the camera the canvas's aspect back, as the viewer's resize does.
    if (!on) { const c = v.renderer.domElement; v.camera.aspect = (c.clientWidth || c.width) / (c.clientHeight || c.height); v.camera.updateProjectionMatrix(); }
  };
}

/**
 * Under the TAA, per frame: the largest offset term of the camera's projection while TRAANode had
 * jittered it (P02, read as setViewOffset returns), and of the projection the clouds marched with
 * (their ray offset, CloudState.setCamera). "remove": the clouds' stays 0 while the camera's is not;
 * "follow" (the wrong variant) carries the jitter. Then the viewer is put back.
 */
export async function taaChecks(v) {
  const { camera, sky } = v, ui = v.taaUI, was = { on: ui.on, hostJitter: ui.hostJitter };
  const setOffset = camera.setViewOffset, own = Object.getOwnPropertyDescriptor(camera, 'setViewOffset');
  let cameraJitter = 0;
  camera.setViewOffset = function (...a) {
    setOffset.apply(this, a);
    const p = this.projectionMatrix.elements;     // TRAANode's first frame is NaN (no size yet): not a jitter
    if (Number.isFinite(p[8]) && Number.isFinite(p[9])) cameraJitter = Math.max(cameraJitter, Math.abs(p[8]), Math.abs(p[9]));
  };
  const marched = () => Math.max(Math.abs(sky.state.uniforms.rayOffset.value.x), Math.abs(sky.state.uniforms.rayOffset.value.y));
  const run = async (hostJitter) => {
    v.setTAA(false); v.update({ temporal: { hostJitter } });
    cameraJitter = 0;
    const skipped = sky.info.skippedFrames;
    v.setTAA(true);
    let clouds = 0;
    for (let k = 0; k < 6; k++) { await v.waitFrames(1); clouds = Math.max(clouds, marched()); }
    return { camera: cameraJitter, clouds, skipped: sky.info.skippedFrames - skipped };
  };
  let remove, follow;
  try { remove = await run('remove'); follow = await run('follow'); } finally {
    if (own) Object.defineProperty(camera, 'setViewOffset', own); else delete camera.setViewOffset;   // the camera's own method again
    v.setTAA(false); v.update({ temporal: { hostJitter: was.hostJitter } }); v.setTAA(was.on);
  }
  const e = (x) => x.toExponential(2);
  return [
    { id: 'taa-jitters-camera', metric: `largest projection offset term (P02, P12) of the camera while TRAANode jittered it, 6 frames (must be > 1e-4: the TAA is on)`, value: remove.camera, threshold: 1e-4, pass: remove.camera > 1e-4 },
    { id: 'taa-clouds-unjittered', metric: `the same of the projection the clouds marched with, hostJitter "remove" (camera's ${e(remove.camera)}; must be 0)`, value: remove.clouds, threshold: 0, pass: remove.clouds === 0 && remove.camera > 1e-4 },
    { id: 'taa-follow-is-jittered', metric: `the same with hostJitter "follow", the wrong variant (must be > 1e-4: the check above can fail)`, value: follow.clouds, threshold: 1e-4, pass: follow.clouds > 1e-4 },
    { id: 'taa-skips-at-most-first-frame', metric: `frames the clouds skipped after turning the TAA on, "remove" then "follow" (TRAANode r185's first frame has camera.aspect NaN; at most 1 each)`, value: Math.max(remove.skipped, follow.skipped), threshold: 1, pass: remove.skipped <= 1 && follow.skipped <= 1 },
  ];
}

export default async (container) => {
  const state = { route: 'reduced', scale: 4, upsample: 'depthAware' };
  const temporal = () => ({ temporal: { route: state.route, scale: state.scale, upsample: state.upsample } });
  const taaUI = { on: false, hostJitter: 'remove' };
  const viewer = await createViewer(container, {
    title: '09 — Depth-aware upsample',
    params: { quality: 'default' },
    view: { position: [0, 60, 0], target: [3000, 1800, -5000] },
    sun: { elevation: 25, azimuth: 140 },
    technique: { label: 'reduced ¼ + depth-aware upsample', patch: route, on: true },
    controls(gui, v) {
      gui.add(state, 'route', ['full', 'reduced', 'sparse']).name('route').onChange(() => v.update(temporal()));
      gui.add(state, 'scale', [2, 4]).name('block (pixels)').onChange(() => v.update(temporal()));
      gui.add(state, 'upsample', ['depthAware', 'bilinear']).name('upsample').onChange(() => v.update(temporal()));
      gui.add(taaUI, 'on').name('host TAA (three TRAANode)').onChange((on) => v.setTAA(on));
      gui.add(taaUI, 'hostJitter', ['remove', 'follow']).name('clouds under the TAA\'s jitter').onChange((m) => v.update({ temporal: { hostJitter: m } }));
    },
    probe: { label: 'reduced route (0 full, 1 reduced ¼)', low: 0, high: 1, expect: 'fetches-down', apply: (v, on) => v.update(route(on === 1)) },
    checks: taaChecks,
  });
  viewer.setTAA = hostTAA(viewer);
  viewer.taaUI = taaUI;
  // A mast and a crossbar 300 m ahead: thin geometry in front of the clouds (its silhouette is the test).
  const mat = new THREE.MeshStandardNodeMaterial({ color: 0x202428, roughness: 0.9 });
  const mast = new THREE.Mesh(new THREE.BoxGeometry(4, 160, 4), mat), bar = new THREE.Mesh(new THREE.BoxGeometry(90, 3, 3), mat);
  mast.position.set(150, 80, -260); bar.position.set(150, 140, -260);
  viewer.scene.add(mast, bar);
  return viewer;
};
