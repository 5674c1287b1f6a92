// What the renderer is handed, in three owners' parts and one sealed snapshot:
//   PhysicsPresentationCandidate (the clouds; view-independent): committed generations as
//     previous/current pairs, each arm with its own instant and provenance, plus leases and event ranges;
//   CameraViewPublication (the camera owner): previous/current render-sample instants, render-origin
//     transforms and view/projection matrices;
//   ViewPreparationPublication (per view): visibility, acceleration, shadow-view and cache refs,
//     reactive epochs, reset dependencies, the leases of camera-dependent generations;
//   PhysicsPresentationSnapshot: ids and refs only, with a closureManifest that closes the leases and
//     event ranges exactly (verifyClosure).
import { CloudBoundaryError, require_, deepFreeze } from './errors.js';

const POLICIES = ['hold', 'analytic', 'none'];
/** Fields a candidate must not carry: anything camera- or view-dependent. */
const VIEW_FIELDS = ['camera', 'renderOrigin', 'globalToRender', 'globalToRenderPrevious', 'globalToRenderCurrent', 'viewMatrix', 'projectionMatrix', 'shadowEpoch', 'cacheEpoch', 'history', 'reconstruction'];

/** One arm's provenance (never shared between the previous and current arms). */
export function sampleProvenance({ generation, sourceInstant, presentedInstant, policy, stream }) {
  require_(POLICIES.includes(policy), 'provenance.policy', 'policy', `must be one of ${POLICIES.join(', ')} (explicit), got ${policy}`);
  return { kind: 'PresentationSampleProvenance', stream, generation, sourceInstant, presentedInstant, policy };
}

/**
 * The clouds' candidate for a requested instant, from the previous and current committed publications.
 * @param {{ candidateId: string, requestedPresentationInstant: object, previous: object, current: object, policy?: string, leases: object[] }} o
 *   previous/current: committed publications ({ density, emission|null }); policy: how each arm reaches the requested instant
 */
export function presentationCandidate({ candidateId, requestedPresentationInstant, previous, current, policy = 'analytic', leases }) {
  const pairs = [];
  const pair = (stream, prev, cur) => {
    const arm = (x, instant) => ({ generation: x.generation, presentedInstant: instant,
      provenance: sampleProvenance({ stream, generation: x.generation, sourceInstant: x.instant, presentedInstant: instant, policy }) });
    pairs.push({ kind: 'PresentedStatePair', pairId: `${candidateId}/${stream}`, stream,
      previousPresented: arm(prev, prev.presentedInstant ?? prev.instant), currentPresented: arm(cur, requestedPresentationInstant) });
  };
  pair('cloudDensity', previous.density, current.density);
  if (current.emission) pair('precipitationEmission', (previous.emission ?? current.emission), current.emission);
  const ranges = pairs.map((p) => ({ rangeId: `${p.pairId}/events`, stream: p.stream, first: p.previousPresented.generation, last: p.currentPresented.generation }));
  return deepFreeze({ kind: 'PhysicsPresentationCandidate', candidateId, requestedPresentationInstant, presentedStatePairs: pairs, resourceLeases: leases, eventSequenceRanges: ranges });
}

/** Refuse a candidate that carries view state. */
export function checkCandidate(c) {
  require_(c?.kind === 'PhysicsPresentationCandidate', 'candidate', 'not-candidate', 'must be a PhysicsPresentationCandidate');
  for (const k of VIEW_FIELDS) require_(!(k in c), `candidate.${k}`, 'view-state', 'a candidate is view-independent: camera, render origin, matrices, epochs and history belong to the view publications');
  for (const [i, p] of c.presentedStatePairs.entries()) {
    require_(p.previousPresented.provenance !== p.currentPresented.provenance, `candidate.presentedStatePairs[${i}]`, 'shared-provenance', 'previous and current arms need their own provenance records');
  }
  return c;
}

const mat = (m) => Array.from(m.elements ?? m);

/**
 * The camera owner's side: publishes a CameraViewPublication per frame, previous = last current.
 * The render origin is the camera's position (camera-relative rendering): globalToRender = translate(−eye).
 */
export class CameraViewPublisher {
  constructor({ targetId = 'canvas', viewId = 'main', source = 'camera-owner' } = {}) { Object.assign(this, { targetId, viewId, source, last: null, count: 0 }); }

  /** @param {import('three/webgpu').PerspectiveCamera} camera world matrix up to date @param {object} instant PhysicsInstant of this render sample */
  publish(camera, instant) {
    const e = camera.matrixWorld.elements, eye = [e[12], e[13], e[14]];
    const cur = { instant, globalToRender: { source: this.source, matrix: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, -eye[0], -eye[1], -eye[2], 1] },
      viewMatrix: mat(camera.matrixWorldInverse), projectionMatrix: mat(camera.projectionMatrix), eye };
    const prev = this.last ?? cur;
    this.last = cur;
    return deepFreeze({ kind: 'CameraViewPublication', publicationId: `${this.viewId}/${++this.count}`, presentationTargetId: this.targetId, viewId: this.viewId,
      previousRenderSampleInstant: prev.instant, currentRenderSampleInstant: cur.instant,
      globalToRenderPrevious: prev.globalToRender, globalToRenderCurrent: cur.globalToRender,
      viewMatrixPrevious: prev.viewMatrix, viewMatrixCurrent: cur.viewMatrix, projectionMatrixPrevious: prev.projectionMatrix, projectionMatrixCurrent: cur.projectionMatrix });
  }

  /** Forget the previous view (a camera cut): the next publication has previous = current. */
  cut() { this.last = null; }
}

/** Check a camera publication the temporal pass reads. */
export function checkCameraView(v) {
  require_(v?.kind === 'CameraViewPublication', 'cameraView', 'not-publication', 'must be a CameraViewPublication');
  for (const k of ['viewMatrixPrevious', 'viewMatrixCurrent', 'projectionMatrixPrevious', 'projectionMatrixCurrent']) {
    require_(Array.isArray(v[k]) && v[k].length === 16 && v[k].every(Number.isFinite), `cameraView.${k}`, 'not-matrix', 'must be 16 finite numbers (column-major)');
  }
  for (const k of ['globalToRenderPrevious', 'globalToRenderCurrent']) require_(typeof v[k]?.source === 'string' && v[k].matrix?.length === 16, `cameraView.${k}`, 'not-qualified', 'must be { source, matrix[16] }');
  return v;
}

/** The per-view preparation: refs and leases of camera-dependent products. */
export function viewPreparationPublication({ viewPreparationId, cameraPublicationId, visibilityPublicationRefs = [], accelerationPublicationRefs = [], shadowViewPublicationRefs = [],
  cachePublicationRefs = [], reactiveEpochs = {}, reactivePublications = [], resetDependencies = [], resourceLeases = [], resourceLeaseRefs = [] }) {
  return deepFreeze({ kind: 'ViewPreparationPublication', viewPreparationId, cameraPublicationId, visibilityPublicationRefs, accelerationPublicationRefs, shadowViewPublicationRefs,
    cachePublicationRefs, reactiveEpochs, reactivePublications, resetDependencies, resourceLeases, resourceLeaseRefs });
}

/** Seal: ids and refs only; the manifest lists exactly the leases and event ranges the parts hold. */
export function sealPresentationSnapshot({ snapshotId, candidate, cameraView, viewPreparation, sealVersion = 1 }) {
  checkCandidate(candidate); checkCameraView(cameraView);
  require_(viewPreparation.cameraPublicationId === cameraView.publicationId, 'viewPreparation.cameraPublicationId', 'mismatch', 'must name the camera publication it prepares');
  const leaseIds = [...candidate.resourceLeases.map((l) => l.leaseId), ...viewPreparation.resourceLeases.map((l) => l.leaseId)].sort();
  const rangeIds = candidate.eventSequenceRanges.map((r) => r.rangeId).sort();
  return deepFreeze({ kind: 'PhysicsPresentationSnapshot', snapshotId, candidateId: candidate.candidateId, cameraPublicationId: cameraView.publicationId,
    viewPreparationId: viewPreparation.viewPreparationId, presentationTargetId: cameraView.presentationTargetId, viewId: cameraView.viewId,
    presentedStatePairRefs: candidate.presentedStatePairs.map((p) => p.pairId), resourceLeaseRefs: [...leaseIds, ...viewPreparation.resourceLeaseRefs].filter((x, i, a) => a.indexOf(x) === i).sort(),
    eventSequenceRanges: rangeIds, closureManifest: { exactRequiredLeaseIds: leaseIds, exactEventRangeIds: rangeIds }, sealVersion });
}

/**
 * The closure is exact: every lease the bindings need is listed, and nothing else; same for event ranges.
 * Throws CloudBoundaryError naming the first missing or extra id.
 */
export function verifyClosure(snapshot, { candidate, viewPreparation }) {
  const need = new Set([...candidate.resourceLeases.map((l) => l.leaseId), ...viewPreparation.resourceLeases.map((l) => l.leaseId)]);
  const have = new Set(snapshot.closureManifest.exactRequiredLeaseIds);
  for (const id of need) if (!have.has(id)) throw new CloudBoundaryError('closureManifest.exactRequiredLeaseIds', 'missing-lease', `lacks lease ${id}`);
  for (const id of have) if (!need.has(id)) throw new CloudBoundaryError('closureManifest.exactRequiredLeaseIds', 'extra-lease', `lists lease ${id} that no binding holds`);
  const rNeed = new Set(candidate.eventSequenceRanges.map((r) => r.rangeId)), rHave = new Set(snapshot.closureManifest.exactEventRangeIds);
  for (const id of rNeed) if (!rHave.has(id)) throw new CloudBoundaryError('closureManifest.exactEventRangeIds', 'missing-range', `lacks event range ${id}`);
  for (const id of rHave) if (!rNeed.has(id)) throw new CloudBoundaryError('closureManifest.exactEventRangeIds', 'extra-range', `lists event range ${id} that no pair holds`);
  for (const id of snapshot.presentedStatePairRefs) require_(candidate.presentedStatePairs.some((p) => p.pairId === id), 'presentedStatePairRefs', 'dangling', `${id} is not a pair of candidate ${candidate.candidateId}`);
  return true;
}
