// Static docs-site builder: renders README / SKILL / ARCHITECTURE /
// references / lessons to site/dist with server-side KaTeX, copies the three.js
// WebGPU runtime and library code so each lesson page can run its live example.
//
//   node site/build.js [--root DIR] [--out DIR]
//   import { buildSite } from './site/build.js'; await buildSite({ root, outDir })
//
// Only relative URLs are emitted, so dist/ can be served from any sub-path.

import fs from 'node:fs';
import path from 'node:path';
import { createRequire } from 'node:module';
import { fileURLToPath, pathToFileURL } from 'node:url';
import MarkdownIt from 'markdown-it';
import katexPluginModule from '@vscode/markdown-it-katex';
import hljs from 'highlight.js/lib/core';
import hljsJavascript from 'highlight.js/lib/languages/javascript';
import {
	escapeHtml, relUrl, renderPage, formatValue, gatesTableHtml, dataTableHtml,
} from './template.js';

hljs.registerLanguage('javascript', hljsJavascript);
const posix = path.posix;
const katexPlugin = katexPluginModule.default ?? katexPluginModule;
const SITE_DIR = path.dirname(fileURLToPath(import.meta.url));
const DEFAULT_ROOT = path.resolve(SITE_DIR, '..');
const requireHere = createRequire(import.meta.url);

const LIBRARY_DIR = 'examples/webgpu-weather-volume-clouds';
const REFERENCE_DIR = 'validation/reference';
const EVIDENCE_DIR = 'validation/evidence';
const THREE_JSM_DIRS = ['exporters', 'tsl', 'capabilities', 'math', 'utils'];
const THREE_BUILD_FILES = ['three.webgpu.js', 'three.tsl.js', 'three.core.js'];
const LESSON_DIR_RE = /^(\d+)-[\w.-]+$/;
const EXAMPLE_PAGES = ['quickstart', 'lab'];
const EXAMPLE_TITLES = { quickstart: 'Quickstart: clouds in an ordinary three.js scene', lab: 'Cloud lab: every stage, every debug view' };
const SKIP_DIRS = new Set(['node_modules', '.git', 'dist']);

// ---------------------------------------------------------------- utilities

const toPosix = (p) => p.split(path.sep).join('/');

function isFile(p) {
	try { return fs.statSync(p).isFile(); } catch { return false; }
}
function isDir(p) {
	try { return fs.statSync(p).isDirectory(); } catch { return false; }
}
function readText(p) {
	return fs.readFileSync(p, 'utf8');
}
function listFiles(dir, filter = () => true, base = dir) {
	if (!isDir(dir)) return [];
	const out = [];
	for (const ent of fs.readdirSync(dir, { withFileTypes: true }).sort((a, b) => a.name.localeCompare(b.name))) {
		const abs = path.join(dir, ent.name);
		if (ent.isDirectory()) {
			if (SKIP_DIRS.has(ent.name) || ent.name.startsWith('.')) continue;
			out.push(...listFiles(abs, filter, base));
		} else if (ent.isFile()) {
			const rel = toPosix(path.relative(base, abs));
			if (filter(rel)) out.push(rel);
		}
	}
	return out;
}

function packageDir(name, root) {
	// Prefer the project's own node_modules (the root being built), then the
	// builder's resolution (so temp fixture roots work too).
	const candidates = [path.join(root, 'node_modules', name), path.join(DEFAULT_ROOT, 'node_modules', name)];
	for (const c of candidates) if (isFile(path.join(c, 'package.json'))) return c;
	try {
		const main = requireHere.resolve(name);
		let d = path.dirname(main);
		while (d !== path.dirname(d)) {
			if (isFile(path.join(d, 'package.json')) && path.basename(d) === name.split('/').pop()) return d;
			d = path.dirname(d);
		}
	} catch { /* fall through */ }
	throw new Error(`build-site: cannot find package "${name}" (run npm install)`);
}

// GitHub-style heading slug.
function slugify(text) {
	const s = String(text).trim().toLowerCase()
		.replace(/<[^>]*>/g, '')
		.replace(/[^\p{L}\p{N}\s_-]/gu, '')
		.replace(/\s/g, '-');
	return s || 'section';
}

function inlineText(token) {
	if (!token) return '';
	if (!token.children) return token.content || '';
	return token.children.map((c) => (c.type === 'text' || c.type === 'code_inline' || c.type.startsWith('math')) ? c.content : (c.children ? inlineText(c) : '')).join('');
}

// ------------------------------------------------------------- listings

/**
 * The lines between `// #region NAME` and the next `// #endregion` of a source file, dedented, with
 * any other region markers inside dropped. Throws when the file or the region is missing: a page
 * that names a listing the code no longer has must not build.
 */
export function extractRegion(root, file, name, from) {
	const abs = path.join(root, file);
	if (!isFile(abs)) throw new Error(`build-site: ${from}: listing "${file}#${name}": no such file`);
	const lines = readText(abs).split('\n');
	const start = lines.findIndex((l) => l.trim() === `// #region ${name}`);
	if (start < 0) throw new Error(`build-site: ${from}: listing "${file}#${name}": region "${name}" not found in ${file}`);
	const end = lines.findIndex((l, i) => i > start && l.trim() === '// #endregion');
	if (end < 0) throw new Error(`build-site: ${from}: listing "${file}#${name}": region "${name}" has no // #endregion`);
	const body = lines.slice(start + 1, end).filter((l) => !/^\s*\/\/ #(end)?region\b/.test(l));
	const indent = Math.min(...body.filter((l) => l.trim()).map((l) => l.match(/^\s*/)[0].length));
	return { code: body.map((l) => l.slice(Number.isFinite(indent) ? indent : 0)).join('\n').replace(/\s+$/, ''), line: start + 2 };
}

// ------------------------------------------------------------- markdown-it

function createMarkdown() {
	const md = new MarkdownIt({ html: true, linkify: false, typographer: false });
	md.use(katexPlugin, { throwOnError: false, strict: 'ignore' });
	md.core.ruler.push('site_headings', (state) => {
		const env = state.env;
		const tokens = state.tokens;
		env.hasMath = env.hasMath || tokens.some((t) => t.type.startsWith('math') ||
			(t.type === 'inline' && (t.children || []).some((c) => c.type.startsWith('math'))));
		// Lift a leading H1 out as the page title when requested.
		if (tokens.length >= 3 && tokens[0].type === 'heading_open' && tokens[0].tag === 'h1') {
			env.firstH1 = inlineText(tokens[1]).trim();
			if (env.stripTitle) tokens.splice(0, 3);
		}
		const used = env.slugs || (env.slugs = new Map());
		for (let i = 0; i < tokens.length; i++) {
			const t = tokens[i];
			if (t.type !== 'heading_open' || t.attrGet('id')) continue;
			const base = slugify(inlineText(tokens[i + 1]));
			const n = used.get(base) || 0;
			used.set(base, n + 1);
			t.attrSet('id', n ? `${base}-${n}` : base);
		}
	});
	return md;
}

// ------------------------------------------------------------------ builder

class SiteBuilder {
	constructor({ root, outDir, log }) {
		this.root = path.resolve(root);
		this.outDir = path.resolve(outDir);
		this.log = log;
		this.md = createMarkdown();
		const fence = this.md.renderer.rules.fence;
		this.md.renderer.rules.fence = (tokens, idx, options, env, self) => (tokens[idx].info.trim() === 'listing'
			? this.listingHtml(tokens[idx].content, env) : fence(tokens, idx, options, env, self));
		this.listings = [];
		this.warnings = [];
		this.pages = new Map();      // source rel (md) -> page record
		this.pageByDist = new Map(); // dist rel -> page record
		this.written = new Set();    // dist rel paths written
		this.queue = [];
		this.jsToScan = [];          // { srcAbs, distRel, vendor }
	}

	warn(msg) {
		this.warnings.push(msg);
		if (this.log) this.log(`build-site: warning: ${msg}`);
	}

	abs(rel) { return path.join(this.root, rel); }
	exists(rel) { return isFile(this.abs(rel)); }

	writeDist(distRel, content) {
		const target = path.join(this.outDir, distRel);
		fs.mkdirSync(path.dirname(target), { recursive: true });
		fs.writeFileSync(target, content);
		this.written.add(distRel);
	}

	copyToDist(srcAbs, distRel, { scan = true, vendor = false } = {}) {
		if (this.written.has(distRel)) return;
		const target = path.join(this.outDir, distRel);
		fs.mkdirSync(path.dirname(target), { recursive: true });
		fs.copyFileSync(srcAbs, target);
		this.written.add(distRel);
		if (scan && /\.m?js$/.test(distRel)) this.jsToScan.push({ srcAbs, distRel, vendor });
	}

	// --------------------------------------------------------- page registry

	addPage(srcRel, distRel, kind, extra = {}) {
		if (this.pages.has(srcRel)) return this.pages.get(srcRel);
		const page = { srcRel, distRel, kind, ...extra };
		this.pages.set(srcRel, page);
		this.pageByDist.set(distRel, page);
		this.queue.push(page);
		return page;
	}

	discover() {
		const root = this.root;
		this.addPage('README.md', 'index.html', 'home', { fallbackTitle: 'Volumetric clouds' });
		if (this.exists('SKILL.md')) this.addPage('SKILL.md', 'skill.html', 'guide', { fallbackTitle: 'Skill' });
		if (this.exists('ARCHITECTURE.md')) this.addPage('ARCHITECTURE.md', 'architecture.html', 'guide', { fallbackTitle: 'Architecture' });

		this.references = [];
		for (const rel of listFiles(path.join(root, 'references'), (r) => r.endsWith('.md'))) {
			const srcRel = `references/${rel}`;
			const page = this.addPage(srcRel, `references/${rel.replace(/\.md$/i, '.html')}`, 'reference',
				{ fallbackTitle: posix.basename(rel, '.md') });
			this.references.push(page);
		}

		this.lessons = [];
		const lessonsDir = path.join(root, 'lessons');
		if (isDir(lessonsDir)) {
			for (const name of fs.readdirSync(lessonsDir).sort()) {
				const m = LESSON_DIR_RE.exec(name);
				const dirAbs = path.join(lessonsDir, name);
				if (!m || !isDir(dirAbs)) continue;
				const hasReadme = isFile(path.join(dirAbs, 'README.md'));
				const hasExample = isFile(path.join(dirAbs, 'example.js'));
				const hasViewer = isFile(path.join(dirAbs, 'viewer.js'));
				if (!hasReadme && !hasExample) continue;
				let meta = {};
				const metaPath = path.join(dirAbs, 'lesson.json');
				if (isFile(metaPath)) {
					try { meta = JSON.parse(readText(metaPath)) || {}; } catch (e) { this.warn(`lessons/${name}/lesson.json: ${e.message}`); }
				}
				const srcRel = `lessons/${name}/README.md`;
				const page = this.addPage(srcRel, `lessons/${name}/index.html`, 'lesson', {
					lessonDir: name,
					hasReadme,
					hasExample,
					hasViewer,
					meta,
					order: Number.isFinite(Number(meta.order)) && meta.order !== null && meta.order !== '' ? Number(meta.order) : Number(m[1]),
					fallbackTitle: name.replace(/^\d+-/, '').replace(/-/g, ' '),
				});
				this.lessons.push(page);
			}
		}
		this.lessons.sort((a, b) => (a.order - b.order) || a.lessonDir.localeCompare(b.lessonDir));
		// HTML example pages (examples/<name>/index.html): served with the site's import map.
		this.examplePages = [];
		for (const name of EXAMPLE_PAGES) {
			const rel = `examples/${name}/index.html`;
			if (this.exists(rel)) this.examplePages.push({ srcRel: rel, distRel: rel, kind: 'example', name, title: EXAMPLE_TITLES[name] ?? name });
		}
		// Titles are needed for navigation before rendering.
		for (const page of this.pages.values()) page.title = this.peekTitle(page);
	}

	peekTitle(page) {
		if (page.meta && typeof page.meta.title === 'string' && page.meta.title.trim()) return page.meta.title.trim();
		if (this.exists(page.srcRel)) {
			const m = /^#\s+(.+?)\s*#*\s*$/m.exec(readText(this.abs(page.srcRel)));
			if (m) return m[1].replace(/[*_`]/g, '').trim();
		}
		return page.fallbackTitle || posix.basename(page.distRel, '.html');
	}

	// --------------------------------------------------------- link rewriting

	// Rewrite one URL from markdown at `srcRel`, rendered to page `distRel`.
	rewriteUrl(url, srcRel, distRel, attr) {
		const raw = url.trim();
		if (!raw || raw.startsWith('#') || /^[a-z][a-z0-9+.-]*:/i.test(raw) || raw.startsWith('//')) return url;
		const m = /^([^?#]*)(\?[^#]*)?(#.*)?$/.exec(raw);
		let p = m[1];
		const suffix = (m[2] || '') + (m[3] || '');
		if (!p) return url;
		try { p = decodeURI(p); } catch { /* keep as is */ }
		let target = p.startsWith('/') ? posix.normalize(p.slice(1)) : posix.normalize(posix.join(posix.dirname(srcRel), p));
		if (target.startsWith('..')) {
			this.warn(`${srcRel}: link "${url}" points outside the repository`);
			return url;
		}
		target = target.replace(/\/$/, '');
		let distTarget;
		if (target === '.' || target === '') target = 'README.md';
		if (isDir(this.abs(target))) {
			const readme = posix.join(target, 'README.md');
			const page = this.pages.get(readme) || (this.exists(readme) ? this.addPage(readme, posix.join(target, 'index.html'), 'page') : null);
			if (page) distTarget = page.distRel;
			else {
				this.warn(`${srcRel}: link "${url}" points to a directory without README.md`);
				return url;
			}
		} else if (/\.md$/i.test(target)) {
			let page = this.pages.get(target);
			if (!page && this.exists(target)) {
				const d = /(^|\/)README\.md$/i.test(target) ? target.replace(/README\.md$/i, 'index.html') : target.replace(/\.md$/i, '.html');
				page = this.pageByDist.has(d) ? null : this.addPage(target, d, 'page');
				if (page) page.title = this.peekTitle(page);
			}
			if (!page) {
				this.warn(`${srcRel}: broken link "${url}" (no such markdown file)`);
				return url;
			}
			distTarget = page.distRel;
		} else if (this.exists(target)) {
			if (!this.written.has(target) && !this.pageByDist.has(target)) this.copyToDist(this.abs(target), target);
			distTarget = target;
		} else if (this.written.has(target)) {
			distTarget = target;
		} else {
			this.warn(`${srcRel}: broken ${attr} "${url}" (no such file)`);
			return url;
		}
		return encodeURI(relUrl(distRel, distTarget)) + suffix;
	}

	rewriteHtmlUrls(html, srcRel, distRel) {
		const decode = (s) => s.replace(/&amp;/g, '&').replace(/&quot;/g, '"').replace(/&#39;/g, "'");
		return html.replace(/(\s(href|src))=("([^"]*)"|'([^']*)')/g, (all, pre, attr, _q, dq, sq) => {
			const val = decode(dq ?? sq ?? '');
			const next = this.rewriteUrl(val, srcRel, distRel, attr);
			return `${pre}="${escapeHtml(next)}"`;
		});
	}

	renderMarkdown(srcRel, distRel, { stripTitle = false } = {}) {
		if (!this.exists(srcRel)) return { html: '', hasMath: false, mathCount: 0, firstH1: null };
		const env = { stripTitle, srcRel, distRel };
		let html = this.md.render(readText(this.abs(srcRel)), env);
		html = this.rewriteHtmlUrls(html, srcRel, distRel);
		const mathCount = (html.match(/class="katex"/g) || []).length;
		if (/class="katex-error"/.test(html)) this.warn(`${srcRel}: KaTeX could not render some math (katex-error)`);
		return { html, hasMath: !!env.hasMath || mathCount > 0, mathCount, firstH1: env.firstH1 || null };
	}

	// --------------------------------------------------------- listings

	/** A ```listing block: one `path#region` per line, each rendered highlighted with a link to the file. */
	listingHtml(content, env) {
		const from = env.srcRel, distRel = env.distRel;
		return content.split('\n').map((l) => l.trim()).filter(Boolean).map((spec) => {
			const [file, name] = spec.split('#');
			const { code, line } = extractRegion(this.root, file, name, from);
			this.listings.push({ page: from, dist: distRel, file, region: name });
			if (!this.written.has(file) && this.exists(file)) this.copyToDist(this.abs(file), file);
			const href = escapeHtml(encodeURI(relUrl(distRel, file)));
			return `<figure class="listing"><figcaption><a href="${href}"><code>${escapeHtml(file)}</code></a> · <code>#region ${escapeHtml(name)}</code> (line ${line})</figcaption>` +
				`<pre><code class="hljs language-javascript">${hljs.highlight(code, { language: 'javascript' }).value}</code></pre></figure>\n`;
		}).join('');
	}

	// ---------------------------------------------------------- navigation

	navFor() {
		const nav = [{ label: 'Home', href: 'index.html' }];
		if (this.lessons.length) nav.push({ label: 'Lessons', href: 'index.html#site-lessons' });
		if (this.references.length) nav.push({ label: 'References', href: 'index.html#site-references' });
		if (this.pages.has('SKILL.md')) nav.push({ label: 'Skill', href: 'skill.html' });
		if (this.pages.has('ARCHITECTURE.md')) nav.push({ label: 'Architecture', href: 'architecture.html' });
		return nav;
	}

	/** A thumbnail written by the viewer gates (validation/evidence/thumbs/<id>.png), copied next to the index; '' when there is none. */
	thumbHtml(fromDist, id, alt) {
		const src = `${EVIDENCE_DIR}/thumbs/${id}.png`;
		if (!this.exists(src)) return '';
		this.copyToDist(this.abs(src), `thumbs/${id}.png`, { scan: false });
		return `<img class="thumb" src="${escapeHtml(relUrl(fromDist, `thumbs/${id}.png`))}" alt="${escapeHtml(alt)}" width="171" height="96" loading="lazy">`;
	}

	contentsHtml(fromDist) {
		const link = (p) => `<a href="${escapeHtml(relUrl(fromDist, p.distRel))}">${escapeHtml(p.title)}</a>`;
		let html = '<section class="site-contents">\n';
		if (this.lessons.length) {
			html += '<h2 id="site-lessons">Lessons</h2>\n<ol class="lesson-list">\n' +
				this.lessons.map((p) => `<li><a class="thumb-link" href="${escapeHtml(relUrl(fromDist, p.distRel))}">${this.thumbHtml(fromDist, p.lessonDir, `viewer of ${p.title}`)}</a>` +
					`<span>${link(p)} <span class="muted">(<code>lessons/${escapeHtml(p.lessonDir)}</code>)</span></span></li>`).join('\n') + '\n</ol>\n';
		}
		if (this.examplePages?.length) {
			html += '<h2 id="site-examples">Examples</h2>\n<ul class="lesson-list">\n' +
				this.examplePages.map((e) => `<li><a class="thumb-link" href="${escapeHtml(relUrl(fromDist, e.distRel))}">${this.thumbHtml(fromDist, e.name, e.title)}</a>` +
					`<span><a href="${escapeHtml(relUrl(fromDist, e.distRel))}">${escapeHtml(e.title)}</a> <span class="muted">(<code>examples/${escapeHtml(e.name)}</code>)</span></span></li>`).join('\n') + '\n</ul>\n';
		}
		if (this.references.length) {
			html += '<h2 id="site-references">References</h2>\n<ul>\n' + this.references.map((p) => `<li>${link(p)}</li>`).join('\n') + '\n</ul>\n';
		}
		const guides = ['SKILL.md', 'ARCHITECTURE.md'].map((s) => this.pages.get(s)).filter(Boolean);
		if (guides.length) html += '<h2 id="site-guides">Guides</h2>\n<ul>\n' + guides.map((p) => `<li>${link(p)}</li>`).join('\n') + '\n</ul>\n';
		return html + '</section>\n';
	}

	// ------------------------------------------------------------- pages

	renderGenericPage(page) {
		const r = this.renderMarkdown(page.srcRel, page.distRel);
		let body = r.html;
		if (!this.exists(page.srcRel)) {
			body = `<h1>${escapeHtml(page.title)}</h1>\n<p class="muted"><code>${escapeHtml(page.srcRel)}</code> has not been written yet.</p>\n`;
		}
		if (page.kind === 'home') body += this.contentsHtml(page.distRel);
		page.hasMath = r.hasMath;
		page.mathCount = r.mathCount;
		this.writeDist(page.distRel, renderPage({
			title: page.kind === 'home' ? (r.firstH1 || page.title) : (r.firstH1 || page.title),
			distPath: page.distRel, body, kind: page.kind, hasMath: r.hasMath, mathCount: r.mathCount, nav: this.navFor(),
		}));
	}

	importMapHtml(distRel) {
		const to = (p) => relUrl(distRel, p);
		const map = {
			imports: {
				three: to('vendor/three/build/three.webgpu.js'),
				'three/webgpu': to('vendor/three/build/three.webgpu.js'),
				'three/tsl': to('vendor/three/build/three.tsl.js'),
				'three/addons/': to('vendor/three/examples/jsm/') + (to('vendor/three/examples/jsm/').endsWith('/') ? '' : '/'),
				'three/examples/jsm/': to('vendor/three/examples/jsm/') + (to('vendor/three/examples/jsm/').endsWith('/') ? '' : '/'),
				...(this.exists(`${LIBRARY_DIR}/index.js`) ? { 'webgpu-volumetric-clouds': to(`${LIBRARY_DIR}/index.js`),
					'webgpu-volumetric-clouds/config': to(`${LIBRARY_DIR}/config/index.js`) } : {}),
			},
		};
		return `  <script type="importmap">\n${JSON.stringify(map, null, 2)}\n  </script>`;
	}

	exampleScript() {
		return `<script type="module">
const formatValue = ${formatValue.toString()};
const container = document.getElementById('example');
const status = document.getElementById('example-status');
const gatesOut = document.getElementById('example-gates');
function cell(row, text, cls) { const td = document.createElement('td'); td.textContent = text; if (cls) td.className = cls; row.appendChild(td); }
function renderGates(gates) {
  const table = document.createElement('table');
  table.className = 'gates';
  table.innerHTML = '<thead><tr><th>id</th><th>metric</th><th>value</th><th>threshold</th><th>pass</th></tr></thead>';
  const tbody = document.createElement('tbody');
  for (const g of gates) {
    const gate = g && typeof g === 'object' ? g : {};
    const tr = document.createElement('tr');
    tr.className = gate.pass === true ? 'pass' : 'fail';
    cell(tr, formatValue(gate.id)); cell(tr, formatValue(gate.metric));
    cell(tr, formatValue(gate.value), 'num'); cell(tr, formatValue(gate.threshold), 'num');
    cell(tr, gate.pass === true ? '✓' : '✗', 'verdict');
    tbody.appendChild(tr);
  }
  table.appendChild(tbody);
  gatesOut.replaceChildren(table);
}
// The viewer first (what a reader came for), then the self-checks once it has presented a few frames.
const viewerEl = document.getElementById('viewer');
window.__lessonViewer = viewerEl ? import('./viewer.js').then((m) => m.default(viewerEl)).catch((e) => {
  viewerEl.textContent = 'The viewer could not run: ' + String((e && e.message) || e);
  return { error: String((e && e.message) || e) };
}) : Promise.resolve(null);
// While the self-checks run, the viewer holds its last frame (they share the GPU), then goes on.
const holdViewer = async (v) => { if (v && v.waitFrames) { await v.waitFrames(5); v.renderer.setAnimationLoop(null); } return v; };
const resumeViewer = (r) => { window.__lessonViewer.then((v) => v && v.resume && v.resume()); return r; };
window.__lessonExample = window.__lessonViewer.then(holdViewer).then(() => import('./example.js'))
  .then((m) => {
    if (typeof m.default !== 'function') throw new Error('example.js must export default async function run(container)');
    return m.default(container);
  })
  .then(resumeViewer, (e) => { resumeViewer(); throw e; })
  .then((r) => {
    const result = r && typeof r === 'object' ? r : {};
    const gates = Array.isArray(result.gates) ? result.gates : [];
    renderGates(gates);
    const failed = gates.filter((g) => !g || g.pass !== true).length;
    if (result.error) {
      status.textContent = 'Example reported an error: ' + result.error;
      status.className = 'example-status error';
    } else {
      status.textContent = gates.length ? (failed ? failed + ' of ' + gates.length + ' live gates failed.' : 'All ' + gates.length + ' live gates passed.') : 'The example reported no gates.';
      status.className = 'example-status ' + (failed || !gates.length ? 'error' : 'ok');
    }
    return result;
  }, (e) => {
    const message = String((e && e.message) || e);
    status.textContent = 'The live example could not run: ' + message;
    status.className = 'example-status error';
    return { gates: [], error: message };
  });
</script>`;
	}

	evidenceHtml(page) {
		const evRel = `${EVIDENCE_DIR}/${page.lessonDir}.json`;
		const heading = '<h2 id="gate-results">Gate results (latest <code>npm run test:gates</code>)</h2>\n';
		const none = `${heading}<p class="no-evidence">No gate run recorded yet; run <code>npm run test:gates</code>.</p>\n`;
		if (!this.exists(evRel)) return none;
		let ev;
		try { ev = JSON.parse(readText(this.abs(evRel))); } catch (e) {
			this.warn(`${evRel}: ${e.message}`);
			return `${heading}<p class="no-evidence">The recorded evidence <code>${escapeHtml(evRel)}</code> could not be parsed; run <code>npm run test:gates</code>.</p>\n`;
		}
		if (!ev || typeof ev !== 'object') return none;
		const gates = Array.isArray(ev.gates) ? ev.gates : [];
		const passed = gates.filter((g) => g && g.pass === true).length;
		let html = heading;
		html += '<p class="evidence-meta">';
		if (ev.generatedAt) html += `Generated <time>${escapeHtml(formatValue(ev.generatedAt))}</time>`;
		if (ev.command) html += `${ev.generatedAt ? ' by ' : 'Command: '}<code>${escapeHtml(formatValue(ev.command))}</code>`;
		html += `${ev.generatedAt || ev.command ? '. ' : ''}${passed} of ${gates.length} gates passed.</p>\n`;
		html += gates.length ? gatesTableHtml(gates) + '\n' : '<p>No gates recorded.</p>\n';
		const tables = Array.isArray(ev.tables) ? ev.tables : [];
		const images = Array.isArray(ev.images) ? ev.images : [];
		if (tables.length || images.length) html += '<h2 id="evidence">Evidence</h2>\n';
		for (const t of tables) html += dataTableHtml(t) + '\n';
		for (const img of images) {
			const file = img && typeof img === 'object' ? img.file : img;
			const caption = img && typeof img === 'object' && img.caption ? img.caption : '';
			if (typeof file !== 'string' || !file) continue;
			const srcAbs = path.resolve(this.abs(EVIDENCE_DIR), file);
			const name = path.basename(file);
			const distRel = `lessons/${page.lessonDir}/${name}`;
			if (isFile(srcAbs) && srcAbs.startsWith(this.abs(EVIDENCE_DIR))) {
				this.copyToDist(srcAbs, distRel);
				html += `<figure class="evidence-image"><img src="${escapeHtml(encodeURI(name))}" alt="${escapeHtml(caption || name)}" loading="lazy">` +
					`<figcaption>${escapeHtml(caption)} <span class="muted">(<code>${escapeHtml(name)}</code>)</span></figcaption></figure>\n`;
			} else {
				this.warn(`${evRel}: image "${file}" not found`);
				html += `<figure class="evidence-image missing"><figcaption>${escapeHtml(caption)} <span class="muted">(image <code>${escapeHtml(file)}</code> missing; rerun <code>npm run test:gates</code>)</span></figcaption></figure>\n`;
			}
		}
		return html;
	}

	renderLessonPage(page) {
		const r = this.renderMarkdown(page.srcRel, page.distRel, { stripTitle: true });
		const title = (page.meta.title && String(page.meta.title).trim()) || r.firstH1 || page.title;
		page.title = title;
		page.hasMath = r.hasMath;
		page.mathCount = r.mathCount;
		const idx = this.lessons.indexOf(page);
		const prev = this.lessons[idx - 1];
		const next = this.lessons[idx + 1];
		const rel = (p) => escapeHtml(relUrl(page.distRel, p.distRel));
		let body = `<article class="lesson">\n<p class="lesson-kicker">Lesson ${idx + 1} of ${this.lessons.length} · <code>lessons/${escapeHtml(page.lessonDir)}</code></p>\n`;
		body += `<h1 id="title">${escapeHtml(title)}</h1>\n`;
		if (page.hasViewer) {
			body += '<section class="live-viewer">\n<h2 id="live-viewer">Live viewer</h2>\n' +
				`<p class="muted">The page opens on the lesson's clouds, drifting with the wind: drag to orbit, scroll to zoom; the panel changes the lesson's parameters. The code it adds is in the listings below. ` +
				`<a href="viewer.js"><code>viewer.js</code></a> is ordinary three.js code around <code>clouds()</code>.</p>\n` +
				'<div id="viewer"></div>\n</section>\n';
		}
		body += `<div class="lesson-text">\n${page.hasReadme ? r.html : '<p class="muted">This lesson has no README.md yet.</p>'}\n</div>\n`;
		body += '<section class="live-example">\n<h2 id="live-example">Self-check</h2>\n';
		if (page.hasExample) {
			body += `<p class="muted">Runs <a href="example.js"><code>example.js</code></a> in this page with three.js r185 WebGPU: readbacks of a small target against the CPU reference.</p>\n`;
			body += '<div id="example"></div>\n<p id="example-status" class="example-status">Running the live example…</p>\n<div id="example-gates"></div>\n';
		} else {
			body += '<div id="example"></div>\n<p id="example-status" class="example-status">This lesson has no <code>example.js</code> yet.</p>\n';
		}
		body += '</section>\n<section class="evidence">\n' + this.evidenceHtml(page) + '</section>\n';
		body += '<nav class="lesson-pager">' +
			(prev ? `<a class="prev" href="${rel(prev)}">← ${escapeHtml(prev.title)}</a>` : '<span></span>') +
			(next ? `<a class="next" href="${rel(next)}">${escapeHtml(next.title)} →</a>` : '<span></span>') +
			'</nav>\n</article>\n';
		const tail = page.hasExample ? this.exampleScript() : `<script type="module">window.__lessonExample = Promise.resolve({ gates: [], error: 'lesson has no example.js' });</script>`;
		this.writeDist(page.distRel, renderPage({
			title, distPath: page.distRel, body, kind: 'lesson', hasMath: r.hasMath, mathCount: r.mathCount,
			nav: this.navFor(), head: this.importMapHtml(page.distRel), tail,
		}));
	}

	/** An HTML example page: its own markup and scripts, with the site's import map in place of its own. */
	renderExamplePage(ex) {
		const html = readText(this.abs(ex.srcRel));
		const map = this.importMapHtml(ex.distRel).trim();
		if (!/<script type="importmap">[\s\S]*?<\/script>/.test(html)) throw new Error(`build-site: ${ex.srcRel}: no import map to replace`);
		this.writeDist(ex.distRel, html.replace(/<script type="importmap">[\s\S]*?<\/script>/, map));
		const dir = posix.dirname(ex.srcRel);
		for (const f of listFiles(this.abs(dir), (r) => /\.(m?js|json|css)$/i.test(r))) this.copyToDist(this.abs(`${dir}/${f}`), `${dir}/${f}`);
	}

	// ------------------------------------------------------------- assets

	copyVendor() {
		const katexDir = path.join(packageDir('katex', this.root), 'dist');
		this.copyToDist(path.join(katexDir, 'katex.min.css'), 'vendor/katex/katex.min.css');
		for (const f of listFiles(path.join(katexDir, 'fonts'))) this.copyToDist(path.join(katexDir, 'fonts', f), `vendor/katex/fonts/${f}`);

		const threeDir = packageDir('three', this.root);
		for (const f of THREE_BUILD_FILES) this.copyToDist(path.join(threeDir, 'build', f), `vendor/three/build/${f}`, { vendor: true });
		for (const sub of THREE_JSM_DIRS) {
			const dir = path.join(threeDir, 'examples', 'jsm', sub);
			for (const f of listFiles(dir)) this.copyToDist(path.join(dir, f), `vendor/three/examples/jsm/${sub}/${f}`, { vendor: true });
		}
		const license = path.join(threeDir, 'LICENSE');
		if (isFile(license)) this.copyToDist(license, 'vendor/three/LICENSE', { scan: false });
		const klicense = path.join(packageDir('katex', this.root), 'LICENSE');
		if (isFile(klicense)) this.copyToDist(klicense, 'vendor/katex/LICENSE', { scan: false });
		this.copyToDist(path.join(SITE_DIR, 'style.css'), 'style.css', { scan: false });
		const hljsStyles = path.join(packageDir('highlight.js', this.root), 'styles');
		this.copyToDist(path.join(hljsStyles, 'github.min.css'), 'vendor/highlight.js/github.min.css', { scan: false });
		this.copyToDist(path.join(hljsStyles, 'github-dark.min.css'), 'vendor/highlight.js/github-dark.min.css', { scan: false });
	}

	copyRuntimeCode() {
		const codeFilter = (r) => /\.(m?js|json)$/i.test(r);
		for (const base of [LIBRARY_DIR, REFERENCE_DIR]) {
			for (const f of listFiles(this.abs(base), codeFilter)) this.copyToDist(this.abs(`${base}/${f}`), `${base}/${f}`);
		}
		for (const page of this.lessons) {
			const base = `lessons/${page.lessonDir}`;
			// Code plus any non-markdown assets the example may fetch relative to itself.
			for (const f of listFiles(this.abs(base), (r) => !/\.md$/i.test(r))) this.copyToDist(this.abs(`${base}/${f}`), `${base}/${f}`);
		}
	}

	// Follow relative imports of every copied JS file so nothing 404s at runtime.
	closeImports() {
		const specRe = /(?:\bfrom\s*|\bimport\s*\(\s*|\bimport\s+|\bnew\s+URL\s*\(\s*)(['"])([^'"\n]+)\1/g;
		const bare = new Set();
		while (this.jsToScan.length) {
			const { srcAbs, distRel, vendor } = this.jsToScan.shift();
			const text = readText(srcAbs);
			for (const m of text.matchAll(specRe)) {
				const spec = m[2];
				if (spec.startsWith('./') || spec.startsWith('../')) {
					const clean = spec.split(/[?#]/)[0];
					const srcTarget = path.resolve(path.dirname(srcAbs), clean);
					const distTarget = posix.normalize(posix.join(posix.dirname(distRel), clean));
					if (distTarget.startsWith('..')) {
						if (!vendor) this.warn(`${distRel}: import "${spec}" leaves the site root`);
						continue;
					}
					if (this.written.has(distTarget)) continue;
					if (isFile(srcTarget)) this.copyToDist(srcTarget, distTarget, { vendor });
					else if (!vendor && !/^\s*(\/\/|\*)/.test(text.slice(text.lastIndexOf('\n', m.index) + 1, m.index))) {
						this.warn(`${distRel}: relative import "${spec}" not found`);
					}
				} else if (!vendor && !/^[a-z][a-z0-9+.-]*:/i.test(spec) && !spec.startsWith('/') && /\bfrom\s*$|\bimport\s*\(?\s*$/.test(m[0].slice(0, m[0].length - spec.length - 2))) {
					const known = spec === 'three' || spec === 'three/webgpu' || spec === 'three/tsl' || spec.startsWith('three/addons/') || spec.startsWith('three/examples/jsm/')
						|| spec === 'webgpu-volumetric-clouds' || spec === 'webgpu-volumetric-clouds/config';
					if (!known && !bare.has(spec)) {
						bare.add(spec);
						this.warn(`${distRel}: bare import "${spec}" is not in the site import map`);
					}
					if (spec.startsWith('three/addons/') || spec.startsWith('three/examples/jsm/')) {
						const sub = spec.replace(/^three\/(addons|examples\/jsm)\//, '');
						const distTarget = `vendor/three/examples/jsm/${sub}`;
						const srcTarget = path.join(packageDir('three', this.root), 'examples', 'jsm', sub);
						if (!this.written.has(distTarget)) {
							if (isFile(srcTarget)) this.copyToDist(srcTarget, distTarget, { vendor: true });
							else this.warn(`${distRel}: "${spec}" does not exist in three`);
						}
					}
				}
			}
		}
	}

	build() {
		fs.rmSync(this.outDir, { recursive: true, force: true });
		fs.mkdirSync(this.outDir, { recursive: true });
		this.discover();
		this.copyVendor();
		this.copyRuntimeCode();
		while (this.queue.length) {
			const page = this.queue.shift();
			if (page.kind === 'lesson') this.renderLessonPage(page);
			else this.renderGenericPage(page);
		}
		for (const ex of this.examplePages) this.renderExamplePage(ex);
		this.closeImports();
		const pages = [...this.pages.values()].map((p) => p.distRel).concat(this.examplePages.map((e) => e.distRel));
		const manifest = {
			examples: this.examplePages.map((e) => ({ path: e.distRel, name: e.name, title: e.title })),
			pages: [...this.pages.values()].map((p) => ({
				path: p.distRel, source: p.srcRel, title: p.title, kind: p.kind,
				hasMath: !!p.hasMath, mathCount: p.mathCount || 0,
				...(p.kind === 'lesson' ? { lesson: p.lessonDir, hasExample: !!p.hasExample, hasViewer: !!p.hasViewer } : {}),
			})),
			listings: this.listings,
			warnings: this.warnings,
		};
		this.writeDist('site-manifest.json', JSON.stringify(manifest, null, 2) + '\n');
		this.writeDist('.nojekyll', '');
		return { pages, outDir: this.outDir, warnings: this.warnings, manifest, listings: this.listings };
	}
}

/**
 * Build the static site.
 * @param {{ root?: string, outDir?: string, log?: (msg: string) => void }} [options]
 * @returns {{ pages: string[], outDir: string, warnings: string[], manifest: object }}
 */
export function buildSite({ root = DEFAULT_ROOT, outDir, log } = {}) {
	const out = outDir ?? path.join(path.resolve(root), 'site', 'dist');
	return new SiteBuilder({ root, outDir: out, log }).build();
}

export default buildSite;

if (process.argv[1] && import.meta.url === pathToFileURL(path.resolve(process.argv[1])).href) {
	const args = process.argv.slice(2);
	const opt = (name) => { const i = args.indexOf(name); return i >= 0 ? args[i + 1] : undefined; };
	const root = path.resolve(opt('--root') ?? DEFAULT_ROOT);
	const outDir = path.resolve(opt('--out') ?? path.join(root, 'site', 'dist'));
	try {
		const result = buildSite({ root, outDir, log: (m) => console.warn(m) });
		console.log(`build-site: wrote ${result.pages.length} pages to ${toPosix(path.relative(process.cwd(), outDir) || '.')}` +
			(result.warnings.length ? ` (${result.warnings.length} warnings)` : ''));
	} catch (e) {
		console.error(`build-site: ${e && e.stack || e}`);
		process.exitCode = 1;
	}
}
