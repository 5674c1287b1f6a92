// Browser check of the built docs site. The caller launches the browser and
// serves site/dist; this module only opens pages.
//
//   import { checkSite } from './validation/site-check.js';
//   const report = await checkSite({ browser, baseUrl: 'http://127.0.0.1:5173/', pages, timeoutMs: 60000 });
//
// `pages` is a list of dist-relative HTML paths (what buildSite() returns), or
// objects with a `path` field; when omitted, <baseUrl>/site-manifest.json is read.
//
// Per page it collects console errors, page errors, failed requests and HTTP
// errors; checks KaTeX rendered (`.katex` present on pages whose markdown has
// math — the builder marks them with <body data-has-math="true"> — and no
// `.katex-error`); and on lesson pages (<body data-kind="lesson">) awaits
// window.__lessonExample and requires no error, at least one gate and every
// gate pass === true.

function joinUrl(baseUrl, rel) {
	const base = baseUrl.endsWith('/') ? baseUrl : `${baseUrl}/`;
	return new URL(String(rel).replace(/^\/+/, ''), base).href;
}

async function loadManifestPages(browser, baseUrl, timeoutMs) {
	const context = await browser.newContext();
	try {
		const res = await context.request.get(joinUrl(baseUrl, 'site-manifest.json'), { timeout: timeoutMs });
		if (!res.ok()) throw new Error(`site-manifest.json: HTTP ${res.status()}`);
		const manifest = await res.json();
		return (manifest.pages || []).map((p) => p.path);
	} finally {
		await context.close();
	}
}

/**
 * Await a lesson page's live example (`window.__lessonExample`: its self-checks) for at most `ms`;
 * the result with every number made serialisable, `failedGates` and `ok` (no error, ≥ 1 gate, all pass).
 * @param {import('playwright-core').Page} page
 * @param {number} ms
 */
export async function settleLessonExample(page, ms) {
	const started = Date.now(), remaining = () => Math.max(1000, ms - (Date.now() - started));
	let example;
	try {
		await page.waitForFunction(() => window.__lessonExample !== undefined, null, { timeout: remaining() });
		example = await page.evaluate(async (ms) => {
			const timeout = Symbol('timeout');
			const r = await Promise.race([
				Promise.resolve(window.__lessonExample).catch((e) => ({ gates: [], error: String((e && e.message) || e) })),
				new Promise((resolve) => setTimeout(() => resolve(timeout), ms)),
			]);
			if (r === timeout) return { gates: [], error: `live example did not settle within ${ms} ms`, timedOut: true };
			const out = { gates: Array.isArray(r && r.gates) ? r.gates : [], error: r && r.error ? String(r.error) : undefined };
			try {
				return JSON.parse(JSON.stringify(out, (k, v) => {
					if (typeof v === 'number' && !Number.isFinite(v)) return String(v);
					if (typeof v === 'bigint') return String(v);
					return v;
				}));
			} catch (e) {
				return { gates: [], error: `example result not serialisable: ${e.message}` };
			}
		}, remaining());
	} catch (e) {
		example = { gates: [], error: `window.__lessonExample was never set: ${e.message.split('\n')[0]}`, timedOut: true };
	}
	const failedGates = example.gates.filter((g) => !g || g.pass !== true).map((g) => (g && g.id) ?? '?');
	example.failedGates = failedGates;
	example.ok = !example.error && example.gates.length > 0 && failedGates.length === 0;
	return example;
}

async function checkPage(context, baseUrl, pagePath, timeoutMs, expectedListings, examples) {
	const url = joinUrl(baseUrl, pagePath);
	const consoleErrors = [];
	const problems = [];
	const page = await context.newPage();
	page.on('console', (msg) => {
		if (msg.type() === 'error') {
			const loc = msg.location();
			consoleErrors.push(`console.error: ${msg.text()}${loc && loc.url ? ` (${loc.url}${loc.lineNumber ? `:${loc.lineNumber}` : ''})` : ''}`);
		}
	});
	page.on('pageerror', (err) => consoleErrors.push(`pageerror: ${err && err.stack || err}`));
	page.on('requestfailed', (req) => {
		const failure = req.failure();
		consoleErrors.push(`requestfailed: ${req.url()} ${failure ? failure.errorText : ''}`.trim());
	});
	page.on('response', (res) => {
		if (res.status() >= 400) consoleErrors.push(`HTTP ${res.status()}: ${res.url()}`);
	});
	page.on('crash', () => consoleErrors.push('page crashed'));

	const result = { path: pagePath, url, consoleErrors, mathCount: 0, katexErrors: 0, expectsMath: false, kind: null, problems, ok: false };
	const started = Date.now();
	try {
		const response = await page.goto(url, { waitUntil: 'load', timeout: timeoutMs });
		if (!response) problems.push('no response');
		else if (!response.ok()) problems.push(`HTTP ${response.status()} for the page itself`);

		const info = await page.evaluate(() => ({
			kind: document.body ? document.body.dataset.kind || null : null,
			expectsMath: !!document.body && document.body.dataset.hasMath === 'true',
			mathCount: document.querySelectorAll('.katex').length,
			katexErrors: document.querySelectorAll('.katex-error').length,
			hasExampleDiv: !!document.getElementById('example'),
			styleLoaded: [...document.styleSheets].some((s) => s.href && /katex(\.min)?\.css$/.test(s.href)),
		}));
		Object.assign(result, { kind: info.kind, expectsMath: info.expectsMath, mathCount: info.mathCount, katexErrors: info.katexErrors });
		if (info.expectsMath && info.mathCount === 0) problems.push('page markdown has math but no .katex elements rendered');
		if (info.katexErrors > 0) problems.push(`${info.katexErrors} .katex-error element(s)`);
		if (info.mathCount > 0 && !info.styleLoaded) problems.push('KaTeX stylesheet not loaded');
		const dupIds = await page.evaluate(() => { const seen = new Set(), dup = new Set(); for (const e of document.querySelectorAll('[id]')) (seen.has(e.id) ? dup : seen).add(e.id); return [...dup]; });
		if (dupIds.length) problems.push(`duplicate element ids: ${dupIds.join(', ')}`);
		// Every image (the lesson thumbnails) decodes, lazy ones included.
		const images = await page.evaluate(async () => {
			const imgs = [...document.images];
			for (const i of imgs) i.loading = 'eager';
			const bad = await Promise.all(imgs.map((i) => i.decode().then(() => (i.naturalWidth > 0 ? null : i.src), () => i.src)));
			return { count: imgs.length, bad: bad.filter(Boolean) };
		});
		result.images = images.count;
		if (images.bad.length) problems.push(`images that do not decode: ${images.bad.join(', ')}`);
		// Every listing the build pulled from a #region is on the page, highlighted.
		const listings = await page.evaluate(() => [...document.querySelectorAll('figure.listing')].map((f) => !!f.querySelector('pre code.hljs span[class^="hljs-"]')));
		result.listings = listings.length;
		if (expectedListings !== undefined && listings.length !== expectedListings) problems.push(`${listings.length} code listings on the page, the build made ${expectedListings}`);
		if (listings.some((ok) => !ok)) problems.push('a code listing is not highlighted');

		const isLesson = info.kind === 'lesson' || (info.kind === null && info.hasExampleDiv);
		if (isLesson) {
			// The viewer check already settled this page's live example (same page, same gates): use its result.
			const example = examples?.[pagePath] ?? await settleLessonExample(page, Math.max(1000, timeoutMs - (Date.now() - started)));
			result.example = example;
			if (example.error) problems.push(`live example error: ${example.error}`);
			else if (example.gates.length === 0) problems.push('live example reported no gates');
			if (example.failedGates.length) problems.push(`live gates failed: ${example.failedGates.join(', ')}`);
		}
		// Let late async errors (e.g. from a render loop) surface.
		await page.waitForTimeout(100);
	} catch (e) {
		problems.push(`navigation/check failed: ${String(e && e.message || e).split('\n')[0]}`);
	} finally {
		await page.close().catch(() => {});
	}
	if (consoleErrors.length) problems.push(`${consoleErrors.length} console/page error(s)`);
	result.ok = problems.length === 0;
	return result;
}

/**
 * @param {object} o
 * @param {import('playwright-core').Browser} o.browser  already launched
 * @param {string} o.baseUrl   where site/dist is served, e.g. http://127.0.0.1:5173/
 * @param {(string|{path:string})[]} [o.pages]  dist-relative page paths (default: site-manifest.json)
 * @param {{ dist: string }[]} [o.listings]  the build's code listings (page dist path each): the count each page must show
 * @param {number} [o.timeoutMs=60000]  per page (navigation + live example)
 * @param {Record<string, object>} [o.examples]  live-example results already settled (by the viewer check), by page path: not awaited again
 * @returns {Promise<{ ok: boolean, pages: object[] }>}
 */
export async function checkSite({ browser, baseUrl, pages, listings, timeoutMs = 60000, examples } = {}) {
	if (!browser) throw new Error('checkSite: pass an already-launched playwright Browser');
	if (!baseUrl) throw new Error('checkSite: pass baseUrl');
	const list = (pages ?? await loadManifestPages(browser, baseUrl, timeoutMs))
		.map((p) => (typeof p === 'string' ? p : p && p.path))
		.filter(Boolean);
	const listingCount = (p) => (listings ? listings.filter((l) => l.dist === p).length : undefined);
	const context = await browser.newContext({ viewport: { width: 1100, height: 900 } });
	const results = [];
	try {
		for (const p of list) results.push(await checkPage(context, baseUrl, p, timeoutMs, listingCount(p), examples));
	} finally {
		await context.close().catch(() => {});
	}
	return { ok: results.length > 0 && results.every((r) => r.ok), pages: results };
}

export default checkSite;
