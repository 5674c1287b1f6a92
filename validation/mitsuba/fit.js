// Fit the declared multiple-scattering and sky-light approximations to Mitsuba 3's full multiple
// scattering on the reference scenes (validation/mitsuba/scenes.js, refs/ committed), from the
// basis images of basis.js (float64, converged march). Run by hand, after new reference renders:
//
//   node validation/mitsuba/fit.js        prints the search and writes validation/evidence/ms-fit.json
//
// Sun: octaves (Wrenninge 2013) — L = Σ_{i<N} b^i · sun[α = a^i][γ = c^i]; searched over N, a, c on
// a grid, b by a scan cut back to the energy bound; objective: the worst relative RMSE over the "fit"
// scenes plus half the worst |flux bias|.
// Sky: L += Σ_c L_sky,c · up[form, k, γs] + L_gnd,c · down[form, k, γs] on the "sky" scenes, with the sun fitted first.
import { readFileSync, writeFileSync, existsSync } from 'node:fs';
import { fileURLToPath, pathToFileURL } from 'node:url';
import { dirname, join } from 'node:path';
import { createHash } from 'node:crypto';
import { MS_SCENES, sceneConfig, mitsubaScene } from './scenes.js';

import { renderBasis, basisSize, sunIndex, skyIndex, SUN_ALPHA, SUN_GAMMA, SKY_K, SKY_GAMMA, SKY_FORMS, KAPPA, OCTAVES } from './basis.js';
import { loadConfigObject } from '../fixtures.js';
import { worstSunFluxRatio, COARSE } from '../../examples/webgpu-weather-volume-clouds/medium/energy.js';
import { HG, DUAL_LOBE } from './scenes.js';

const HERE = dirname(fileURLToPath(import.meta.url));
export const BASIS_STEPS = { primarySteps: 128, lightSteps: 48, verticalSteps: 48, subpixel: 2 };

/** A committed Mitsuba reference: RGB floats and their standard errors; throws when the scene changed since it was rendered. */
export function loadReference(id, tag = '') {
  const meta = JSON.parse(readFileSync(join(HERE, 'refs', `${id}${tag}.json`), 'utf8'));
  const sceneText = JSON.stringify(mitsubaScene(MS_SCENES.find((s) => s.id === id)), null, 1) + '\n';
  const sha = createHash('sha256').update(sceneText).digest('hex');
  if (sha !== meta.sceneSha256) throw new Error(`refs/${id}${tag}: rendered from another scene (sha ${meta.sceneSha256.slice(0, 12)} vs ${sha.slice(0, 12)}); run node validation/mitsuba/scenes.js and re-render`);
  const rgb = new Float32Array(readFileSync(join(HERE, 'refs', `${id}${tag}.f32`)).buffer.slice(0));
  const se = existsSync(join(HERE, 'refs', `${id}${tag}.stderr.f32`)) ? new Float32Array(readFileSync(join(HERE, 'refs', `${id}${tag}.stderr.f32`)).buffer.slice(0)) : null;
  return { meta, rgb, stderr: se };
}

/**
 * Relative RMSE and flux bias of `ours` (RGB per pixel) against the reference, with the part of the
 * RMSE the reference's own Monte Carlo noise explains removed (E[(x − r)²] = e² + σ²).
 */
export function compareToReference(ours, ref) {
  let se = 0, sr = 0, so = 0, ss = 0, noise = 0;
  const skip = fireflies(ref);
  for (let i = 0; i < ref.rgb.length; i++) {
    if (skip.has(Math.floor(i / 3))) continue;
    const r = ref.rgb[i], d = ours[i] - r;
    se += d * d; sr += r * r; so += ours[i]; ss += r; if (ref.stderr) noise += ref.stderr[i] ** 2;
  }
  const raw = Math.sqrt(se / sr), noiseRmse = Math.sqrt(noise / sr);
  return { relRmse: Math.sqrt(Math.max(0, se - noise) / sr), rawRelRmse: raw, noiseRelRmse: noiseRmse, fluxBias: so / ss - 1, excludedPixels: skip.size };
}

/**
 * Pixels whose reference is noise-dominated: the standard error across the passes exceeds half the
 * pixel's mean (a rare high-energy path — one pass put 7.9 into a pixel whose neighbours hold 1.2 —
 * or a dim silhouette pixel). They are left out of every comparison (and counted) rather than letting
 * one sample decide a scene's error.
 */
export function fireflies(ref) {
  const out = new Set();
  if (!ref.stderr) return out;
  for (let i = 0; i < ref.rgb.length; i++) if (ref.rgb[i] > 0 && ref.stderr[i] > 0.5 * ref.rgb[i]) out.add(Math.floor(i / 3));
  return out;
}

const interp = (grid, v) => {         // index and weight of v on a decreasing grid
  for (let i = 0; i < grid.length - 1; i++) if (v <= grid[i] && v >= grid[i + 1]) return [i, (grid[i] - v) / (grid[i] - grid[i + 1])];
  return [grid.length - 2, 1];
};

/** Per-pixel sun radiance (grey) of octave parameters from a basis. */
export function sunFromBasis(basis, { octaves, a, b, c, kappa = Infinity, _alpha, _gamma, _octave }) {
  const n = basis.width * basis.height, S = basisSize().sun, out = new Float64Array(n), ik = KAPPA.indexOf(kappa);
  if (ik < 0) throw new Error(`kappa ${kappa} is not on the basis grid ${KAPPA.join(', ')}`);
  for (let i = 0; i < octaves; i++) {
    const oi = _octave ?? i;
    const [ia, wa] = interp(SUN_ALPHA, _alpha ?? a ** i), [ig, wg] = interp(SUN_GAMMA, _gamma ?? c ** i), bi = b ** i;
    for (let p = 0; p < n; p++) {
      const at = (x, y) => basis.sun[p * S + sunIndex(x, y, oi, ik)];
      out[p] += bi * ((1 - wa) * ((1 - wg) * at(ia, ig) + wg * at(ia, ig + 1)) + wa * ((1 - wg) * at(ia + 1, ig) + wg * at(ia + 1, ig + 1)));
    }
  }
  return out;
}

export async function sceneBasis(scene) {
  const raw = sceneConfig(scene, { quality: 'high', lighting: { multipleScattering: { enabled: false }, skyLight: { enabled: false } } });   // the basis holds every term itself
  const fx = loadConfigObject(raw, join(HERE, '..', 'fixtures'), scene.id);
  return renderBasis(fx.config, fx.grid, BASIS_STEPS);
}

/** Which search ships: the best over κ (the escape-weighted form; κ = ∞ is in it), or MS_SHIP=classic. */
const SHIP_CLASSIC = process.env.MS_SHIP === 'classic';
/** The ground radiance Mitsuba was given for a scene (scenes.js). */
const sceneGround = (scene) => mitsubaScene(scene).sky.groundRadiance;
// Every phase the validator accepts must keep the shipped octaves inside the bound: the worst are
// near isotropic and mildly backward (checked first, so most rejections cost one evaluation).
const SEARCH_GRID = { tau: [0.1, 0.3, 1, 2, 3, 5, 10, 30, 1000], muSun: [0.005, 0.05, 0.25, 1] };
const WORST_PHASES = [{ kind: 'hg', g: -0.5 }, { kind: 'hg', g: 0 }];
const ENERGY_PHASES = [{ kind: 'hg', g: -0.5 }, { kind: 'hg', g: 0 }, { kind: 'hg', g: -0.9 }, DUAL_LOBE, HG, { kind: 'hg', g: 0.5 }, { kind: 'hg', g: 0.99 }];

const grey = (v) => { const o = new Float64Array(v.length * 3); v.forEach((x, i) => { o[3 * i] = o[3 * i + 1] = o[3 * i + 2] = x; }); return o; };

async function main() {
  const t0 = Date.now();
  const scenes = MS_SCENES.filter((s) => {
    if (!existsSync(join(HERE, 'refs', `${s.id}.json`))) return false;
    try { loadReference(s.id); return true; } catch (e) { console.log(`skip ${s.id}: ${e.message}`); return false; }
  });
  const data = [];
  for (const s of scenes) {
    const basis = await sceneBasis(s), ref = loadReference(s.id);
    const single = compareToReference(grey(sunFromBasis(basis, { octaves: 1, a: 1, b: 1, c: 1 })), ref);
    data.push({ scene: s, basis, ref, single });
    console.log(`${s.id.padEnd(26)} basis ${((Date.now() - t0) / 1000).toFixed(0)} s; single scattering vs Mitsuba: rel. RMSE ${single.relRmse.toFixed(3)}, flux ${(100 * single.fluxBias).toFixed(1)} % (reference noise ${single.noiseRelRmse.toFixed(3)})`);
  }
  // 1. Sun octaves on the fit scenes. Per (a, c) the octave images I_i are fixed, so the squared
  //    error of any (N, b) is Σ_ij b^{i+j} G_ij − 2 Σ_i b^i h_i + Σ r² (Gram matrix G, h = I·r).
  const fitSet = data.filter((d) => d.scene.role === 'fit');
  const A = [], C = [];
  for (let a = 0.05; a <= 0.951; a += 0.05) A.push(+a.toFixed(3));
  for (let c = 0; c <= 1.001; c += 0.1) C.push(+c.toFixed(3));
  const stats = fitSet.map((d) => {
    const r = d.ref.rgb, n = d.basis.width * d.basis.height, skip = fireflies(d.ref);
    let rr = 0, rs = 0, noise = 0;
    for (let i = 0; i < r.length; i++) { if (skip.has(Math.floor(i / 3))) continue; rr += r[i] * r[i]; rs += r[i]; if (d.ref.stderr) noise += d.ref.stderr[i] ** 2; }
    const table = new Map();
    for (const kappa of KAPPA) for (const a of A) for (const c of C) {
      const I = Array.from({ length: OCTAVES }, (_, i) => sunFromBasis(d.basis, { octaves: 1, a: 1, b: 1, c: 1, kappa, _alpha: a ** i, _gamma: c ** i, _octave: i }));
      const G = Array.from({ length: OCTAVES }, () => new Float64Array(OCTAVES)), h = new Float64Array(OCTAVES), s = new Float64Array(OCTAVES);
      for (let i = 0; i < OCTAVES; i++) for (let p = 0; p < n; p++) {
        if (skip.has(p)) continue;
        const rp = r[3 * p] + r[3 * p + 1] + r[3 * p + 2];
        h[i] += I[i][p] * rp; s[i] += 3 * I[i][p];
        for (let j = i; j < OCTAVES; j++) G[i][j] += 3 * I[i][p] * I[j][p];
      }
      for (let i = 0; i < OCTAVES; i++) for (let j = 0; j < i; j++) G[i][j] = G[j][i];
      table.set(`${kappa},${a},${c}`, { G, h, s });
    }
    return { rr, rs, noise, table };
  });
  console.log(`octave tables built (${((Date.now() - t0) / 1000).toFixed(0)} s)`);
  const score = (st, kappa, a, c, N, b) => {
    const { G, h, s } = st.table.get(`${kappa},${a},${c}`);
    let se = st.rr, sum = 0;
    for (let i = 0; i < N; i++) { const bi = b ** i; se -= 2 * bi * h[i]; sum += bi * s[i]; for (let j = 0; j < N; j++) se += bi * b ** j * G[i][j]; }
    return { relRmse: Math.sqrt(Math.max(0, se - st.noise) / st.rr), fluxBias: sum / st.rs - 1 };
  };
  // Energy (medium/energy.js): only parameters whose slab flux ratio stays ≤ 1 over the grid, for
  // the phases of the scenes and an isotropic one, are admissible; checked when a candidate would win.
  const energyCache = new Map();
  // The search's energy test: the two worst phases, coarse quadrature, a subset of the grid (a margin
  // of 1 % covers the coarse quadrature); every accepted candidate is then checked on the full grid.
  const energy = (kappa, N, a, b, c, phases = ENERGY_PHASES, fast = false) => {
    const key = `${kappa},${N},${a},${b},${c},${phases.length},${fast}`;
    if (!energyCache.has(key)) {
      const oct = Array.from({ length: N }, (_, i) => [a ** i, b ** i, c ** i]);
      let worst = 0;
      for (const p of phases) { worst = Math.max(worst, worstSunFluxRatio(p, oct, kappa, fast ? { grid: SEARCH_GRID, quadrature: COARSE } : {}).ratio * (fast ? 1.01 : 1)); if (worst > 1) break; }
      energyCache.set(key, worst);
    }
    return energyCache.get(key);
  };
  // Branch and bound: the flux ratio grows with b, so each (κ, N, a, c) admits b ≤ b_max. Combos are
  // visited best unconstrained score first; the constraint can only raise a score, so the walk stops
  // once the next combo's unconstrained score cannot beat the best admissible one. b_max by bisection.
  const B = []; for (let b = 0.05; b <= 1.001; b += 0.0125) B.push(+b.toFixed(4));
  const evaluate = (kappa, a, c, N, b) => {
    let worst = 0, flux = 0;
    for (const st of stats) { const r = score(st, kappa, a, c, N, b); worst = Math.max(worst, r.relRmse); flux = Math.max(flux, Math.abs(r.fluxBias)); }
    return { octaves: N, a, b, c, kappa, worst, flux, score: worst + 0.5 * flux };
  };
  const bestOver = (kappa, a, c, N, bs) => bs.reduce((best, b) => { const r = evaluate(kappa, a, c, N, b); return !best || r.score < best.score ? r : best; }, null);
  const search = (kappas) => {
    const combos = [];
    for (const kappa of kappas) for (let N = 1; N <= OCTAVES; N++) for (const a of A) for (const c of C) combos.push(bestOver(kappa, a, c, N, N === 1 ? [1] : B));
    combos.sort((x, y) => x.score - y.score);
    console.log(`  ${combos.length} combos scored (${((Date.now() - t0) / 1000).toFixed(0)} s); best unconstrained ${combos[0].score.toFixed(4)}`);
    let best = null, visited = 0, constrained = 0;
    for (const cb of combos) {
      if (best && cb.score >= best.score) break;
      visited++;
      let cand = cb;
      if (cb.octaves > 1 && energy(cb.kappa, cb.octaves, cb.a, cb.b, cb.c, WORST_PHASES, true) > 1) {
        constrained++;
        // b_max on the B grid for the two worst phases (bisection over grid indices), then every phase, fully.
        let lo = -1, hi = B.indexOf(cb.b);
        while (hi - lo > 1) { const mid = (lo + hi) >> 1; if (energy(cb.kappa, cb.octaves, cb.a, B[mid], cb.c, WORST_PHASES, true) <= 1) lo = mid; else hi = mid; }
        while (lo >= 0 && energy(cb.kappa, cb.octaves, cb.a, B[lo], cb.c) > 1) lo--;
        cand = lo >= 0 ? bestOver(cb.kappa, cb.a, cb.c, cb.octaves, B.slice(0, lo + 1)) : null;
      } else if (cb.octaves > 1 && energy(cb.kappa, cb.octaves, cb.a, cb.b, cb.c) > 1) cand = null;
      if (cand) { cand.energy = cand.octaves === 1 ? 0 : energy(cand.kappa, cand.octaves, cand.a, cand.b, cand.c); if (!best || cand.score < best.score) best = cand; }
      if (visited % 200 === 0) console.log(`  … ${visited} visited, best so far ${best ? best.score.toFixed(4) : '—'}, next unconstrained ${cb.score.toFixed(4)}`);
    }
    console.log(`  search over κ ∈ {${kappas.join(', ')}}: ${combos.length} combos, ${visited} visited, ${constrained} cut back by the energy bound`);
    return { ...best, visited, constrainedByEnergy: constrained };
  };
  const classic = search([Infinity]);
  console.log('classic octaves (κ = ∞)', classic);
  const best = search(KAPPA);
  console.log('best octaves', best);
  const chosen = SHIP_CLASSIC ? classic : best;
  // 2. Sky term on the sky scenes: the sun part is fixed to the chosen octaves, then every (form, k, γ)
  //    of the basis is scored; no free gain (the radiances are the scene's).
  const skySet = data.filter((d) => d.scene.role === 'sky');
  let sky = null;
  const skyImage = (d, form, ik, ig) => {
    const n = d.basis.width * d.basis.height, S = basisSize().sky, sunImg = sunFromBasis(d.basis, chosen), out = new Float64Array(3 * n);
    const Ls = d.scene.sky.radiance, Lg = sceneGround(d.scene);
    for (let p = 0; p < n; p++) for (let ch = 0; ch < 3; ch++) {
      out[3 * p + ch] = sunImg[p] + Ls[ch] * d.basis.sky[p * S + skyIndex(form, ik, ig, false)] + Lg[ch] * d.basis.sky[p * S + skyIndex(form, ik, ig, true)];
    }
    return out;
  };
  // The library implements the diffusion form t = 1/(1 + kτ); the exponential form is scored for the record.
  const skyByForm = {};
  if (skySet.length) for (const form of SKY_FORMS) SKY_K.forEach((k, ik) => SKY_GAMMA.forEach((gamma, ig) => {
    let worst = 0, flux = 0;
    for (const d of skySet) { const r = compareToReference(skyImage(d, form, ik, ig), d.ref); worst = Math.max(worst, r.relRmse); flux = Math.max(flux, Math.abs(r.fluxBias)); }
    const sc = worst + 0.5 * flux;
    if (!skyByForm[form] || sc < skyByForm[form].score) skyByForm[form] = { form, diffusion: k, anisotropy: gamma, worst, flux, score: sc, ik, ig };
  }));
  sky = skyByForm.diffusion ?? null;
  if (sky) console.log('sky term', sky, 'exp form for comparison', skyByForm.exp);
  const report = data.map((d) => ({ id: d.scene.id, role: d.scene.role, single: d.single,
    fitted: compareToReference(d.scene.role === 'sky' && sky ? skyImage(d, sky.form, sky.ik, sky.ig) : grey(sunFromBasis(d.basis, chosen)), d.ref) }));
  for (const r of report) console.log(`${r.id.padEnd(26)} fitted: rel. RMSE ${r.fitted.relRmse.toFixed(3)}, flux ${(100 * r.fitted.fluxBias).toFixed(1)} %`);
  const { ik: _ik, ig: _ig, ...skyOut } = sky ?? {};
  writeFileSync(join(HERE, '..', 'evidence', 'ms-fit.json'), JSON.stringify({ generatedAt: new Date().toISOString(), command: 'node validation/mitsuba/fit.js', basisSteps: BASIS_STEPS,
    octaves: { ...chosen, kappa: String(chosen.kappa) }, classic: { ...classic, kappa: String(classic.kappa) }, escapeWeighted: { ...best, kappa: String(best.kappa) },
    sky: sky ? skyOut : null, skyExpForm: skyByForm.exp ? (({ ik, ig, ...x }) => x)(skyByForm.exp) : null, scenes: report, references: data.map((d) => ({ id: d.scene.id, spp: d.ref.meta.spp, passes: d.ref.meta.passes, sha256: d.ref.meta.outputSha256, relStdErr: d.ref.meta.relStdErr })) }, null, 1) + '\n');
}

if (process.argv[1] && import.meta.url === pathToFileURL(process.argv[1]).href) await main();
