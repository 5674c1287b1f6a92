// Browser-safe measures of the temporal gates (lessons 08–09), shared by the Node gates and the
// lessons' in-page self-checks.

/** Pixels whose (2r+1)² neighbourhood spans a ray-end jump of more than 1 in ln t_end: a silhouette. */
export function edgeMask(lnEnd, W, H, r = 2) {
  const mask = new Uint8Array(W * H);
  for (let y = 0; y < H; y++) for (let x = 0; x < W; x++) {
    let lo = Infinity, hi = -Infinity;
    for (let dy = -r; dy <= r; dy++) for (let dx = -r; dx <= r; dx++) {
      const v = lnEnd[Math.min(H - 1, Math.max(0, y + dy)) * W + Math.min(W - 1, Math.max(0, x + dx))];
      lo = Math.min(lo, v); hi = Math.max(hi, v);
    }
    mask[y * W + x] = hi - lo > 1 ? 1 : 0;
  }
  return mask;
}

/**
 * Cloud light an upsample puts on the near-object side of a silhouette (where the reference has none:
 * nothing lies in front of the object), as a fraction of the reference's light on the sky side.
 * @param {Float32Array} out rgba (L, T) @param {Float32Array} ref @param {Float32Array} lnEnd ln ray end per pixel
 * @param {number} nearEnd ray ends below this (m) are the object
 */
export function silhouetteBleed(out, ref, lnEnd, W, H, nearEnd = 1000) {
  const mask = edgeMask(lnEnd, W, H), near = Math.log(nearEnd), lum = (a, i) => (a[4 * i] + a[4 * i + 1] + a[4 * i + 2]) / 3;
  let onObject = 0, onSky = 0, nObject = 0, nSky = 0;
  for (let i = 0; i < W * H; i++) if (mask[i]) {
    if (lnEnd[i] < near) { onObject += lum(out, i); nObject++; } else { onSky += lum(ref, i); nSky++; }
  }
  return { bleed: onObject / Math.max(1e-30, onSky), objectEdge: nObject, skyEdge: nSky, mask };
}
