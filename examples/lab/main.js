// The cloud lab: the lessons' viewer with every stage switchable, weather presets, a time of day,
// the tier selector, and a debug view per stage (density slice, majorant / occupancy, steps per
// pixel, shadow product), each compiled only while shown. Ordinary three.js app code around clouds().
import { AgXToneMapping, NoToneMapping } from 'three/webgpu';
import { debugView, DEBUG_VIEWS, CLOUD_PRESETS } from 'webgpu-volumetric-clouds';
import { createViewer } from '../viewer/viewer.js';

// The weather presets are the library's CLOUD_PRESETS (cumulus, stratocumulus, overcast, cirrus, storm).
const weather = (name) => ({ medium: { density: structuredClone(CLOUD_PRESETS[name]) } });

const stages = { macrocells: true, adaptive: true, earlyExit: true, blueNoise: true, shadowProduct: true, octaves: true, skyLight: true, powder: false };
const stagePatch = () => ({
  march: { emptySpaceSkipping: stages.macrocells ? 'macrocells' : 'altitudeIntervals', adaptive: stages.adaptive, earlyExit: stages.earlyExit, offset: stages.blueNoise ? 'blueNoise' : 'fixed' },
  shadow: { mode: stages.shadowProduct ? 'map' : 'march' },
  lighting: { multipleScattering: { enabled: stages.octaves }, skyLight: { enabled: stages.skyLight }, powder: { enabled: stages.powder } },
});

const lab = { preset: 'cumulus', hour: 10, view: 'none', altitude: 1700, extent: 20000, scale: 200 };
const viewer = await createViewer(document.getElementById('lab'), {
  title: 'Cloud lab',
  params: { quality: 'high', ...weather(lab.preset), ...stagePatch() },
  view: { position: [0, 150, 0], target: [3000, 1500, -4000] },
  controls(gui, v) {
    gui.add(lab, 'preset', Object.keys(CLOUD_PRESETS)).name('weather').onChange((p) => { v.update(weather(p)); showView(); });
    gui.add(lab, 'hour', 5, 19, 0.1).name('time of day (h)').onChange(() => timeOfDay(v));
    const st = gui.addFolder('Stages');
    for (const k of Object.keys(stages)) st.add(stages, k).onChange(() => { v.update(stagePatch()); showView(); });
    const dbg = gui.addFolder('Debug view');
    dbg.add(lab, 'view', ['none', ...DEBUG_VIEWS]).name('view').onChange(() => showView());
    dbg.add(lab, 'altitude', 0, 6000, 10).name('slice altitude (m)').onChange(() => current && (current.altitude.value = lab.altitude));
    dbg.add(lab, 'extent', 2000, 60000, 500).name('slice extent (m)').onChange(() => current && (current.extent.value = lab.extent));
    dbg.add(lab, 'scale', 10, 2000, 10).name('heat-map scale (fetches)').onChange(() => current && (current.scale.value = lab.scale));
  },
});
viewer.renderer.toneMapping = AgXToneMapping;
const composite = viewer.pipeline.outputNode;
let current = null;

/** Sun from the hour: east at 6 h, south (−z) at noon, west at 18 h, 60° high at noon. */
function timeOfDay(v) {
  const h = (lab.hour - 12) / 6;
  v.sunAngles.elevation = Math.max(1, 60 * Math.cos((h * Math.PI) / 2));
  v.sunAngles.azimuth = 180 - 90 * h;
  v.placeSun();
}

/** Show the chosen debug view (built now, disposed when replaced), or the clouds over the scene. */
function showView() {
  current?.dispose(); current = null;
  const { pipeline, renderer, sky } = viewer;
  if (lab.view !== 'none') {
    try {
      current = debugView(sky, lab.view, { altitude: lab.altitude, extent: lab.extent, scale: lab.scale });
    } catch (e) { viewer.lastError = e.errors ? e.errors.map((x) => x.message).join('; ') : e.message; lab.view = 'none'; }
  }
  pipeline.outputNode = current ? current.node : composite;
  renderer.toneMapping = current ? NoToneMapping : AgXToneMapping;     // the lab is the app: it owns the output transform
  pipeline.needsUpdate = true;
}
timeOfDay(viewer);
window.__viewer = viewer;
window.__lab = { lab, stages, showView };
