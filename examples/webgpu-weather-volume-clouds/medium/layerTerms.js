// Per-layer terms in TSL, shared by the density (medium/weatherDensity.js) and its majorant
// (majorant/MacrocellGrid.js), so the bound is built from the same functions it bounds
// (references/weather-volume-and-reconstruction.md §2). At normalized height hn ∈ [0, 1] of layer L:
//   profile P = rise(hn)·fall(hn),  rise = smoothstep(0, rampUp, hn),  fall = 1 − smoothstep(1 − rampDown, 1, hn)
//   coverage c = w^(1 − 0.7·anvilBias·hn)  (w = weather value × coverage × coverage scale, clamped to 1)
//   mass ceiling = densityScale·(1 + precipitation)   (shape ≤ 1, erosion only lowers ρ)
import { float, smoothstep, pow, select, min, max } from 'three/tsl';

export const profileRise = (L, hn) => smoothstep(0, Math.max(L.profile.rampUp, 1e-4), hn);
export const profileFall = (L, hn) => float(1).sub(smoothstep(1 - Math.max(L.profile.rampDown, 1e-4), 1, hn));

/** Profile at a point, and its upper bound over a height interval [hn0, hn1] (a rising times a falling ramp). */
export const profile = (L, hn) => profileRise(L, hn).mul(profileFall(L, hn));
export const profileMajorant = (L, hn0, hn1) => min(profileRise(L, hn1), profileFall(L, hn0));

/** Weather value → effective coverage (anvil widening with height); monotone in w, largest at the top. */
export const coverageAt = (L, w, hn) => select(w.greaterThan(0), pow(w, float(1).sub(hn.mul(0.7 * L.anvilBias))), float(0));

/** Weather-map value times the layer's coverage and the global coverage scale, in [0, 1]. */
export const scaledCoverage = (L, w, coverageScale) => min(max(w, 0).mul(L.coverage).mul(coverageScale), 1);

/** densityScale·(1 + precipitation): no sample of the layer exceeds this. */
export const massCeiling = (L) => L.densityScale * (1 + L.precipitation);
