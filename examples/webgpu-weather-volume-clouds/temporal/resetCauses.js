// Explicit reasons to drop the whole history (lesson 08). Ordinary motion is reprojected, never a
// reset: only a change that reprojection cannot follow is one. Pure functions of two frame records.
const DEG = Math.PI / 180;
/**
 * A jump of the sun's irradiance by more than this fraction in one frame is a sun jump: every history
 * texel holds the old light, and blending it out takes the response time (a sparse route re-marches a
 * pixel only every s² frames), so a step change of the light would ghost for seconds.
 */
export const IRRADIANCE_JUMP = 0.25;

/**
 * @typedef {{ eye: number[], forward: number[], sun: number[], irradiance?: number[], time: number, coverage: number,
 *   width: number, height: number, structure: string, weather: unknown }} FrameRecord
 */

/**
 * The first reason the history of `prev` cannot serve `cur`, or null.
 * @param {FrameRecord | null} prev
 * @param {FrameRecord} cur
 * @param {object} t normalized `temporal` params
 * @returns {null | 'first-frame' | 'resize' | 'tier-change' | 'teleport' | 'camera-cut' | 'sun-jump' | 'weather-jump'}
 */
export function resetCause(prev, cur, t) {
  if (!prev) return 'first-frame';
  if (prev.width !== cur.width || prev.height !== cur.height) return 'resize';
  if (prev.structure !== cur.structure) return 'tier-change';
  const dist = Math.hypot(cur.eye[0] - prev.eye[0], cur.eye[1] - prev.eye[1], cur.eye[2] - prev.eye[2]);
  if (dist > t.teleportDistance) return 'teleport';
  const angle = (a, b) => Math.acos(Math.min(1, Math.max(-1, a[0] * b[0] + a[1] * b[1] + a[2] * b[2])));
  if (angle(prev.forward, cur.forward) > t.cutAngleDeg * DEG) return 'camera-cut';
  if (angle(prev.sun, cur.sun) > t.sunJumpDeg * DEG) return 'sun-jump';
  if (prev.irradiance && cur.irradiance) {
    const ref = Math.max(...prev.irradiance, 1e-30);
    if (Math.max(...cur.irradiance.map((e, c) => Math.abs(e - prev.irradiance[c]))) > IRRADIANCE_JUMP * ref) return 'sun-jump';
  }
  if (Math.abs(cur.time - prev.time) > t.timeJump || Math.abs(cur.coverage - prev.coverage) > 0.05 || cur.weather !== prev.weather) return 'weather-jump';
  return null;
}

/** Per-pixel history reasons the resolve kernel writes (aux.b) and the debug view colours. */
export const HISTORY_REASONS = Object.freeze(['accepted', 'off-screen', 'disoccluded', 'too-fast', 'reset', 'non-finite', 'clipped', 'no-history']);
