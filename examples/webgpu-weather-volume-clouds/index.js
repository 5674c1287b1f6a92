// webgpu-volumetric-clouds — public entry.
//
//   import { clouds } from 'webgpu-volumetric-clouds';
//   const scenePass = pass(scene, camera);
//   const sky = clouds(scenePass.getTextureNode('depth'), camera, { sun: sunLight });
//   renderPipeline.outputNode = sky.over(scenePass.getTextureNode());
//
// Physical for the declared coefficients (m, m⁻¹): Beer–Lambert attenuation and single scattering.
// Approximations (declared, off in reference quality): dual-lobe fits, multiple-scattering octaves,
// powder, procedural coverage, the shadow product's tails.
export { clouds, CloudsNode, structureKey } from './CloudsNode.js';
export {
  validateCloudConfig, validateCloudParams, CloudParamsError, QUALITY_PRESETS, LAYER_PRESETS, CLOUD_PRESETS, LAYER_DEFAULTS, NODE_DEFAULTS,
  SHADOW_DEFAULTS, MACROCELL_DEFAULTS, CONFIG_SCHEMA, PARAMS_SCHEMA, canonicalJSON, TIER_TEMPORAL, TIER_SHADOW,
} from './config/index.js';
export { TIER_ROUTE_BOUND_LIMITS, routeBoundLimit } from './temporal/routeSelection.js';
export { CloudCapabilityError, CloudDeviceLostError, assertWebGPUBackend, createCloudRenderer, watchDeviceLoss, deviceLostError } from './capability.js';
export { proceduralWeatherMap, makeWeatherMap } from './noise/weatherMap.js';
export { RESOURCES } from './resources.js';
export { noiseVolumes } from './noise/noiseVolumes.js';
export { debugView, DEBUG_VIEWS } from './debug/debugViews.js';
// The environment/lighting boundary (lesson 11): snapshots in, committed generations and causal precipitation out.
export { CloudBoundaryError } from './boundary/errors.js';
export { physicsInstant, physicsTimeInterval } from './boundary/time.js';
export { physicsContext, sampledChannel } from './boundary/context.js';
export { environmentForcingSnapshot, readForcing } from './boundary/forcing.js';
export { lightingTransportSnapshot, readLighting, AttenuationLedger } from './boundary/lighting.js';
export { CAUSAL_DEFAULTS } from './boundary/precipitation.js';
export { CloudBoundaryScheduler } from './boundary/scheduler.js';
export { qualityTransition, classifyChange, PHYSICS_ROOTS } from './boundary/qualityTransition.js';
export { presentationCandidate, CameraViewPublisher, viewPreparationPublication, sealPresentationSnapshot, verifyClosure } from './boundary/presentation.js';
