#!/usr/bin/env node
// npm run bench:reprojection — lesson 08's choices, each undone, on its own fixture (the bench scene at
// 192×112, the ¼ sparse route), its motion path and its layer-drift case, against the same converged
// references its gates use (validation/gates/lesson-08.js). Reported, not gated: the gates keep the
// shipped route and its wrong variants; these rows say what each choice bought. Variants run in the
// same frames as the shipped route, which is measured again here so each table stands on its own.
// Writes validation/evidence/reprojection-ablations.json; lesson 08's gate table shows it.
// SwiftShader: ≈ 9 min.
import { writeFileSync } from 'node:fs';
import { openLab } from './harness.js';
import { motionPath, layerDrift, SPARSE, MOTION_CASE, DRIFT_CASE, WIND_ONLY_CASE, ABLATIONS_FILE } from './gates/lesson-08.js';
import { sig } from './gates/common.js';
import { CLIP_ALL, CLIP_ALL_NAME, LANCZOS_HISTORY, LANCZOS_NAME } from './gates/temporal-common.js';

const MOTION_VARIANTS = [[SPARSE, 'sparse ¼, reprojected (shipped)'],
  [{ ...SPARSE, pixelJitter: 'centre' }, 'ablation: rays through pixel centres'],   // history converges to the point-sampled image; scored against the area reference like the others
  [{ ...SPARSE, clipGamma: 1.25 }, 'ablation: clip γ 1.25'],
  [{ ...SPARSE, ...CLIP_ALL }, `ablation: ${CLIP_ALL_NAME}`],
  [{ ...SPARSE, ...LANCZOS_HISTORY }, LANCZOS_NAME],
  [{ ...SPARSE, historyFilter: 'catmullRom' }, 'ablation: Catmull–Rom history (4×4, earlier default)']];
const DRIFT_VARIANTS = [[SPARSE, 'sparse ¼, each layer reprojected with its own drift (shipped)'], [{ ...SPARSE, ...CLIP_ALL }, CLIP_ALL_NAME],
  // Where the drift's error comes from: the history's count kept as the detail slides (the earlier default), other slide lengths, and the response time.
  [{ ...SPARSE, driftPixels: 1e6 }, 'ablation: count kept as the detail slides (driftPixels 1e6, earlier default)'],
  [{ ...SPARSE, driftPixels: 0.5 }, 'ablation: driftPixels 0.5'], [{ ...SPARSE, driftPixels: 0.125 }, 'ablation: driftPixels 0.125'],
  [{ ...SPARSE, driftPixels: 1e6, responseTime: 0.5 }, 'ablation: count kept, τ 0.5 s'], [{ ...SPARSE, driftPixels: 1e6, responseTime: 8 }, 'ablation: count kept, τ 8 s']];
/** The same clock and frames with no layer drift: the floor the route and the 15 fps clock leave. */
const WIND_ONLY_VARIANTS = [[SPARSE, 'sparse ¼ (shipped)'], [{ ...SPARSE, responseTime: 8 }, 'ablation: τ 8 s']];

const lab = await openLab();
const t0 = Date.now(), rows = [];
try {
  console.log(`[reprojection] motion path: ${MOTION_VARIANTS.map(([, n]) => n).join('; ')}`);
  (await motionPath(lab, MOTION_VARIANTS.map(([t]) => t))).forEach((x, i) => {
    rows.push({ case: MOTION_CASE, variant: MOTION_VARIANTS[i][1], relRmseL: sig(x.e), relRmseCover: sig(x.cover) });
    console.log(JSON.stringify(rows.at(-1)));
  });
  console.log(`[reprojection] layer drift: ${DRIFT_VARIANTS.map(([, n]) => n).join('; ')}`);
  (await layerDrift(lab, DRIFT_VARIANTS.map(([t]) => t))).forEach((e, i) => {
    rows.push({ case: DRIFT_CASE, variant: DRIFT_VARIANTS[i][1], relRmseLWithoutReferenceNoise: sig(e) });
    console.log(JSON.stringify(rows.at(-1)));
  });
  console.log(`[reprojection] wind alone: ${WIND_ONLY_VARIANTS.map(([, n]) => n).join('; ')}`);
  (await layerDrift(lab, WIND_ONLY_VARIANTS.map(([t]) => t), [0, 0])).forEach((e, i) => {
    rows.push({ case: WIND_ONLY_CASE, variant: WIND_ONLY_VARIANTS[i][1], relRmseLWithoutReferenceNoise: sig(e) });
    console.log(JSON.stringify(rows.at(-1)));
  });
} finally { await lab.close(); }
const out = { command: 'npm run bench:reprojection', generatedAt: new Date().toISOString(), durationS: Math.round((Date.now() - t0) / 1000),
  method: 'validation/reprojection-ablations.js: lesson 08\'s motion path and layer-drift case (validation/gates/lesson-08.js motionPath, layerDrift), and the drift case\'s scene with no layer drift, with the shipped sparse ¼ route and each ablation in the same frames, against the same converged references.',
  rows };
writeFileSync(ABLATIONS_FILE, JSON.stringify(out, null, 1) + '\n');
console.log(`[reprojection] wrote ${ABLATIONS_FILE} (${out.durationS} s)`);
process.exit(0);
