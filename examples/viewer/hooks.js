// What the viewer gates (validation/viewer-check.js) ask a running viewer: a frame presented and
// read back after the same output transform, the clouds' mean transmittance for a panel value, and a
// run of parameter toggles with renderer.info.memory before and after. Plain functions of the viewer.
import { RenderTarget, UnsignedByteType, RenderPipeline } from 'three/webgpu';

const nextFrame = () => new Promise((r) => requestAnimationFrame(r));

/** Unpad an rgba8 readback (256-byte rows) to w·h·4 bytes. */
function unpad(raw, w, h) {
  const row = Math.ceil((w * 4) / 256) * 256, out = new Uint8Array(w * h * 4);
  for (let y = 0; y < h; y++) out.set(raw.subarray(y * row, y * row + w * 4), y * w * 4);
  return out;
}
const toBase64 = (bytes) => { let s = ''; for (let i = 0; i < bytes.length; i += 0x8000) s += String.fromCharCode.apply(null, bytes.subarray(i, i + 0x8000)); return btoa(s); };

/** Mean transmittance and mean radiance (luminance) of the cloud target (rgba16float readback, raw half floats). */
async function cloudMeans(v) {
  const { renderer, sky } = v;
  await renderer.backend.device.queue.onSubmittedWorkDone();
  const tex = sky.outputTarget, w = tex.image.width, h = tex.image.height;   // the full-resolution clouds the composite reads (a resize may be pending)
  const raw = await renderer.readRenderTargetPixelsAsync({ textures: [tex] }, 0, 0, w, h);
  const row = (Math.ceil((w * 8) / 256) * 256) / 2;
  const half = (x) => { const e = (x >> 10) & 31, f = x & 1023; return e === 0 ? 2 ** -14 * (f / 1024) : 2 ** (e - 15) * (1 + f / 1024); };
  let T = 0, L = 0, Lc = 0, nc = 0;
  for (let y = 0; y < h; y++) for (let x = 0; x < w; x++) {
    const k = y * row + 4 * x, l = (half(raw[k]) + half(raw[k + 1]) + half(raw[k + 2])) / 3;
    T += half(raw[k + 3]); L += l;
    if (Math.abs(x + 0.5 - w / 2) < w * 0.1 && Math.abs(y + 0.5 - h / 2) < h * 0.1) { Lc += l; nc++; }   // the central 20 % × 20 %
  }
  return { meanT: T / (w * h), meanL: L / (w * h), centreL: nc ? Lc / nc : 0 };
}

export function viewerTestHooks(v) {
  return {
    /** Wait until `n` more frames have been presented. */
    async waitFrames(n) { const target = v.frames + n; while (v.frames < target) await nextFrame(); },

    /**
     * Stop the loop and, in one animation frame, present a frame to the canvas and render the same
     * frame (same node frame id: the pass and the clouds do not run again) into an rgba8 target
     * through the same pipeline — so after the same output transform — and once more through a
     * pipeline without the output transform (the wrong variant). The canvas keeps showing the
     * presented frame until resume().
     */
    async capture() {
      v.renderer.setAnimationLoop(null);
      await nextFrame();
      const { renderer, pipeline, sky } = v, w = sky.info.width || 1, h = sky.info.height || 1;
      const rt = new RenderTarget(w, h, { type: UnsignedByteType, depthBuffer: false });
      const linear = new RenderPipeline(renderer);
      linear.outputColorTransform = false;
      linear.outputNode = pipeline.outputNode;
      await new Promise((done) => requestAnimationFrame(() => {
        pipeline.render();                                  // presented
        renderer.setRenderTarget(rt); pipeline.render();    // the same frame after the output transform
        renderer.setRenderTarget(null);
        done();
      }));
      const shown = unpad(await renderer.readRenderTargetPixelsAsync(rt, 0, 0, w, h), w, h);
      await new Promise((done) => requestAnimationFrame(() => { renderer.setRenderTarget(rt); linear.render(); renderer.setRenderTarget(null); done(); }));
      const raw = unpad(await renderer.readRenderTargetPixelsAsync(rt, 0, 0, w, h), w, h);
      rt.dispose(); linear.dispose();
      return { width: w, height: h, css: [v.renderer.domElement.clientWidth, v.renderer.domElement.clientHeight], srgb: toBase64(shown), linear: toBase64(raw) };
    },
    resume() { v.renderer.setAnimationLoop(v.loop); },

    /** Mean cloud transmittance and radiance of the current cloud target. */
    means: () => cloudMeans(v),

    /** Fix the render scale (the tests shrink frames before long runs). */
    setScale(scale) { v.scale = scale; v.fixedScale = scale; v.renderer.setPixelRatio(scale); },

    /** From the lesson's view, set the lesson's probe parameter, let the frames settle, return mean cloud transmittance and fetches / px. */
    async probe(value) {
      v.controls.reset();   // measured from the lesson's own view (a drag may have turned the camera)
      v.options.probe.apply(v, value);
      await v.waitFrames(3);
      const means = await cloudMeans(v);
      v.stats.fetchesPerPixel = null;
      while (v.stats.fetchesPerPixel === null) await nextFrame();
      return { value, ...means, fetchesPerPixel: v.stats.fetchesPerPixel, builds: v.sky.info.builds };
    },

    /**
     * Toggle each of the panel's controllers `rounds` times (booleans flip, numbers swing between
     * their ends, options cycle), one per frame, then restore them; renderer.info.memory before and
     * after. Two rounds take every control there and back, so a resource a rebuild or a uniform
     * leaks shows as a changed count; more frames would only repeat the same toggles (a rebuild
     * costs seconds on a CPU rasteriser).
     */
    async cycle(rounds = 2) {
      const controllers = v.gui.controllersRecursive().filter((c) => c._name !== 'pause' && c._name !== 'tier');
      const start = controllers.map((c) => c.getValue());
      await v.waitFrames(2);
      const before = { ...v.renderer.info.memory }, buildsBefore = v.sky.info.builds;
      let frames = 0;
      for (let k = 0; k < rounds; k++) for (const c of controllers) {
        const x = c.getValue();
        if (typeof x === 'boolean') c.setValue(!x);
        else if (typeof x === 'number') c.setValue(k % 2 ? c._min ?? x * 0.5 : c._max ?? x * 1.5);
        else if (c._values) c.setValue(c._values[(c._values.indexOf(x) + 1) % c._values.length]);
        await v.waitFrames(1);
        frames++;
      }
      controllers.forEach((c, i) => c.setValue(start[i]));
      await v.waitFrames(3);
      return { before, after: { ...v.renderer.info.memory }, frames, rebuilds: v.sky.info.builds - buildsBefore, controllers: controllers.map((c) => c._name) };
    },
  };
}
