// Step walkers: how the primary march visits one segment [t0, t1] of a ray from the eye.
// Each calls `step(x, h)` (march/scatteringStep.js) and `exitCheck(ℓrest)` after every step and
// stops when `done` is set. The lattice is t0 + (i + ξ)·h0 with h0 = ℓ/n, n = max(1, ⌈ℓ/Δ⌉).
//   fixed      — every lattice sample (lessons 01–03);
//   macrocells — the lattice, but a sample whose cell majorant is 0 jumps past the cell's exit,
//                in the style of pbrt-v4's DDAMajorantIterator (lesson 05);
//   adaptive   — steps double through air whose majorant is ≤ emptyDensity (lesson 04).
import { float, int, Loop, If, Break, max, min, ceil, select } from 'three/tsl';

/** @typedef {{ t0: Node, t1: Node, count: Node, h0: Node, xi: Node, dir: Node, step: Function,
 *   exitCheck: Function, done: Node, remaining: Node }} Walk */

/** @param {Walk} w */
export function fixedWalker(w) {
  Loop({ start: int(0), end: int(w.count), type: 'int' }, ({ i }) => {
    const t = w.t0.add(float(i).add(w.xi).mul(w.h0));
    w.step(w.dir.mul(t), w.h0);
    w.exitCheck(w.t1.sub(w.t0.add(float(i).add(1).mul(w.h0))).add(w.remaining));
    If(w.done.equal(1), () => { Break(); });
  });
}

/**
 * Lesson 05: a sample whose macrocell majorant is 0 (ρ ≡ 0 in the cell, proven by construction)
 * jumps to the first lattice sample past the cell's exit; with a fixed offset the image is unchanged by
 * construction (with a jittered one a step whose sample is in air but whose centre is dense would be split
 * by the fixed walker and is skipped here; lesson 05 shows one fixture where that does not occur).
 * @param {Walk} w @param {object} ctx march context (macro lookup, counters, debug check)
 */
// #region lesson-05-dda
export function macrocellWalker(w, ctx) {
  const { macro, count, field } = ctx;
  const n = int(w.count), idx = int(0).toVar();
  Loop({ start: int(0), end: n, type: 'int' }, () => {
    If(idx.greaterThanEqual(n), () => { Break(); });
    const t = w.t0.add(float(idx).add(w.xi).mul(w.h0));
    const x = w.dir.mul(t).toVar();
    const cell = macro.lookup(x, w.dir);
    count('probes', 1);
    If(cell.majorant.lessThanEqual(0), () => {
      const next = max(idx.add(1), int(ceil(t.add(cell.exit).sub(w.t0).div(w.h0).sub(w.xi)))).toVar();
      const last = min(next, n);
      if (ctx.occupiedSkipCheck) {
        // Debug build: evaluate every skipped sample and count those with ρ > 0 (must stay 0).
        Loop({ start: idx, end: last, type: 'int', name: 'q' }, ({ q }) => {
          If(float(field.sample(w.dir.mul(w.t0.add(float(q).add(w.xi).mul(w.h0))))).greaterThan(0), () => { count('occupiedSkipped', 1); });
        });
      }
      count('skipped', float(last.sub(idx)));
      idx.assign(next);
    }).Else(() => {
      w.step(x, w.h0);
      w.exitCheck(w.t1.sub(w.t0.add(float(idx).add(1).mul(w.h0))).add(w.remaining));
      idx.addAssign(1);
    });
    If(w.done.equal(1), () => { Break(); });
  });
}
// #endregion

/**
 * Lesson 04: steps double (to ≤ maxStepStretch·h0, and never beyond one weather texel, so the
 * bilinear majorant cannot step over a covered texel between two empty samples) while the majorant
 * is ≤ emptyDensity; a stretched step whose sample sees a larger majorant is thrown away and retaken at h0.
 * @param {Walk} w @param {object} ctx march context
 */
// #region lesson-04-adaptive
export function adaptiveWalker(w, ctx) {
  const { count, field, state, maxGrownStep } = ctx, u = state.uniforms;
  const t = w.t0.toVar(), stretch = float(1).toVar();
  Loop({ start: int(0), end: int(w.count).mul(2).add(2), type: 'int' }, () => {
    If(t.greaterThanEqual(w.t1.sub(w.h0.mul(1e-3))), () => { Break(); });
    const h = min(min(w.h0.mul(stretch), max(w.h0, maxGrownStep)), w.t1.sub(t)).toVar();
    const x = w.dir.mul(t.add(w.xi.mul(h))).toVar();
    const grow = float(0).toVar(), reject = float(0).toVar();
    If(stretch.greaterThan(1), () => {
      count('probes', 1);
      If(float(field.majorant(x)).greaterThan(u.emptyDensity), () => { reject.assign(1); stretch.assign(1); }).Else(() => { grow.assign(1); });
    });
    If(reject.equal(0), () => {
      const rho = w.step(x, h);
      t.addAssign(h);
      If(grow.equal(0).and(rho.lessThanEqual(u.emptyDensity)), () => {
        count('probes', 1);
        grow.assign(select(float(field.majorant(x)).lessThanEqual(u.emptyDensity), float(1), float(0)));
      });
      stretch.assign(select(grow.equal(1), min(stretch.mul(2), u.maxStepStretch), float(1)));
      w.exitCheck(w.t1.sub(t).add(w.remaining));
      If(w.done.equal(1), () => { Break(); });
    });
  });
}
// #endregion
