// A host TAA's jitter (three's TRAANode: a whole-frame view offset under a pixel) is taken out of the
// camera the clouds follow; a tile of a larger frame is not; the app's camera is never touched.
import { describe, it, expect } from 'vitest';
import { PerspectiveCamera } from 'three/webgpu';
import { isHostJitter, followedCamera, jitterScratch, nonFiniteCamera } from '../examples/webgpu-weather-volume-clouds/state/hostJitter.js';
import { clouds } from '../examples/webgpu-weather-volume-clouds/CloudsNode.js';

const camera = () => { const c = new PerspectiveCamera(60, 16 / 9, 1, 1e5); c.position.set(10, 500, 20); c.lookAt(1000, 900, 0); c.updateMatrixWorld(); return c; };

describe('host jitter', () => {
  it('a sub-pixel whole-frame view offset is a jitter; a tile or a larger shift is not', () => {
    const c = camera();
    expect(isHostJitter(c, 640, 360)).toBe(false);
    c.setViewOffset(640, 360, 0.3, -0.4, 640, 360); expect(isHostJitter(c, 640, 360)).toBe(true);
    c.setViewOffset(1280, 360, 640, 0, 640, 360); expect(isHostJitter(c, 640, 360)).toBe(false);   // the right half of a wider frame
    c.setViewOffset(640, 360, 3, 0, 640, 360); expect(isHostJitter(c, 640, 360)).toBe(false);
    c.setViewOffset(1, 1, 0.25, 0, 1, 1); expect(isHostJitter(c, 640, 360)).toBe(false);    // a quarter of the frame in units of 1: 160 px
    c.setViewOffset(1280, 720, 0.9, 0, 1280, 720); expect(isHostJitter(c, 640, 360)).toBe(true); // TRAANode at pixel ratio 2: under a pixel
  });
  it('"remove" follows the camera without the offset and leaves the app\'s camera jittered', () => {
    const c = camera(), plain = camera();
    c.setViewOffset(640, 360, 0.37, -0.21, 640, 360);
    const before = c.projectionMatrix.clone();
    const f = followedCamera(c, 'remove', jitterScratch(), 640, 360);
    expect(f).not.toBe(c);
    expect(f.projectionMatrix.elements.map((x, i) => Math.abs(x - plain.projectionMatrix.elements[i])).every((d) => d < 1e-12)).toBe(true);
    expect(f.matrixWorld.equals(c.matrixWorld)).toBe(true);
    // a camera whose userData cannot be cloned (Object3D.copy would JSON it) is still followed
    const cyc = {}; cyc.self = cyc; c.userData = cyc;
    expect(() => followedCamera(c, 'remove', jitterScratch(), 640, 360)).not.toThrow();
    expect(c.projectionMatrix.equals(before)).toBe(true);
    expect(c.view.enabled).toBe(true);
    // the jittered projection differs from the plain one in its offset terms only (P02, P12)
    expect(Math.abs(before.elements[8] - plain.projectionMatrix.elements[8])).toBeGreaterThan(1e-4);
  });
  it('"follow" and a tile keep the app\'s camera', () => {
    const c = camera(); c.setViewOffset(640, 360, 0.37, -0.21, 640, 360);
    expect(followedCamera(c, 'follow', jitterScratch(), 640, 360)).toBe(c);
    c.setViewOffset(1280, 360, 640, 0, 640, 360);
    expect(followedCamera(c, 'remove', jitterScratch(), 640, 360)).toBe(c);
  });
  it('clouds() defaults to "remove"; "follow" is accepted; anything else is refused by name', () => {
    expect(clouds(null, camera()).params.temporal.hostJitter).toBe('remove');
    expect(clouds(null, camera(), { temporal: { hostJitter: 'follow' } }).params.temporal.hostJitter).toBe('follow');
    expect(() => clouds(null, camera(), { temporal: { hostJitter: 'sometimes' } })).toThrow(/temporal\.hostJitter/);
  });
  it('a camera with no rays is named: camera.aspect NaN (three r185 TRAANode\'s first frame) or a non-finite world matrix', () => {
    const c = camera();
    expect(nonFiniteCamera(c)).toBe(null);
    c.setViewOffset(null, null, 0, -0.17, null, null);     // what TRAANode does before its beauty target has a size (its RTT's width is null)
    expect(c.aspect).toBeNaN();
    expect(isHostJitter(c, 640, 360)).toBe(false);   // no frame size: not a jitter the node can take out, so the camera is followed as it is
    expect(nonFiniteCamera(followedCamera(c, 'remove', jitterScratch(), 640, 360))).toMatch(/camera\.projectionMatrix is not finite \(camera\.aspect NaN/);
    const d = camera(); d.matrixWorld.elements[12] = NaN;
    expect(nonFiniteCamera(d)).toBe('camera.matrixWorld is not finite');
  });
  it('the scissor rectangle and the "auto" bound are the followed camera\'s: the jitter removed, the eye where the app\'s camera is', () => {
    // A grid-sized box whose projected right edge sits just inside a pixel: a ½-px jitter moves it across.
    const sky = clouds(null, camera(), { medium: { density: { kind: 'box', boundsMin: [900, 800, -200], boundsMax: [1400, 1100, 200] } } });
    const plain = camera(), c = camera(), W = 64, H = 36;
    const still = sky._projectedBound(sky.params, W, H, plain);
    let moved = null;
    for (const dx of [-0.5, -0.25, 0.25, 0.5]) {
      c.setViewOffset(W, H, dx, 0.5, W, H);
      const jittered = sky._projectedBound(sky.params, W, H, c);
      const followed = followedCamera(c, 'remove', jitterScratch(), W, H);
      const f = sky._projectedBound(sky.params, W, H, followed);
      expect(followed.matrixWorld.equals(c.matrixWorld)).toBe(true);   // not recomposed from the copy's identity pose (getWorldPosition would)
      expect(f.rect).toEqual(still.rect);
      expect(f.fraction).toBe(still.fraction);
      if (String(jittered.rect) !== String(still.rect)) moved = jittered.rect;
    }
    expect(still.rect).not.toBe(null);
    expect(moved).not.toBe(null);     // the jittered camera's rectangle differs at some offset: the equality above is not vacuous
  });
  it('per frame, the node takes its bound from the camera it marches with (updateBefore, jittered app camera)', () => {
    // A stub renderer up to the bound: the spy records the camera and stops the frame there (no GPU).
    const W = 64, H = 36, app = camera();
    const renderer = { backend: { isWebGPUBackend: true }, getDrawingBufferSize: (v) => v.set(W, H) };
    const stop = new Error('stop after the bound');
    for (const [hostJitter, expectFollowed] of [['remove', true], ['follow', false]]) {
      const sky = clouds(null, app, { medium: { density: { kind: 'box', boundsMin: [900, 800, -200], boundsMax: [1400, 1100, 200] } }, temporal: { route: 'full', hostJitter } });
      let seen = null, offsetTerm = NaN, world = null;
      sky._projectedBound = (p, w, h, cam) => { seen = cam; offsetTerm = cam.projectionMatrix.elements[8]; world = cam.matrixWorld.clone(); throw stop; };
      app.setViewOffset(W, H, 0.37, -0.21, W, H);
      expect(() => sky.updateBefore({ renderer, frameId: 1 })).toThrow(stop);
      app.clearViewOffset();
      expect(seen).not.toBe(null);
      // "remove": the node's jitter-free copy (offset term 0, the app's pose); "follow": the app's camera as it is.
      expect(seen === app).toBe(!expectFollowed);
      expect(Math.abs(offsetTerm) > 1e-4).toBe(!expectFollowed);
      expect(world.equals(app.matrixWorld)).toBe(true);
      // what the march follows is what the bound saw
      expect(sky.state.uniforms.rayOffset.value.x).toBeCloseTo(offsetTerm, 12);
    }
  });
  it('a slab\'s bound takes its eye from the followed copy\'s world matrix', () => {
    // 50 km up with a 20 km march: no occupied altitude within reach, so the bound is empty. A slab's
    // bound surrounds the eye (the whole image) whenever it is not empty, so only the eye decides here:
    // read from the copy's identity pose (the origin) it would reach the layer and cover the image.
    const high = () => { const c = new PerspectiveCamera(60, 16 / 9, 1, 1e5); c.position.set(10, 50000, 20); c.lookAt(1000, 0, 0); c.updateMatrixWorld(); return c; };
    const sky = clouds(null, high(), { march: { maxDistance: 20000 } }), c = high(), W = 64, H = 36;
    c.setViewOffset(W, H, 0.5, 0.5, W, H);
    const f = followedCamera(c, 'remove', jitterScratch(), W, H);
    const b = sky._projectedBound(sky.params, W, H, f);
    expect(b).toEqual(sky._projectedBound(sky.params, W, H, high()));
    expect(b.fraction).toBe(0);
    expect(b.why).toMatch(/no occupied altitude/);
  });
});
