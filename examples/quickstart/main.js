// Quickstart: an ordinary three.js scene (ground, a few boxes, a DirectionalLight, OrbitControls)
// plus clouds. The lines between the region markers are the README's quickstart, verbatim.
import * as THREE from 'three/webgpu';
import { pass } from 'three/tsl';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { SkyMesh } from 'three/addons/objects/SkyMesh.js';
import { clouds } from 'webgpu-volumetric-clouds';

const renderer = new THREE.WebGPURenderer({ antialias: false });
renderer.setPixelRatio(Math.min(devicePixelRatio, 2));
renderer.setSize(innerWidth, innerHeight);
document.body.append(renderer.domElement);
await renderer.init();

// The scene, in metres: a Y-up world (three's default).
const scene = new THREE.Scene();
scene.background = new THREE.Color(0.35, 0.55, 0.9);
const camera = new THREE.PerspectiveCamera(60, innerWidth / innerHeight, 1, 20000);
camera.position.set(0, 60, 420);
const controls = new OrbitControls(camera, renderer.domElement);
controls.target.set(0, 120, 0);
const ground = new THREE.Mesh(new THREE.PlaneGeometry(20000, 20000), new THREE.MeshStandardNodeMaterial({ color: 0x556b3a }));
ground.rotation.x = -Math.PI / 2;
scene.add(ground);
for (const [x, z, h] of [[-120, -60, 80], [40, -140, 160], [150, 20, 60]]) {
  const box = new THREE.Mesh(new THREE.BoxGeometry(60, h, 60), new THREE.MeshStandardNodeMaterial({ color: 0xb0a898 }));
  box.position.set(x, h / 2, z);
  scene.add(box);
}
const sun = new THREE.DirectionalLight(0xffffff, 3);
sun.position.set(500, 600, 620);
scene.add(sun, new THREE.HemisphereLight(0x9ab8e8, 0x3a3020, 0.6));
// A sky behind the clouds: SkyMesh with its sun on the DirectionalLight and its painted clouds off.
const skyMesh = new SkyMesh();   // a box at 0.87·far around the origin; the orbit stays near it
skyMesh.scale.setScalar(camera.far);
skyMesh.cloudCoverage.value = 0;
skyMesh.sunPosition.value.copy(sun.position).normalize();
skyMesh.frustumCulled = false;
scene.add(skyMesh);

// #region quickstart
const scenePass = pass(scene, camera);
const sky = clouds(scenePass.getTextureNode('depth'), camera, { sun });
const pipeline = new THREE.RenderPipeline(renderer);
pipeline.outputNode = sky.over(scenePass.getTextureNode());
renderer.setAnimationLoop((ms) => {
  sky.time.value = ms / 1000;
  controls.update();
  pipeline.render();
});
// #endregion

addEventListener('resize', () => {
  camera.aspect = innerWidth / innerHeight;
  camera.updateProjectionMatrix();
  renderer.setSize(innerWidth, innerHeight);
});
document.getElementById('status').textContent = 'clouds() over an ordinary three.js scene — drag to orbit';
window.quickstart = { renderer, scene, camera, sky, pipeline, controls, sun };
