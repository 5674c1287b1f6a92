// HTML shell for the static docs site. Every URL emitted here is relative,
// so the built site works from any static server at any sub-path (and, for
// pages without live examples, from file://).

import path from 'node:path';

const posix = path.posix;

export function escapeHtml(value) {
	return String(value)
		.replace(/&/g, '&amp;')
		.replace(/</g, '&lt;')
		.replace(/>/g, '&gt;')
		.replace(/"/g, '&quot;')
		.replace(/'/g, '&#39;');
}

// Relative URL from the page at `fromPage` (dist-relative, e.g.
// "lessons/01-x/index.html") to the dist-relative target `to`.
export function relUrl(fromPage, to) {
	const fromDir = posix.dirname(fromPage);
	let rel = posix.relative(fromDir === '.' ? '' : fromDir, to);
	if (rel === '') rel = posix.basename(to) || './';
	return rel;
}

// Shared value formatter. It is also injected verbatim into the lesson page's
// module script (via toString), so keep it self-contained.
export function formatValue(v) {
	if (v === null || v === undefined) return '—';
	if (typeof v === 'number') {
		if (!Number.isFinite(v)) return String(v);
		if (Number.isInteger(v)) return String(v);
		const a = Math.abs(v);
		if (a !== 0 && (a < 1e-3 || a >= 1e6)) return v.toExponential(3);
		return String(Number(v.toPrecision(5)));
	}
	if (typeof v === 'boolean') return v ? 'true' : 'false';
	if (typeof v === 'string') return v;
	try { return JSON.stringify(v); } catch { return String(v); }
}

export function gatesTableHtml(gates) {
	const rows = (Array.isArray(gates) ? gates : []).map((g) => {
		const gate = g && typeof g === 'object' ? g : {};
		const pass = gate.pass === true;
		const note = gate.note ? `<div class="gate-note">${escapeHtml(gate.note)}</div>` : '';
		return `<tr class="${pass ? 'pass' : 'fail'}"><td><code>${escapeHtml(formatValue(gate.id))}</code>${note}</td>` +
			`<td>${escapeHtml(formatValue(gate.metric))}</td>` +
			`<td class="num">${escapeHtml(formatValue(gate.value))}</td>` +
			`<td class="num">${escapeHtml(formatValue(gate.threshold))}</td>` +
			`<td class="verdict">${pass ? '✓' : '✗'}</td></tr>`;
	}).join('\n');
	return `<table class="gates"><thead><tr><th>id</th><th>metric</th><th>value</th><th>threshold</th><th>pass</th></tr></thead>\n<tbody>\n${rows}\n</tbody></table>`;
}

export function dataTableHtml(table) {
	const t = table && typeof table === 'object' ? table : {};
	const columns = Array.isArray(t.columns) ? t.columns : [];
	const rows = Array.isArray(t.rows) ? t.rows : [];
	const head = columns.map((c) => `<th>${escapeHtml(formatValue(c))}</th>`).join('');
	const body = rows.map((r) => {
		const cells = Array.isArray(r) ? r : [r];
		return '<tr>' + cells.map((c) => `<td${typeof c === 'number' ? ' class="num"' : ''}>${escapeHtml(formatValue(c))}</td>`).join('') + '</tr>';
	}).join('\n');
	const caption = t.title ? `<caption>${escapeHtml(t.title)}</caption>` : '';
	return `<table class="data">${caption}${head ? `<thead><tr>${head}</tr></thead>` : ''}\n<tbody>\n${body}\n</tbody></table>`;
}

/**
 * @param {object} o
 * @param {string} o.title            page title (plain text)
 * @param {string} o.distPath         dist-relative path of this page
 * @param {string} o.body             inner HTML of <main>
 * @param {string} [o.kind]           'home' | 'guide' | 'reference' | 'lesson' | 'page'
 * @param {boolean} [o.hasMath]
 * @param {number} [o.mathCount]
 * @param {{label:string, href:string}[]} [o.nav]  dist-relative targets
 * @param {string} [o.head]           extra HTML for <head> (e.g. import map)
 * @param {string} [o.tail]           extra HTML before </body> (e.g. module script)
 * @param {string} [o.siteTitle]
 */
export function renderPage(o) {
	const {
		title, distPath, body, kind = 'page', hasMath = false, mathCount = 0,
		nav = [], head = '', tail = '', siteTitle = 'Volumetric clouds',
	} = o;
	const r = (to) => escapeHtml(relUrl(distPath, to));
	const navHtml = nav.map((item) => {
		const current = item.href.split('#')[0] === distPath ? ' aria-current="page"' : '';
		return `<a href="${r(item.href.split('#')[0]) + (item.href.includes('#') ? '#' + escapeHtml(item.href.split('#')[1]) : '')}"${current}>${escapeHtml(item.label)}</a>`;
	}).join('\n      ');
	const fullTitle = title && title !== siteTitle ? `${title} — ${siteTitle}` : siteTitle;
	return `<!doctype html>
<html lang="en">
<head>
  <meta charset="utf-8">
  <meta name="viewport" content="width=device-width, initial-scale=1">
  <title>${escapeHtml(fullTitle)}</title>
  <link rel="icon" href="data:,">
  <link rel="stylesheet" href="${r('vendor/katex/katex.min.css')}">
  <link rel="stylesheet" href="${r('vendor/highlight.js/github.min.css')}" media="(prefers-color-scheme: light)">
  <link rel="stylesheet" href="${r('vendor/highlight.js/github-dark.min.css')}" media="(prefers-color-scheme: dark)">
  <link rel="stylesheet" href="${r('style.css')}">
${head}
</head>
<body data-kind="${escapeHtml(kind)}" data-has-math="${hasMath ? 'true' : 'false'}" data-math-count="${mathCount}">
  <header class="site-header">
    <nav class="site-nav">
      <a class="brand" href="${r('index.html')}">${escapeHtml(siteTitle)}</a>
      ${navHtml}
    </nav>
  </header>
  <main class="content">
${body}
  </main>
  <footer class="site-footer"><p>Built by <code>npm run build:site</code>. Live examples need a WebGPU-capable browser served over http(s).</p></footer>
${tail}
</body>
</html>
`;
}
