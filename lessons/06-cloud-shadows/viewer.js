// Lesson 06 viewer: clouds over a ground whose material reads the cloud shadow product
// (sky.shadowTransmittance); the switch lights the clouds through the product or marches the sun.
// Through the product the march takes fewer density fetches per pixel (probe).
import * as THREE from 'three/webgpu';
import { vec3, positionWorld } from 'three/tsl';
import { createViewer } from '../../examples/viewer/viewer.js';

const tech = (on) => ({ shadow: { mode: on ? 'map' : 'march' } });

export default async (container) => {
  const v = await createViewer(container, {
    title: '06 — The cloud shadow product',
    params: { temporal: { route: 'full' }, // every pixel every frame: the temporal route is lesson 08's
    quality: 'high', shadow: { mode: 'map' }, march: { lightSteps: 16 } },
    view: { position: [0, 3600, 2500], target: [2500, 0, -2000] },
    sun: { elevation: 40, azimuth: 120 },
    technique: { label: 'shadow product (off: march the sun)', patch: tech, on: true },
    controls(gui, vv) {
      const m = { shortSteps: 4, shortDistance: 300, cadence: 'roundRobin' };
      gui.add(m, 'shortSteps', 0, 8, 1).name('short light steps').onFinishChange(() => vv.update({ shadow: { shortSteps: m.shortSteps } }));
      gui.add(m, 'shortDistance', 50, 1500, 50).name('short distance (m)').onFinishChange(() => vv.update({ shadow: { shortDistance: m.shortDistance } }));
      gui.add(m, 'cadence', ['roundRobin', 'all']).name('cadence').onChange(() => vv.update({ shadow: { update: m.cadence } }));
    },
    probe: { label: 'shadow product (0 march the sun, 1 product)', low: 0, high: 1, expect: 'fetches-down', apply: (vv, on) => vv.update(tech(on === 1)) },
    afterUpdate: (vv) => bindReceiver(vv),
  });
  bindReceiver(v);
  return v;
};

/** The ground as a shadow receiver: its colour times the product's transmittance (plain colour while the sun is marched). */
let bound = null;
function bindReceiver(v) {
  const ground = v.scene.children.find((c) => c.isMesh && c.geometry.type === 'PlaneGeometry');
  const product = v.sky.shadowMap;
  if (product === bound) return;
  const colour = vec3(0.12, 0.14, 0.08);
  const receiver = new THREE.MeshBasicNodeMaterial();
  receiver.colorNode = product ? colour.mul(v.sky.shadowTransmittance(positionWorld)) : colour;
  ground.material.dispose();
  ground.material = receiver;
  bound = product;
}
