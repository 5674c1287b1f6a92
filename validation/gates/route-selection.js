// Lesson 10 gates for `temporal.route: "auto"` (temporal/routeSelection.js): the full route (no
// history) against the sparse ¼ route on a bounded cloud (the blob grid, default tier) seen from
// distances that make its projected bound cover 2–80 % of the image. Paired frames (the routes
// dispatched in turn, frame by frame, in one run) give the cost ratio at each fraction; the rule's
// pick must not be the route its own pairs show slower (a sign test, as lesson 05's), the node's own
// decision must be the rule's, its image must be the chosen route's, and a dolly through the limit
// must switch once, an oscillation about it not at all. Where the rule picks the full route (2 % and
// 5 % of the image), that route's error must be within lesson 08's route budget from its first frame.
import { PerspectiveCamera, Vector3 } from 'three/webgpu';
import { loadConfigFile } from '../fixtures.js';
import { validateCloudConfig } from '../../examples/webgpu-weather-volume-clouds/config/index.js';
import { marchedBound, projectedBoundFraction, decideTemporalRoute, routeCrossover, routeBoundLimit, FULL_ROUTE_BOUND_LIMIT, ROUTE_HYSTERESIS } from '../../examples/webgpu-weather-volume-clouds/temporal/routeSelection.js';
import { gate, sig } from './common.js';
import { percentile, maxAbsError } from '../metrics.js';
import { PAIRS, SIGN_LIMIT } from './lesson-05.js';
import { DT, nonFinite, temporalError } from './temporal-common.js';
import { STATIC_BUDGET } from './lesson-08.js';

export const ROUTE_SIZE = [160, 90];
/** The A/B runs at two sizes: the crossover moves with the image size (lesson 10). */
export const ROUTE_SIZES = [[160, 90], [320, 180]];
export const ROUTE_FRACTIONS = [0.02, 0.05, 0.1, 0.2, 0.4, 0.8];
/** The reduced tier's A/B bounds (its limit 0.29; the hysteresis band 0.232–0.3625 holds none of them). */
export const REDUCED_FRACTIONS = [0.05, 0.1, 0.2, 0.4, 0.8];
const WARM = 8, FIXTURE = 'validation/fixtures/blob.json';
const CENTRE = [500, 500, 1500], AWAY = new Vector3(-0.55, -0.8, 0.24).normalize().toArray();   // from the blob's centre to the eye
const ROUTES = { full: { route: 'full' }, sparse: { route: 'sparse', scale: 4 }, auto: { route: 'auto', scale: 4 }, fullNoScissor: { route: 'full' } };

/** The eye at `distance` m from the blob's centre. */
const eyeAt = (distance) => CENTRE.map((c, i) => c + AWAY[i] * distance);

/**
 * The blob (1 km cube of a 32³ grid) at `tier` (default and reduced both march sparse at ¼), `route` of
 * ROUTES, seen from `distance` m; `temporal` replaces the route's section (bench:tier-routes: a ½ tier's own).
 */
export function routeConfig(route, distance, [W, H] = ROUTE_SIZE, tier = 'default', temporal = null) {
  const raw = structuredClone(loadConfigFile(FIXTURE).raw);
  const { fovXDeg: _f, ...cam } = raw.camera;
  raw.camera = { ...cam, width: W, height: H, fovYDeg: 50, position: eyeAt(distance), target: CENTRE, near: 1 };
  raw.quality = tier; raw.temporal = temporal ?? { ...ROUTES[route] };
  // Skipping off: the full route dispatches every pixel (no scissor to the bound's rectangle); nothing else changes for a grid.
  if (route === 'fullNoScissor') raw.march = { ...raw.march, emptySpaceSkipping: 'none' };
  const r = validateCloudConfig(raw, { baseDir: 'validation/fixtures' });
  if (!r.ok) throw new Error(r.errors.map((e) => e.message).join('; '));
  return r.normalized;
}

/** The projected bound fraction of a config's view, as the node computes it. */
export function configFraction(config) {
  const c = config.camera, cam = new PerspectiveCamera(c.fovYDeg, c.width / c.height, c.near, c.far);
  cam.up.fromArray(c.up); cam.position.fromArray(c.position); cam.lookAt(new Vector3().fromArray(c.target)); cam.updateMatrixWorld();
  return projectedBoundFraction(marchedBound(config.medium.density, config.march, c.position), cam, c.width, c.height);
}

/** The distance at which the projected bound covers `fraction` of the image (bisection; the fraction falls with distance). */
export function distanceFor(fraction, size = ROUTE_SIZE) {
  let lo = 900, hi = 200000;
  for (let k = 0; k < 60; k++) { const m = Math.sqrt(lo * hi); if (configFraction(routeConfig('full', m, size)).fraction > fraction) lo = m; else hi = m; }
  return Math.sqrt(lo * hi);
}

/** `n` still frames of a config's view, read at `reads`. */
export const still = (config, n, reads = []) => Array.from({ length: n }, (_, k) => ({ position: config.camera.position, target: config.camera.target, up: config.camera.up, time: 0, frameIndex: k, read: reads.includes(k) }));

export async function routeSelectionGates({ lab, log, sizes = ROUTE_SIZES }) {
  const grid = loadConfigFile(FIXTURE).grid, gates = [], tables = [], evidence = [];
  const seq = (variants, frames, reference = null) => lab.scenario('temporalSequence', { variants, data: grid, frames, reference, dt: DT });
  // A dolly from 2 % to 80 % crosses the limit once: one switch. Run first, so that its switch builds
  // kernels nothing in this lesson built before (the first switch an app meets), and back from 80 % to
  // 2 % after the A/B below has built the same kernels (the code then comes from three's pipeline cache).
  // From the switch on, the auto node must render what a node of the incoming route started at the
  // switching frame renders, bit for bit: the swapped-in route is that route, with its own sub-pixel cycle.
  const dollyRun = async (from, to) => {
    const size = sizes[0], d0 = distanceFor(from, size), d1 = distanceFor(to, size), DOLLY = 24, base = routeConfig('auto', d0, size);
    const frames = Array.from({ length: DOLLY }, (_, k) => ({ position: eyeAt(d0 * (d1 / d0) ** (k / (DOLLY - 1))), target: CENTRE, up: base.camera.up, time: 0, frameIndex: k, read: k === DOLLY - 1 }));
    const run = (await seq([base], frames)).runs[0];
    // No switch (the gate below fails on it) or one on the last frame: the costs are not there to read.
    const at = run.switchesAt.findIndex((n) => n > 0), others = run.cpuMs.filter((_, k) => k > 0 && k !== at && k !== at + 1);
    const ms = (k) => (k >= 0 && k < run.cpuMs.length ? sig(run.cpuMs[k]) : null);
    const fresh = at >= 0 ? (await seq([routeConfig(run.info.route, d0, size)], frames.slice(at))).runs[0] : null;
    return { run, frames: DOLLY, from, to, afterSwitch: fresh ? maxAbsError(run.reads[0].out, fresh.reads[0].out) : Infinity, route: run.info.route,
      cost: { nodeBuildMs: sig(run.buildMs), firstFrameCpuMs: ms(0), switchFrame: at, switchFrameCpuMs: ms(at), nextFrameCpuMs: at >= 0 ? ms(at + 1) : null,
        otherFramesCpuMsP50: sig(percentile(others, 50)), otherFramesCpuMsMax: sig(Math.max(...others)) } };
  };
  const firstDolly = await dollyRun(0.02, 0.8);
  for (const size of sizes) {
    const ab = await routeAB(seq, log, size, 'default', ROUTE_FRACTIONS);
    gates.push(...ab.gates); tables.push(ab.table); evidence.push(ab.evidence);
  }
  // The dolly again, its kernels built by now; an oscillation of ±10 % about the limit: no switch (the hysteresis).
  const size = sizes[0], againDolly = await dollyRun(0.8, 0.02), base = routeConfig('auto', distanceFor(0.02, size), size);
  for (const [tag, d] of [['dolly-switches-once', firstDolly], ['dolly-again-switches-once', againDolly]]) {
    const dl = d.run, span = `${Math.round(100 * d.from)} % to ${Math.round(100 * d.to)} %`;
    gates.push(gate(tag, `route switches of the auto node over a ${d.frames}-frame dolly from ${span} of the image (must be 1); then non-finite values in its image`, dl.info.routeSwitches, 1, dl.info.routeSwitches === 1 && nonFinite(dl.reads[0].out) === 0));
    gates.push(gate(`${tag.replace('-switches-once', '')}-after-switch-is-${d.route}-route`, `max |auto − a ${d.route}-route node started at the switching frame| at the dolly's last frame (rgba; bit for bit)`, d.afterSwitch, 0, d.afterSwitch === 0));
  }
  // The switch swaps in the route the node built beside the one it runs (temporal/routeParts.js): no
  // kernel build after the node's own (a switch that rebuilt, as before, counts 2).
  gates.push(gate('dolly-switch-builds-nothing', `kernel builds of the auto node over the dolly, its switch included (1 = the node's own)`, firstDolly.run.info.builds, 1, firstDolly.run.info.builds === 1));
  const lim = FULL_ROUTE_BOUND_LIMIT, dA = distanceFor(lim * 0.9, size), dB = distanceFor(lim * 1.1, size);
  const osc = Array.from({ length: 16 }, (_, k) => ({ position: eyeAt(k % 2 ? dB : dA), target: CENTRE, up: base.camera.up, time: 0, frameIndex: k, read: false }));
  const os = (await seq([routeConfig('auto', dA, size)], osc)).runs[0];
  gates.push(gate('oscillation-does-not-switch', `route switches over 16 frames alternating between 0.9× and 1.1× the limit (${sig(lim)}; hysteresis ×${ROUTE_HYSTERESIS}; must be 0)`, os.info.routeSwitches, 0, os.info.routeSwitches === 0));
  gates.push(...await scissorMotion(lab, grid, size));
  const quality = await routeQuality(seq, size);
  gates.push(...quality.gates); tables.push(quality.table);
  // The reduced tier's own limit (TIER_ROUTE_BOUND_LIMITS): its A/B and its error where the rule picks the full route, at the first size.
  const reduced = await routeAB(seq, log, size, 'reduced', REDUCED_FRACTIONS);
  gates.push(...reduced.gates); tables.push(reduced.table); evidence.push(reduced.evidence);
  const reducedQuality = await routeQuality(seq, size, 'reduced');
  gates.push(...reducedQuality.gates); tables.push(reducedQuality.table);
  // What a switch costs the main thread (reported: SwiftShader compiles on the CPU, so this is relative work).
  tables.push({ title: 'temporal.route "auto": what a switch costs the main thread (the dolly: the node\'s construction, which builds both routes, and its frames\' render() wall time in ms, SwiftShader; frame 0, which compiles both routes\' kernels, the switching frame, the one after it, and the others)',
    rows: [{ dolly: 'first, 2 % → 80 % (kernels new to this lesson)', ...firstDolly.cost }, { dolly: 'again, 80 % → 2 % (the same kernels built by the A/B)', ...againDolly.cost }] });
  tables.push({ title: 'temporal.route "auto": the A/B evidence by tier and size (ROUTE_AB_EVIDENCE and REDUCED_ROUTE_AB_EVIDENCE hold runs of these; a tier\'s limit is the mean of its sizes\' crossovers)',
    rows: evidence.map((e) => ({ tier: e.tier, size: `${e.width}×${e.height}`, crossover: e.crossover, points: JSON.stringify(e.points) })) });
  return { gates, tables, evidence };
}

/**
 * The route A/B at one size for `tier`: per bound fraction, the full route, the tier's sparse route, the
 * auto node and the unscissored full route in paired frames; gates: the rule's pick is not the slower
 * route (sign test, outside the hysteresis band about the tier's limit), the node decides as the rule and
 * renders the chosen route's image, the scissor changes no pixel.
 */
async function routeAB(seq, log, size, tier, fractions) {
  const gates = [], limit = routeBoundLimit(tier), prefix = tier === 'default' ? '' : `${tier}-`;
  const rows = [], points = [], at = size.join('x');
  for (const target of fractions) {
    const distance = distanceFor(target, size), cfg = ['full', 'sparse', 'auto', 'fullNoScissor'].map((r) => routeConfig(r, distance, size, tier));
    const { fraction } = configFraction(cfg[0]), rule = decideTemporalRoute(fraction, null, 'projected corners', limit).choice;
    log(`  route A/B ${tier === 'default' ? '' : tier + ' '}${size.join('×')}: bound ${(100 * fraction).toFixed(1)} % of the image (${Math.round(distance)} m)`);
    const n = WARM + PAIRS, { runs } = await seq(cfg, still(cfg[0], n, [n - 1]));
    const [full, sparse] = [runs[0].ms.slice(WARM), runs[1].ms.slice(WARM)];
    const p50 = { full: percentile(full, 50), sparse: percentile(sparse, 50) }, ratio = p50.full / p50.sparse;
    points.push([+fraction.toFixed(4), +ratio.toFixed(3)]);
    const mine = rule === 'full' ? full : sparse, other = rule === 'full' ? sparse : full;
    const slowerPairs = mine.filter((v, k) => v > other[k]).length;
    const tag = `${prefix}${at}-bound-${Math.round(100 * target)}`;
    // Within the hysteresis band about the limit the two routes tie by construction (the limit is their
    // crossover), and a sign test at a tie fails 3.9 % of runs by chance: reported there, gated outside it.
    const inBand = fraction > limit / ROUTE_HYSTERESIS && fraction < limit * ROUTE_HYSTERESIS;
    if (!inBand) gates.push(gate(`${tag}-selection-follows-measurement`, `paired frames (of ${PAIRS}) in which the picked route (${rule}) is slower; wrong at ≥ ${SIGN_LIMIT} (sign test)`, slowerPairs, SIGN_LIMIT, slowerPairs < SIGN_LIMIT));
    // The node decides itself (its camera in the browser): the same route as the rule here, and the image of that route.
    const auto = runs[2], chosen = auto.info.route, same = rule === 'full' ? 0 : 1, nodeF = auto.info.routeDecision?.evidence.projectedBoundFraction ?? NaN;
    gates.push(gate(`${tag}-node-decides-as-rule`, `the node's route (${chosen}) is the rule's (${rule}); |fraction_node − fraction_rule|`, Math.abs(nodeF - fraction), 1e-3, chosen === rule && Math.abs(nodeF - fraction) <= 1e-3));
    const dSame = maxAbsError(auto.reads[0].out, runs[same].reads[0].out), dOther = maxAbsError(auto.reads[0].out, runs[1 - same].reads[0].out);
    gates.push(gate(`${tag}-auto-image-is-chosen-route`, `max |auto − ${rule}| of the read frame (rgba); against the other route it is ${sig(dOther)}`, dSame, 1e-6, dSame <= 1e-6));
    // The scissor changes no pixel: the full route against itself dispatching every pixel.
    const dScissor = maxAbsError(runs[0].reads[0].out, runs[3].reads[0].out);
    gates.push(gate(`${tag}-scissor-same-image`, 'max |full − full without the scissor| of the read frame (rgba)', dScissor, 0, dScissor === 0));
    rows.push({ bound: `${(100 * fraction).toFixed(1)} %`, distanceM: Math.round(distance), fullP50: sig(p50.full), fullP95: sig(percentile(full, 95)),
      fullNoScissorP50: sig(percentile(runs[3].ms.slice(WARM), 50)), sparseP50: sig(p50.sparse), sparseP95: sig(percentile(sparse, 95)),
      ratio: sig(ratio), faster: ratio < 1 ? 'full' : 'sparse', ruleChooses: rule, pairsThePickLost: `${slowerPairs}/${PAIRS}`, signTest: inBand ? 'reported (within the hysteresis band: a tie)' : 'gated', autoVsOtherRoute: sig(dOther) });
  }
  const crossover = routeCrossover([{ points }]);
  const ev = { tier, width: size[0], height: size[1], points, crossover: +crossover.toFixed(4) };
  const table = { title: `temporal.route "auto": full route against sparse ¼ by projected bound (blob grid, ${tier} tier, ${size.join('×')}; ${PAIRS} paired frames after ${WARM}; limit ${sig(limit)}, this run's crossover ${sig(crossover)})`, rows };
  return { gates, table, evidence: ev };
}

/**
 * The scissor while the bound moves: the camera turns so the blob jumps a quarter of the image every
 * 3 frames. The scissored full route must equal the full route dispatching every pixel at each frame
 * after a jump; marching only the rectangle's central half, or forgetting the last frame's rectangle
 * (the pixels the bound left keep their cloud), must not.
 */
async function scissorMotion(lab, grid, size) {
  const distance = distanceFor(0.05, size), cfg = ['full', 'fullNoScissor', 'full', 'full'].map((r) => routeConfig(r, distance, size));
  const eye = cfg[0].camera.position, aside = CENTRE.map((c, i) => c + [0.25, -0.25, 0][i] * distance);
  const frames = Array.from({ length: 12 }, (_, k) => ({ position: eye, target: Math.floor(k / 3) % 2 ? aside : CENTRE, up: cfg[0].camera.up, time: 0, frameIndex: k, read: k % 3 === 0 && k > 0 }));
  const { runs } = await lab.scenario('temporalSequence', { variants: cfg, data: grid, frames, dt: DT, scissorFaults: [null, null, 'inset', 'noUnion'] });
  const worst = (v) => Math.max(...runs[v].reads.map((r, i) => maxAbsError(r.out, runs[1].reads[i].out)));
  const [same, inset, noUnion] = [0, 2, 3].map(worst);
  return [
    gate('scissor-moving-bound-same-image', `max |full − full without the scissor| at the 3 frames after the bound jumps a quarter of the image (${size.join('×')}, 5 % bound)`, same, 0, same === 0),
    gate('scissor-inset-is-caught', 'the same with only the rectangle\'s central half marched (must exceed 0.01)', inset, 0.01, inset > 0.01),
    gate('scissor-without-union-is-caught', 'the same with the last frame\'s rectangle forgotten (must exceed 0.01)', noUnion, 0.01, noUnion > 0.01),
  ];
}

/** Bounds at which the rule picks the full route (below the default tier's limit, and the reduced tier's), where its error is read. */
export const QUALITY_FRACTIONS = [0.02, 0.05, 0.1];
/**
 * Bounds at which the sparse route is still above the budget at frame 64, the witness that the
 * measurement can exceed it (at 10 % it is within: 3.6 % in the first run, so there it is reported).
 */
const WITNESS_FRACTIONS = { default: [0.02, 0.05], reduced: [0.02] };
/** The route budget per tier: lesson 08's for the default tier; the reduced tier's is twice it, as its tier budget is (8 % against 4 %). */
const ROUTE_BUDGETS = { default: STATIC_BUDGET, reduced: 2 * STATIC_BUDGET };
const QUALITY_FRAMES = 64, FULL_READS = [0, 1, QUALITY_FRAMES - 1];

/**
 * What the full route costs in error where the rule picks it: full and sparse ¼ on the same still view
 * against the same march converged (the full route through 32 stratified sub-pixel positions), the
 * reference lesson 08's route budget is stated against. The full route has no history: each frame is a
 * fresh estimate, one ray through each pixel centre (its blue-noise offset changes), so it is read at
 * frames 1, 2 and 64 and the worst must be within that budget and below the sparse route's at frame 64
 * (4 samples a pixel by then), which misses the budget at 2 % and 5 % (the default tier) and at 2 % (the reduced tier, whose route budget is twice the default's), so the measurement can fail. (The tiers' budgets, lesson 10, are against
 * a finer march: this is the route's part of the error, not the tier's.)
 */
async function routeQuality(seq, size, tier = 'default') {
  const gates = [], rows = [], prefix = tier === 'default' ? '' : `${tier}-`;
  for (const target of QUALITY_FRACTIONS) {
    const distance = distanceFor(target, size), [full, sparse] = ['full', 'sparse'].map((r) => routeConfig(r, distance, size, tier));
    const reference = { config: { ...full, temporal: { ...full.temporal, pixelJitter: 'stratified' } }, offsets: 32 };
    const { runs } = await seq([full, sparse], still(full, QUALITY_FRAMES, FULL_READS), reference);
    const fullErrs = runs[0].reads.map((r) => temporalError(r.out, r.ref).L), fullErr = Math.max(...fullErrs);
    const sparseErr = temporalError(runs[1].reads.at(-1).out, runs[1].reads.at(-1).ref).L;
    const fraction = configFraction(full).fraction, tag = `${prefix}${size.join('x')}-bound-${Math.round(100 * target)}`, b = ROUTE_BUDGETS[tier];
    gates.push(gate(`${tag}-full-route-within-route-budget`, `the full route (picked here): worst relative RMSE of L at frames 1, 2 and ${QUALITY_FRAMES} vs the same march converged (the ${tier} tier's route budget ${b})`, fullErr, b, fullErr <= b));
    gates.push(gate(`${tag}-full-route-beats-sparse`, `the full route's worst error ÷ the sparse ¼ route's at frame ${QUALITY_FRAMES} (must be < 1)`, fullErr / sparseErr, 1, fullErr < sparseErr));
    if (WITNESS_FRACTIONS[tier].includes(target)) gates.push(gate(`${tag}-sparse-at-64-misses-route-budget`, `the sparse ¼ route at frame ${QUALITY_FRAMES} (4 samples a pixel): the same error (must exceed ${b}, or the measurement could not fail)`, sparseErr, b, sparseErr > b));
    rows.push({ bound: `${(100 * fraction).toFixed(1)} %`, fullRouteFrames1And2And64: fullErrs.map(sig).join(' / '), sparseRouteFrame64: sig(sparseErr), routeBudget: b });
  }
  return { gates, table: { title: `temporal.route "auto": the error where the rule picks the full route (blob grid, ${tier} tier, ${size.join('×')}, still camera; relative RMSE of L vs the same march converged: 32 stratified sub-pixel positions)`, rows } };
}
