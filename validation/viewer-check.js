// Browser checks of the live viewers on the built site (lesson pages, the quickstart, the lab), at a
// phone-width viewport: ≥ 30 presented frames over the visit with no console error; the screenshot of the canvas
// agrees with a RenderTarget readback of the same frame after the same output transform (and the
// readback without the output transform — the wrong variant — does not); a drag orbits the camera
// and changes the image; the lesson's panel parameter changes the image the way the lesson says;
// the lesson's own checks of its viewer pass (`checks` in its options);
// toggling every panel control there and back leaves renderer.info.memory where it started. The
// screenshots are the site's thumbnails. A lesson page's live example (its self-checks) is settled
// here once and handed to the site check, which would otherwise run it again.
import { PNG } from 'pngjs';
import { gate } from './gates/common.js';
import { settleLessonExample } from './site-check.js';

const FRAMES = 30, SETTLE_MIN = 2;
// Frames at an eighth of the page's resolution (1/64 of its pixels, the floor of the viewer's own dynamic resolution:
// SwiftShader is slow and a frame's cost is its pixels; the probes, drag and toggles read means and counts, which need
// no detail), the screenshot at the site's thumbnail size (171×96 CSS px).
const SCALE = 0.125, THUMB = [171, 96];
const MEMORY_KEYS = ['textures', 'texturesSize', 'renderTargets', 'geometries', 'uniformBuffers', 'storageAttributes'];

/** Mean and 99th percentile of |Δ| (8-bit levels, rgb) between a screenshot and an rgba readback of the same size. */
export function imageDifference(png, rgba) {
  const n = png.width * png.height, d = [];
  for (let i = 0; i < n; i++) for (let c = 0; c < 3; c++) d.push(Math.abs(png.data[4 * i + c] - rgba[4 * i + c]));
  d.sort((a, b) => a - b);
  return { mean: d.reduce((a, b) => a + b, 0) / d.length, p99: d[Math.floor(0.99 * (d.length - 1))] };
}

/** What the lesson says its probe does, as a test on the low and high readings. */
const EXPECT = {
  'transmittance-down': (lo, hi) => ({ ok: hi.meanT < lo.meanT - 0.01, what: `mean T ${lo.meanT.toFixed(3)} → ${hi.meanT.toFixed(3)} (must fall by > 0.01)`, value: lo.meanT - hi.meanT, threshold: 0.01 }),
  'centre-radiance-up': (lo, hi) => ({ ok: hi.centreL > lo.centreL * 1.5, what: `mean L of the central 20 % (toward the sun) ${lo.centreL.toExponential(3)} → ${hi.centreL.toExponential(3)} (must rise by > 50 %)`, value: hi.centreL / lo.centreL, threshold: 1.5 }),
  'radiance-up': (lo, hi) => ({ ok: hi.meanL > lo.meanL * 1.2, what: `mean L ${lo.meanL.toExponential(3)} → ${hi.meanL.toExponential(3)} (must rise by > 20 %)`, value: hi.meanL / lo.meanL, threshold: 1.2 }),
  'fetches-down': (lo, hi) => ({ ok: hi.fetchesPerPixel < 0.9 * lo.fetchesPerPixel, what: `fetches / px ${lo.fetchesPerPixel.toFixed(1)} → ${hi.fetchesPerPixel.toFixed(1)} (must fall below 90 %)`, value: hi.fetchesPerPixel / lo.fetchesPerPixel, threshold: 0.9 }),
  'fetches-down-same-picture': (lo, hi) => ({ ok: hi.fetchesPerPixel < 0.9 * lo.fetchesPerPixel && Math.abs(hi.meanT - lo.meanT) < 1e-3,
    what: `fetches / px ${lo.fetchesPerPixel.toFixed(1)} → ${hi.fetchesPerPixel.toFixed(1)} (< 90 %), mean T ${lo.meanT.toFixed(4)} → ${hi.meanT.toFixed(4)} (|Δ| < 1e-3)`, value: hi.fetchesPerPixel / lo.fetchesPerPixel, threshold: 0.9 }),
};

/**
 * @param {{ browser, baseUrl: string, pages: Array<{ path: string, id: string, handle: string, lesson?: boolean }>, log: Function, onThumb?: (id: string, png: Buffer) => void }} o
 *   lesson: the page has a live example to settle (returned in `examples`, by path, for the site check)
 *   handle: the page's global that resolves to the viewer (`__lessonViewer` on lessons, `__viewer` on the lab)
 */
export async function checkViewers({ browser, baseUrl, pages, log, onThumb }) {
  const gates = [], rows = [], examples = {};
  const context = await browser.newContext({ viewport: { width: 360, height: 740 } });
  for (const p of pages) {
    log(`  viewer ${p.path}`);
    const page = await context.newPage();
    const errors = [];
    page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text().slice(0, 300)); });
    page.on('pageerror', (e) => errors.push('pageerror: ' + e.message.slice(0, 300)));
    const id = p.id, t0 = Date.now(), lap = (what) => log(`    ${what}: ${((Date.now() - t0) / 1000).toFixed(1)} s`);
    try {
      // The screenshot comparison runs at scale 1, where the canvas's drawing buffer and its CSS box are the same pixels.
      await page.goto(`${baseUrl}/${p.path}?scale=${SCALE}`, { waitUntil: 'load' });
      if (p.quickstart) {
        // The quickstart is the README's lines and nothing else: give it the viewers' hooks from outside.
        await page.waitForFunction(() => window.quickstart, null, { timeout: 120000 });
        await page.evaluate(async () => {
          const { viewerTestHooks } = await import(new URL('../viewer/hooks.js', location.href).href);
          const q = window.quickstart;
          const v = { renderer: q.renderer, pipeline: q.pipeline, sky: q.sky, camera: q.camera, loop: q.renderer.getAnimationLoop(), options: {}, get frames() { return q.sky.info.dispatches; } };
          window.__qsViewer = Object.assign(v, viewerTestHooks(v));
        });
      }
      await page.waitForFunction((h) => window[h] !== undefined, p.handle, { timeout: 120000 });
      // Let the lesson's self-checks settle first: they hold the viewer while they run.
      await page.evaluate(async ([h, s]) => { const v = await window[h]; v.setScale?.(s); }, [p.handle, SCALE]);
      if (p.lesson) examples[p.path] = await settleLessonExample(page, 240000);
      // A few frames after the self-checks; the frame count is gated over the whole visit, at the end.
      await page.evaluate(async (h) => { const v = await window[h]; await v.waitFrames(2); }, p.handle);
      lap('self-checks + 2 frames');

      // Screenshot vs readback of the same frame.
      // At scale 1 the drawing buffer is the CSS box; the canvas at the thumbnail's size and aspect (the camera
      // follows; the quickstart's canvas is the whole window), pinned to whole pixels at the page's corner.
      const cap = await page.evaluate(([h, [tw, th], SETTLE_MIN]) => Promise.resolve(window[h]).then(async (v) => {
        const c = v.renderer.domElement; c.dataset.style = c.getAttribute('style') ?? '';
        v.setScale(1); v.renderer.setSize(tw, th); v.camera.aspect = tw / th; v.camera.updateProjectionMatrix();
        // The resize restarts the history: one cycle of the route's sub-pixel lattice (scale² frames: 16 at ¼,
        // 4 at ½, none without history) settles the thumbnail; at least 2 frames either way.
        const s = v.sky.history?.scale ?? 1;
        await v.waitFrames(Math.max(SETTLE_MIN, s * s));
        Object.assign(c.style, { position: 'fixed', left: '0px', top: '0px', zIndex: 99 });
        return v.capture();
      }), [p.handle, THUMB, SETTLE_MIN]);
      const shot = await page.screenshot({ clip: { x: 0, y: 0, width: cap.css[0], height: cap.css[1] } });
      // The canvas's own style, and the viewer's own size and aspect again (its resize handler).
      await page.evaluate(() => { const c = document.querySelector('canvas'); c.setAttribute('style', c.dataset.style); dispatchEvent(new Event('resize')); });
      onThumb?.(id, shot);
      const png = PNG.sync.read(shot), b = (s) => Uint8Array.from(Buffer.from(s, 'base64'));
      const sameSize = png.width === cap.width && png.height === cap.height;
      const good = sameSize ? imageDifference(png, b(cap.srgb)) : { mean: Infinity, p99: Infinity }, wrong = sameSize ? imageDifference(png, b(cap.linear)) : { mean: 0, p99: 0 };
      gates.push(gate(`${id}-screenshot-matches-readback`, `mean |Δ| (8-bit) screenshot vs readback after the output transform (${png.width}×${png.height}; 99th percentile ${good.p99})`, good.mean, 1, sameSize && good.mean <= 1 && good.p99 <= 3));
      gates.push(gate(`${id}-screenshot-vs-linear-is-caught`, 'the same against the readback without the output transform (must exceed 5)', wrong.mean, 5, wrong.mean > 5));
      let spread = 0;
      { let m = 0, q = 0; const n = png.width * png.height; for (let i = 0; i < n; i++) { const l = (png.data[4 * i] + png.data[4 * i + 1] + png.data[4 * i + 2]) / 3; m += l / n; q += (l * l) / n; } spread = Math.sqrt(Math.max(0, q - m * m)); }
      gates.push(gate(`${id}-screenshot-not-blank`, 'standard deviation of the screenshot\'s luminance (0–255)', spread, 5, spread > 5));
      await page.evaluate(([h, s]) => Promise.resolve(window[h]).then((v) => { v.resume(); v.setScale(s); }), [p.handle, SCALE]);

      lap('capture');
      // A drag orbits the camera and changes the image.
      const before = await page.evaluate((h) => Promise.resolve(window[h]).then(async (v) => ({ m: v.camera.matrixWorld.toArray(), ...(await v.means()) })), p.handle);
      await page.locator('canvas').first().scrollIntoViewIfNeeded();
      const box = await page.locator('canvas').first().boundingBox();
      await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
      await page.mouse.down(); await page.mouse.move(box.x + box.width / 2 + 90, box.y + box.height / 2 + 15, { steps: 6 }); await page.mouse.up();
      const after = await page.evaluate((h) => Promise.resolve(window[h]).then(async (v) => { await v.waitFrames(3); return { m: v.camera.matrixWorld.toArray(), ...(await v.means()) }; }), p.handle);
      const moved = Math.max(...before.m.map((x, i) => Math.abs(x - after.m[i]))), changed = Math.abs(after.meanL - before.meanL) + Math.abs(after.meanT - before.meanT);
      gates.push(gate(`${id}-drag-orbits`, 'largest change of a camera matrix element after a 90 px drag', moved, 1e-3, moved > 1e-3));
      gates.push(gate(`${id}-drag-changes-image`, '|Δ mean L| + |Δ mean T| of the clouds after the drag', changed, 1e-5, changed > 1e-5));

      lap('drag');
      // The lesson's panel parameter does what the lesson says.
      const probe = await page.evaluate((h) => Promise.resolve(window[h]).then((v) => v.options.probe ? { label: v.options.probe.label, expect: v.options.probe.expect, low: v.options.probe.low, high: v.options.probe.high } : null), p.handle);
      if (probe) {
        const lo = await page.evaluate(([h, x]) => Promise.resolve(window[h]).then((v) => v.probe(x)), [p.handle, probe.low]);
        const hi = await page.evaluate(([h, x]) => Promise.resolve(window[h]).then((v) => v.probe(x)), [p.handle, probe.high]);
        const r = EXPECT[probe.expect](lo, hi);
        gates.push(gate(`${id}-panel-${probe.expect}`, `${probe.label}: ${probe.low} → ${probe.high}: ${r.what}`, r.value, r.threshold, r.ok));
        rows.push([id, probe.label, probe.expect, r.what]);
      }

      // The lesson's own checks of its running viewer (e.g. lesson 10: the auto route follows a dolly).
      const own = await page.evaluate((h) => Promise.resolve(window[h]).then((v) => (v.options.checks ? v.options.checks(v) : [])), p.handle);
      for (const c of own) gates.push(gate(`${id}-${c.id}`, c.metric, c.value, c.threshold, c.pass, c.note));

      lap('probe');
      // Every panel control toggled there and back leaves the GPU memory where it started.
      if (!p.quickstart) {
      const cyc = await page.evaluate((h) => Promise.resolve(window[h]).then((v) => v.cycle(2)), p.handle);
      const diff = MEMORY_KEYS.filter((k) => cyc.before[k] !== cyc.after[k]).map((k) => `${k} ${cyc.before[k]} → ${cyc.after[k]}`);
      gates.push(gate(`${id}-toggles-memory`, `renderer.info.memory fields changed after toggling each of ${cyc.controllers.length} controls twice (${cyc.frames} frames, ${cyc.rebuilds} rebuilds)`, diff.length, 0, diff.length === 0, diff.join('; ') || undefined));
      }
      // Every frame of the visit (the settle, the captures, the drag, the probe, the toggles) presented with no error.
      const frames = await page.evaluate((h) => Promise.resolve(window[h]).then((v) => v.frames), p.handle);
      gates.push(gate(`${id}-presents-frames`, 'frames presented to the WebGPU canvas during the visit', frames, FRAMES, frames >= FRAMES));
    } catch (e) {
      errors.push(`check failed: ${String(e.message ?? e).split('\n')[0]}`);
    }
    gates.push(gate(`${id}-no-console-errors`, 'console errors and page errors', errors.length, 0, errors.length === 0, errors.slice(0, 3).join(' | ') || undefined));
    log(`    ${((Date.now() - t0) / 1000).toFixed(0)} s`);
    await page.close();
  }
  await context.close();
  return { gates, examples, tables: rows.length ? [{ title: 'What each lesson\'s panel parameter does, measured in its viewer (phone-width viewport, render scale ⅛)', columns: ['viewer', 'parameter', 'the lesson says', 'measured'], rows }] : [] };
}
