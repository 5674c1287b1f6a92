// Node side: what a config's route allocates, read from the library itself. A CloudsNode is built in
// Node (TSL graphs and three textures need no GPU) for the config's params, sized, and asked for its
// resources(); `npm run memory` and the evidence bundles print those, so their bytes are the code's.
import { CloudsNode } from '../examples/webgpu-weather-volume-clouds/CloudsNode.js';
import { BYTES_PER_TEXEL } from '../examples/webgpu-weather-volume-clouds/resources.js';
import { paramsFromConfig, createConfigCamera } from './gpu/CloudFrame.js';

/**
 * @param {object} config normalized render config
 * @param {{ width?: number, height?: number, counters?: boolean }} [opts] cloud-target size (default the
 *   camera's) and whether the debug counters are compiled (the CLI and the gates compile them)
 * @returns {Array<{ name: string, label: string, owner: string, module: string, format: string, size: number[], bytes: number }>}
 */
export function resourcesOf(config, { width = config.camera.width, height = config.camera.height, counters = true } = {}) {
  const d = config.medium.density;
  const data = d.kind === 'grid' ? { densityData: new Float32Array(d.dims[0] * d.dims[1] * d.dims[2]) }
    : d.kind === 'weather' && d.weatherMap.file ? { weatherMapData: new Float32Array(4 * d.weatherMap.size[0] * d.weatherMap.size[1]) } : {};
  const sky = new CloudsNode(null, createConfigCamera(config.camera), paramsFromConfig(config, { ...data, counters }));
  sky.setSize(width, height);
  const rows = sky.resources();
  sky.dispose();
  return rows;
}

/** The host pass the render CLI's app draws (colour rgba16float + depth32float) at the output size. */
export const hostRows = (width, height) => [
  { name: 'host colour', label: 'scene pass colour', owner: 'the app (CloudFrame)', module: 'validation/gpu/CloudFrame.js', format: 'rgba16float', size: [width, height], bytes: width * height * BYTES_PER_TEXEL.rgba16float },
  { name: 'host depth', label: 'scene pass depth', owner: 'the app (CloudFrame)', module: 'validation/gpu/CloudFrame.js', format: 'depth32float', size: [width, height], bytes: width * height * BYTES_PER_TEXEL.depth32float },
];
