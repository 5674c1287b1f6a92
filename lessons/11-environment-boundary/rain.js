// A minimal rain consumer for lesson 11 (app code): it reads only the clouds' committed
// PrecipitationEmissionSnapshot, keeps its own delivery ledger (mass that reached the ground after the
// declared fall delay; delivery accounting is the rain's, not the clouds'), and draws streaks whose
// density over the ground follows the committed flux.
import * as THREE from 'three/webgpu';

/** Flux (kg m⁻² s⁻¹) that fills the streak budget: 0.1 mm/h (a drizzle already shows). */
const FULL_FLUX = 0.1 / 3600;
const STREAK = 40;    // m: long enough to read at a low render scale

export class RainConsumer {
  constructor(scene, { count = 3000, radius = 900 } = {}) {
    this.count = count; this.radius = radius;
    this.positions = new Float32Array(count * 6);
    this.geometry = new THREE.BufferGeometry();
    this.geometry.setAttribute('position', new THREE.BufferAttribute(this.positions, 3));
    // No depth write: streaks thinner than the cloud target's 4×4 blocks would land in its depth-aware
    // reconstruction as disocclusions every frame (holes in the clouds). The price: a streak in front
    // of a cloud is dimmed by that cloud's transmittance, as if it were behind it.
    this.lines = new THREE.LineSegments(this.geometry, new THREE.LineBasicNodeMaterial({ color: new THREE.Color().setRGB(0.85, 0.9, 1, THREE.LinearSRGBColorSpace), transparent: true, opacity: 0.9, depthWrite: false }));
    this.lines.frustumCulled = false;
    scene.add(this.lines);
    this.drops = Array.from({ length: count }, () => ({ x: 0, y: -1e4, z: 0 }));
    /** The rain's SurfaceExchange batch ledger: delivered mass (kg over the tile), record by record. */
    this.ledger = { batches: [], delivered: 0, pending: [] };
    this.emission = null;
  }

  /** The committed emission's flux (kg m⁻² s⁻¹) at a world point, or 0. */
  fluxAt(x, z) {
    const e = this.emission;
    if (!e) return 0;
    const g = e.grid, [n] = g.cells, fr = (v) => v - Math.floor(v);
    const i = Math.floor(fr((x - g.tileOrigin[0]) / g.tileExtent[0]) * n), j = Math.floor(fr((z - g.tileOrigin[1]) / g.tileExtent[1]) * n);
    return e.channels.liquidMassFlux.value[i + n * j] + e.channels.iceMassFlux.value[i + n * j];
  }

  /**
   * Take a newly committed emission (by generation) and book its delivery after the fall delay. The
   * books are the rain's own (a SurfaceExchange batch ledger): each delivered batch is a frozen record
   * with its applicationInterval, the emission interval shifted by the fall delay.
   */
  consume(emission, time) {
    if (emission && emission !== this.emission) {
      this.emission = emission;
      const iv = emission.emissionInterval, f = emission.phaseFractions;
      for (const phase of ['liquid', 'ice']) {
        const d = emission.fallModel.delayS[phase], mass = emission.totalMass * f[phase];
        if (mass > 0) this.ledger.pending.push({ generation: emission.generation, phase, mass, applicationInterval: { kind: 'PhysicsTimeInterval', clockId: iv.clockId, start: iv.start + d, end: iv.end + d } });
      }
    }
    const due = this.ledger.pending.filter((b) => b.applicationInterval.end <= time);
    this.ledger.pending = this.ledger.pending.filter((b) => b.applicationInterval.end > time);
    for (const b of due) { this.ledger.delivered += b.mass; this.ledger.batches.push(Object.freeze({ kind: 'InteractionRecord', ...b })); }
    if (this.ledger.batches.length > 64) this.ledger.batches.splice(0, this.ledger.batches.length - 64);
  }

  /** Move the streaks: fall at the liquid fall speed; respawn under the cloud base where the flux allows. */
  update(camera, dt) {
    const e = this.emission, base = e?.grid.baseAltitude ?? 1000, v = e?.fallModel.fallSpeed.liquid ?? 5, drift = e?.fallModel.horizontalDrift.liquid ?? [0, 0, 0];
    const delay = e?.fallModel.delayS.liquid ?? 1, P = this.positions, c = camera.position;
    // Streaks fall 20× faster than rain does, so a viewer sees them move; where they start follows the flux.
    const fall = 20 * v * dt;
    this.drops.forEach((d, k) => {
      d.y -= fall; d.x += (20 * drift[0] / delay) * dt; d.z += (20 * drift[2] / delay) * dt;
      if (d.y < 0) {
        const x = c.x + (Math.random() * 2 - 1) * this.radius, z = c.z + (Math.random() * 2 - 1) * this.radius;
        const p = Math.min(1, this.fluxAt(x, z) / FULL_FLUX);
        if (Math.random() < p) { d.x = x; d.z = z; d.y = base * Math.random(); } else d.y = -1e4;
      }
      P.set([d.x, d.y, d.z, d.x, d.y + STREAK, d.z], 6 * k);
    });
    this.geometry.attributes.position.needsUpdate = true;
  }

  dispose() { this.lines.removeFromParent(); this.geometry.dispose(); this.lines.material.dispose(); }
}
