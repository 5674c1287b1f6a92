import { parentPort, workerData } from 'node:worker_threads';
import { renderReference } from './integrator.js';

const { config, data, opts } = workerData;
parentPort.postMessage(renderReference(config, data, opts));
