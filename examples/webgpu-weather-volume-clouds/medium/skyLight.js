// Sky and ground light, a declared approximation (lighting.skyLight; refused in reference quality).
// The sky is an isotropic radiance L_sky over the upper hemisphere, the ground a Lambertian surface of
// albedo A lit by the unshadowed sun and sky, i.e. L_gnd = A (E μ☉⁺ + π L_sky)/π over the lower one.
// A sample at x adds, per unit scattering coefficient,
//   j_sky/σs = L_sky · H(μ) · t(τ↑) + L_gnd · (1 − H(μ)) · t(τ↓)
// where τ↑ / τ↓ is the optical depth straight up / down to the medium's bounds (marched in a few
// steps), t(τ) = 1/(1 + kτ) the diffuse transmission of a conservative slab in the two-stream
// (diffusion) limit, with k fitted to Mitsuba's full multiple scattering (lesson 07), and H(μ) the
// share of an isotropic upper hemisphere's light a phase function sends into the direction towards the
// camera, μ = its up-component: H = clamp(½ − ¾ γ ḡ μ, 0, 1), the first Legendre moment of the
// phase (ḡ its mean cosine), damped by γ because multiply scattered sky light arrives less peaked.
// Pure JS, shared by the CPU reference, the uniforms and the fit.

/** Mean cosine ḡ of a normalized phase config. */
export function phaseMeanCosine(phase) {
  if (phase.kind === 'dualLobe') return phase.w1 * phase.g1 + phase.w2 * phase.g2;
  if (phase.kind === 'isotropic') return 0;
  if (phase.kind === 'cornetteShanks') { const g = phase.g; return (3 * g * (4 + g * g)) / (5 * (2 + g * g)); }
  return phase.g;
}

/** H(μ): share of the upper hemisphere's isotropic light scattered towards a direction with up-component μ. */
export const hemisphereUp = (mu, gEff) => Math.min(1, Math.max(0, 0.5 - 0.75 * gEff * mu));

/** t(τ) = 1/(1 + kτ): diffuse transmission through optical depth τ (two-stream limit, k fitted). */
export const diffuseTransmission = (k, tau) => 1 / (1 + k * tau);

/** Radiance of a Lambertian ground of albedo A under the unshadowed sun (E, μ☉ = its up-component) and sky. */
export const groundRadiance = (albedo, E, muSun, skyRadiance) => skyRadiance.map((L, c) => (albedo * (E[c] * Math.max(muSun, 0) + Math.PI * L)) / Math.PI);

/** True when a normalized sky sends no light (the sky term then adds exactly nothing). */
export const skyIsBlack = (sky) => !sky || (sky.radiance.every((v) => v === 0) && (sky.groundRadiance ?? [0, 0, 0]).every((v) => v === 0) && !(sky.groundAlbedo > 0));
