// The README's quickstart, as a page (examples/quickstart/): an ordinary three.js scene with its own
// RenderPipeline, the library imported through an import map as 'webgpu-volumetric-clouds', presenting
// to a WebGPU canvas. It must present ≥ 30 frames with no console error, show clouds (cloud
// transmittance read back from the node), and the screenshot of the canvas must not be blank.
import { PNG } from 'pngjs';
import { gate } from './common.js';

export const LESSON = 'quickstart';
const FRAMES = 30;

export async function runGates({ lab, log }) {
  const page = await lab.browser.newPage({ viewport: { width: 320, height: 180 } });
  const errors = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text().slice(0, 300)); });
  page.on('pageerror', (e) => errors.push('pageerror: ' + e.message.slice(0, 300)));
  log(`  examples/quickstart/ (${FRAMES} presented frames)`);
  const t0 = Date.now();
  await page.goto(`${lab.serverInfo.baseUrl}/examples/quickstart/index.html`);
  let frames = 0, stats = null;
  try {
    await page.waitForFunction((n) => window.quickstart && window.quickstart.sky.info.dispatches >= n, FRAMES, { timeout: 180000 });
    stats = await page.evaluate(async () => {
      const { renderer, sky } = window.quickstart;
      await renderer.backend.device.queue.onSubmittedWorkDone();
      const w = sky.info.width, h = sky.info.height;
      const raw = await renderer.readRenderTargetPixelsAsync({ textures: [sky.outputTarget] }, 0, 0, w, h);   // the full-resolution clouds the composite reads
      const row = (Math.ceil((w * 4 * 2) / 256) * 256) / 2;   // half floats, 256-byte rows
      const half = (v) => { const e = (v >> 10) & 31, f = v & 1023, s = v & 0x8000 ? -1 : 1; return e === 31 ? (f ? NaN : s * Infinity) : e === 0 ? s * 2 ** -14 * (f / 1024) : s * 2 ** (e - 15) * (1 + f / 1024); };
      let cloudy = 0, nonFinite = 0;
      for (let y = 0; y < h; y++) for (let x = 0; x < w; x++) {
        const k = y * row + 4 * x, T = half(raw[k + 3]);
        for (let c = 0; c < 4; c++) if (!Number.isFinite(half(raw[k + c]))) nonFinite++;
        if (T < 0.9) cloudy++;
      }
      return { w, h, cloudy: cloudy / (w * h), nonFinite, dispatches: sky.info.dispatches, builds: sky.info.builds };
    });
    frames = stats.dispatches;
  } catch (e) { errors.push(`no ${FRAMES} frames: ${e.message.split('\n')[0]}`); }
  const shot = await page.screenshot();
  const png = PNG.sync.read(shot);
  await page.close();
  let mean = 0, sq = 0;
  const n = png.width * png.height;
  for (let i = 0; i < n; i++) { const l = (png.data[4 * i] + png.data[4 * i + 1] + png.data[4 * i + 2]) / 3; mean += l / n; sq += (l * l) / n; }
  const spread = Math.sqrt(Math.max(0, sq - mean * mean));
  log(`  ${frames} frames in ${Date.now() - t0} ms`);
  return { gates: [
    gate('quickstart-presents-frames', 'frames the page presented (clouds dispatches)', frames, FRAMES, frames >= FRAMES),
    gate('quickstart-no-console-errors', 'console errors and page errors', errors.length, 0, errors.length === 0, errors.join(' | ') || undefined),
    gate('quickstart-shows-clouds', 'share of pixels with cloud transmittance < 0.9 (read back from the node)', stats?.cloudy ?? 0, 0.02, (stats?.cloudy ?? 0) >= 0.02),
    gate('quickstart-finite', 'NaN/Inf values in the cloud target', stats?.nonFinite ?? -1, 0, stats?.nonFinite === 0),
    gate('quickstart-one-build', 'kernel builds over the run', stats?.builds ?? -1, 1, stats?.builds === 1),
    gate('quickstart-screenshot-not-blank', 'standard deviation of screenshot luminance (0–255)', spread, 5, spread > 5),
  ], tables: [], images: [{ name: 'quickstart.png', pngBytes: shot, caption: `examples/quickstart/ after ${frames} presented frames (320×180 screenshot of the WebGPU canvas)` }], bundles: [] };
}
