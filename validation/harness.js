// Node side of the browser harness: a static server on a free 127.0.0.1 port, one headless Debian
// Chromium with software WebGPU (SwiftShader), and the lab page that renders fixtures.
import { createServer } from 'node:http';
import { readFile, stat } from 'node:fs/promises';
import { existsSync } from 'node:fs';
import { extname, join, normalize, resolve, dirname } from 'node:path';
import { fileURLToPath } from 'node:url';

export const REPO_ROOT = resolve(dirname(fileURLToPath(import.meta.url)), '..');

export const CHROMIUM_FLAGS = ['--enable-unsafe-webgpu', '--use-webgpu-adapter=swiftshader', '--no-sandbox',
  '--disable-quic', '--no-first-run', '--disable-background-networking', '--disable-component-update', '--disable-sync',
  // Without these, presenting to a WebGPU canvas destroys the device under SwiftShader; with them
  // page.screenshot() captures the presented canvas and compute results are unchanged
  // (../shared/r185-probes/README.md). Every page — gates, viewers, the site — runs with them.
  '--use-angle=swiftshader', '--enable-features=Vulkan', '--use-vulkan=swiftshader'];

export class ChromiumMissingError extends Error {}

/** Path of the Chromium binary: $CHROMIUM_PATH, else Debian's /usr/bin/chromium; one clear line if absent. */
export function findChromium() {
  const path = process.env.CHROMIUM_PATH || '/usr/bin/chromium';
  if (!existsSync(path)) {
    throw new ChromiumMissingError(`Chromium not found at ${path}: install it with \`apt-get install -y chromium\` (Debian) or set CHROMIUM_PATH to a Chromium binary.`);
  }
  return path;
}

const TYPES = { '.html': 'text/html', '.js': 'text/javascript', '.mjs': 'text/javascript', '.json': 'application/json',
  '.css': 'text/css', '.png': 'image/png', '.svg': 'image/svg+xml', '.woff2': 'font/woff2', '.woff': 'font/woff',
  '.ttf': 'font/ttf', '.f32': 'application/octet-stream', '.exr': 'image/x-exr' };

/** Serve `root` read-only on 127.0.0.1 (free port). */
export async function startStaticServer(root = REPO_ROOT) {
  const server = createServer(async (req, res) => {
    try {
      const url = new URL(req.url, 'http://127.0.0.1');
      let p = normalize(join(root, decodeURIComponent(url.pathname)));
      if (p !== root && !p.startsWith(root.endsWith('/') ? root : root + '/')) { res.writeHead(403).end(); return; }
      if ((await stat(p)).isDirectory()) p = join(p, 'index.html');
      const body = await readFile(p);
      res.writeHead(200, { 'content-type': TYPES[extname(p)] || 'application/octet-stream', 'cache-control': 'no-store' }).end(body);
    } catch { res.writeHead(404).end('not found'); }
  });
  await new Promise((ok) => server.listen(0, '127.0.0.1', ok));
  const { port } = server.address();
  return { server, port, baseUrl: `http://127.0.0.1:${port}`, close: () => new Promise((ok) => server.close(ok)) };
}

export async function launchChromium() {
  const { chromium } = await import('playwright-core');
  return chromium.launch({ executablePath: findChromium(), headless: true, args: CHROMIUM_FLAGS });
}

/**
 * One browser + server + lab page, reused across gates.
 * @returns {Promise<{ browser, serverInfo, page, render: Function, adapter: Function, close: Function }>}
 */
export async function openLab({ browser = null } = {}) {
  const ownBrowser = !browser;
  browser = browser || await launchChromium();
  const serverInfo = await startStaticServer(REPO_ROOT);
  const page = await browser.newPage();
  const consoleErrors = [];
  page.on('console', (m) => { if (m.type() === 'error') consoleErrors.push(m.text().slice(0, 400)); });
  page.on('pageerror', (e) => consoleErrors.push('pageerror: ' + e.message.slice(0, 400)));
  await page.goto(`${serverInfo.baseUrl}/validation/gpu/lab.html`);
  await page.waitForFunction(() => window.cloudLab, null, { timeout: 30000 });
  const adapter = await page.evaluate(() => window.cloudLab.adapter());
  /**
   * Render a normalized config on the GPU.
   * @param {object} config normalized
   * @param {Float32Array|null} grid
   */
  async function render(config, grid = null, opts = {}) {
    const b64 = grid ? Buffer.from(grid.buffer, grid.byteOffset, grid.byteLength).toString('base64') : null;
    consoleErrors.length = 0;
    const r = await page.evaluate(([c, g, o]) => window.cloudLab.render(c, g, o), [config, b64, opts]);
    if (!r.radiance) throw new Error(`GPU render failed: ${[...r.errors, ...consoleErrors].join(' | ') || 'no readback'}`);
    const f32 = (s) => { const b = Buffer.from(s, 'base64'); return new Float32Array(b.buffer, b.byteOffset, b.byteLength / 4); };
    return { ...r, radiance: f32(r.radiance), counters: f32(r.counters), probes: f32(r.probes),
      occupiedSkipped: f32(r.occupiedSkipped), skipped: f32(r.skipped), macrocells: r.macrocells ? f32(r.macrocells) : null, shadowCascades: r.shadowCascades ? r.shadowCascades.map(f32) : null, preview: f32(r.preview),
      shape: r.shape ? f32(r.shape) : null, detail: r.detail ? f32(r.detail) : null, frames: r.frames ? r.frames.map(f32) : null,
      errors: [...r.errors, ...consoleErrors.filter((e) => !/GPUAdapter|powerPreference/.test(e))] };
  }
  /** Paired GPU timestamps of several configs' march kernels, dispatched round-robin. */
  async function timePaired(configs, grid = null, frames = 7, what = null) {
    const b64 = grid ? Buffer.from(grid.buffer, grid.byteOffset, grid.byteLength).toString('base64') : null;
    const r = await page.evaluate(([c, g, f, w]) => window.cloudLab.timePaired(c, g, f, w), [configs, b64, frames, what]);
    if (r.errors.length) throw new Error('GPU timing failed: ' + r.errors.join(' | '));
    return r.samplesMs;
  }
  /** Run a browser scenario (validation/gpu/scenarios.js); Float32Arrays come back decoded. */
  async function scenario(name, args) {
    const data = args.data ? Buffer.from(args.data.buffer, args.data.byteOffset, args.data.byteLength).toString('base64') : null;
    consoleErrors.length = 0;
    const r = await page.evaluate(([n, a]) => window.cloudLab.scenario(n, a), [name, { ...args, data }]);
    const decode = (v) => (v && typeof v === 'object' && typeof v.f32 === 'string' ? (() => { const b = Buffer.from(v.f32, 'base64'); return new Float32Array(b.buffer, b.byteOffset, b.byteLength / 4); })()
      : Array.isArray(v) ? v.map(decode) : v && typeof v === 'object' ? Object.fromEntries(Object.entries(v).map(([k, x]) => [k, decode(x)])) : v);
    const errors = [...r.errors, ...consoleErrors.filter((e) => !/GPUAdapter|powerPreference/.test(e))];
    if (r.result === null) throw new Error(`scenario ${name} failed: ${errors.join(' | ') || 'no result'}`);
    return { ...decode(r.result), errors };
  }
  return {
    browser, serverInfo, page, adapter, render, timePaired, scenario,
    async close() { await page.close(); await serverInfo.close(); if (ownBrowser) await browser.close(); },
  };
}
