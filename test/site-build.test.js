// Static docs-site builder: output layout, server-side KaTeX, relative links.

import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { buildSite } from '../site/build.js';

const REPO_ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
const tmpDirs = [];

function tmp(prefix) {
	const d = fs.mkdtempSync(path.join(os.tmpdir(), prefix));
	tmpDirs.push(d);
	return d;
}

function write(root, rel, content) {
	const p = path.join(root, rel);
	fs.mkdirSync(path.dirname(p), { recursive: true });
	fs.writeFileSync(p, content);
}

function htmlFiles(dir, base = dir) {
	const out = [];
	for (const ent of fs.readdirSync(dir, { withFileTypes: true })) {
		const abs = path.join(dir, ent.name);
		if (ent.isDirectory()) { if (ent.name !== 'vendor') out.push(...htmlFiles(abs, base)); }
		else if (ent.name.endsWith('.html')) out.push(path.relative(base, abs).split(path.sep).join('/'));
	}
	return out;
}

// Every relative href/src (and import-map target) in every built page must
// resolve to a file inside dist.
function brokenLinks(dist) {
	const broken = [];
	const decode = (s) => s.replace(/&amp;/g, '&').replace(/&quot;/g, '"').replace(/&#39;/g, "'");
	for (const page of htmlFiles(dist)) {
		const html = fs.readFileSync(path.join(dist, page), 'utf8');
		const urls = [...html.matchAll(/\s(?:href|src)=(?:"([^"]*)"|'([^']*)')/g)].map((m) => decode(m[1] ?? m[2]));
		for (const m of html.matchAll(/<script type="importmap">([\s\S]*?)<\/script>/g)) {
			for (const target of Object.values(JSON.parse(m[1]).imports)) urls.push(target);
		}
		for (const url of urls) {
			if (!url || url.startsWith('#') || /^(https?:|data:|mailto:)/i.test(url) || url.startsWith('//')) continue;
			if (url.startsWith('/')) { broken.push(`${page}: absolute URL ${url}`); continue; }
			const clean = decodeURI(url.split(/[?#]/)[0]);
			let target = path.resolve(path.dirname(path.join(dist, page)), clean);
			if (!target.startsWith(dist)) { broken.push(`${page}: ${url} escapes dist`); continue; }
			if (clean.endsWith('/')) {
				if (fs.existsSync(target) && fs.statSync(target).isDirectory()) continue; // import-map prefix or dir
				broken.push(`${page}: ${url}`);
				continue;
			}
			if (fs.existsSync(target) && fs.statSync(target).isDirectory()) target = path.join(target, 'index.html');
			if (!fs.existsSync(target)) broken.push(`${page}: ${url}`);
		}
	}
	return broken;
}

// Relative static imports in copied (non-vendor) JS must resolve in dist.
function brokenImports(dist) {
	const broken = [];
	const walk = (dir) => fs.readdirSync(dir, { withFileTypes: true }).flatMap((e) => {
		const abs = path.join(dir, e.name);
		if (e.isDirectory()) return e.name === 'vendor' && dir === dist ? [] : walk(abs);
		return /\.m?js$/.test(e.name) ? [abs] : [];
	});
	for (const file of walk(dist)) {
		const text = fs.readFileSync(file, 'utf8');
		for (const m of text.matchAll(/^\s*(?:import|export)\b[^'"]*?\bfrom\s*['"](\.{1,2}\/[^'"]+)['"]/gm)) {
			const target = path.resolve(path.dirname(file), m[1].split(/[?#]/)[0]);
			if (!fs.existsSync(target)) broken.push(`${path.relative(dist, file)}: ${m[1]}`);
		}
	}
	return broken;
}

describe('site builder on a fixture repository', () => {
	let root;
	let dist;
	let result;

	beforeAll(() => {
		root = tmp('site-fixture-');
		dist = path.join(tmp('site-dist-'), 'dist');
		write(root, 'README.md', [
			'# Fixture clouds',
			'',
			'Energy goes like $x^2$. See [lesson one](lessons/01-beer-lambert/README.md),',
			'[the phase lesson](lessons/02-phase/), [skill](SKILL.md#usage), [architecture](ARCHITECTURE.md),',
			'[optics](references/optics.md), [the library](examples/webgpu-weather-volume-clouds/README.md)',
			'and [the spec](https://example.com/spec) or [top](#fixture-clouds).',
			'',
			'```js',
			'const a = 1 < 2;',
			'```',
			'',
		].join('\n'));
		write(root, 'SKILL.md', '# Skill\n\n## Usage\n\nBack [home](README.md).\n');
		write(root, 'ARCHITECTURE.md', '# Architecture\n\n$$\n\\tau = \\int_0^d \\sigma_t\\,ds\n$$\n');
		write(root, 'references/optics.md', '# Optics\n\nSee [the law](../lessons/01-beer-lambert/README.md#the-law).\n');
		write(root, 'examples/webgpu-weather-volume-clouds/README.md', '# Library\n\nText.\n');
		write(root, 'examples/webgpu-weather-volume-clouds/lib.js', "import { helper } from './util/helper.js';\nexport const k = helper();\n");
		write(root, 'examples/webgpu-weather-volume-clouds/util/helper.js', 'export const helper = () => 2;\n');
		write(root, 'examples/webgpu-weather-volume-clouds/preset.json', '{"a":1}\n');
		write(root, 'validation/reference/integrator.js', 'export const integrate = () => 1;\n');
		write(root, 'lessons/01-beer-lambert/README.md', [
			'# Beer–Lambert',
			'',
			'## The law',
			'',
			'$$',
			'T = e^{-\\tau}',
			'$$',
			'',
			'with $\\tau = \\sigma_t d$. ![figure](figure.png) [next](../02-phase/README.md)',
			'',
		].join('\n'));
		write(root, 'lessons/01-beer-lambert/lesson.json', JSON.stringify({ title: 'Beer–Lambert transmittance', order: 1 }));
		write(root, 'lessons/01-beer-lambert/figure.png', 'not really a png');
		write(root, 'lessons/01-beer-lambert/example.js', [
			"import * as THREE from 'three/webgpu';",
			"import { k } from '../../examples/webgpu-weather-volume-clouds/lib.js';",
			"import { integrate } from '../../validation/reference/integrator.js';",
			'export default async function run(container) {',
			"  return { gates: [{ id: 'x', metric: 'm', value: k * integrate(), threshold: 3, pass: !!THREE.REVISION }] };",
			'}',
		].join('\n'));
		write(root, 'lessons/02-phase/README.md', '# Phase functions\n\nNo math.\n');
		write(root, 'lessons/02-phase/example.js', "export default async function run() { return { gates: [] }; }\n");
		write(root, 'validation/evidence/01-beer-lambert.json', JSON.stringify({
			generatedAt: '2025-01-01T00:00:00.000Z',
			command: 'npm run test:gates',
			gates: [{ id: 'gpu-vs-cpu', metric: 'max abs error', value: 1.2e-5, threshold: 1e-3, pass: true, note: 'swiftshader' },
				{ id: 'energy', metric: 'rel err', value: 0.2, threshold: 0.1, pass: false }],
			tables: [{ title: 'Convergence', columns: ['steps', 'error'], rows: [[8, 0.01], [16, 0.0025]] }],
			images: [{ file: '01-beer-lambert-blob.png', caption: 'Blob render' }],
		}));
		write(root, 'validation/evidence/01-beer-lambert-blob.png', 'png bytes');
		result = buildSite({ root, outDir: dist });
	});

	afterAll(() => {
		for (const d of tmpDirs) fs.rmSync(d, { recursive: true, force: true });
	});

	it('writes the expected pages and returns them', () => {
		const expected = ['index.html', 'skill.html', 'architecture.html', 'references/optics.html',
			'lessons/01-beer-lambert/index.html', 'lessons/02-phase/index.html'];
		for (const p of expected) {
			expect(result.pages).toContain(p);
			expect(fs.existsSync(path.join(dist, p)), p).toBe(true);
		}
		expect(fs.existsSync(path.join(dist, 'site-manifest.json'))).toBe(true);
		expect(fs.existsSync(path.join(dist, 'style.css'))).toBe(true);
	});

	it('copies the KaTeX and three.js runtimes, library, reference and lesson code', () => {
		for (const p of [
			'vendor/katex/katex.min.css',
			'vendor/three/build/three.webgpu.js', 'vendor/three/build/three.tsl.js', 'vendor/three/build/three.core.js',
			'vendor/three/examples/jsm/capabilities/WebGPU.js',
			'examples/webgpu-weather-volume-clouds/lib.js', 'examples/webgpu-weather-volume-clouds/util/helper.js',
			'examples/webgpu-weather-volume-clouds/preset.json',
			'validation/reference/integrator.js',
			'lessons/01-beer-lambert/example.js', 'lessons/01-beer-lambert/lesson.json',
			'lessons/01-beer-lambert/01-beer-lambert-blob.png', 'lessons/01-beer-lambert/figure.png',
		]) expect(fs.existsSync(path.join(dist, p)), p).toBe(true);
		expect(fs.readdirSync(path.join(dist, 'vendor/katex/fonts')).some((f) => f.endsWith('.woff2'))).toBe(true);
		expect(fs.existsSync(path.join(dist, 'examples/webgpu-weather-volume-clouds/README.md'))).toBe(false);
	});

	it('renders math server-side with KaTeX', () => {
		const index = fs.readFileSync(path.join(dist, 'index.html'), 'utf8');
		expect(index).toContain('class="katex"');
		expect(index).not.toContain('katex-error');
		expect(index).toContain('data-has-math="true"');
		const lesson = fs.readFileSync(path.join(dist, 'lessons/01-beer-lambert/index.html'), 'utf8');
		expect(lesson).toContain('class="katex-display"');
		const phase = fs.readFileSync(path.join(dist, 'lessons/02-phase/index.html'), 'utf8');
		expect(phase).toContain('data-has-math="false"');
	});

	it('rewrites markdown links to pages and keeps every relative URL resolvable', () => {
		const index = fs.readFileSync(path.join(dist, 'index.html'), 'utf8');
		expect(index).toContain('href="lessons/01-beer-lambert/index.html"');
		expect(index).toContain('href="lessons/02-phase/index.html"');
		expect(index).toContain('href="skill.html#usage"');
		expect(index).toContain('href="references/optics.html"');
		expect(index).toContain('href="https://example.com/spec"');
		expect(index).not.toMatch(/href="[^"]*\.md(#[^"]*)?"/);
		expect(brokenLinks(dist)).toEqual([]);
		expect(brokenImports(dist)).toEqual([]);
		// No root-absolute URLs anywhere (site must work under any sub-path).
		for (const page of htmlFiles(dist)) {
			expect(fs.readFileSync(path.join(dist, page), 'utf8'), page).not.toMatch(/\s(?:href|src)="\/(?!\/)/);
		}
	});

	it('gives headings ids and builds the lesson page in order', () => {
		const html = fs.readFileSync(path.join(dist, 'lessons/01-beer-lambert/index.html'), 'utf8');
		expect(html).toContain('<h2 id="the-law">');
		const order = ['<h1 id="title">Beer–Lambert transmittance</h1>', 'id="the-law"', 'id="live-example"', '<div id="example"></div>',
			'id="gate-results"', 'gpu-vs-cpu', 'Convergence', 'src="01-beer-lambert-blob.png"'];
		let at = -1;
		for (const needle of order) {
			const i = html.indexOf(needle);
			expect(i, needle).toBeGreaterThan(at);
			at = i;
		}
		const map = JSON.parse(/<script type="importmap">([\s\S]*?)<\/script>/.exec(html)[1]);
		expect(map.imports['three/webgpu']).toBe('../../vendor/three/build/three.webgpu.js');
		expect(map.imports.three).toBe('../../vendor/three/build/three.webgpu.js');
		expect(map.imports['three/tsl']).toBe('../../vendor/three/build/three.tsl.js');
		expect(map.imports['three/addons/']).toBe('../../vendor/three/examples/jsm/');
		expect(html).toContain("import('./example.js')");
		expect(html).toContain('window.__lessonExample');
		expect(html).toContain('2025-01-01T00:00:00.000Z');
		expect(html).toMatch(/<tr class="fail">[\s\S]*?✗/);
		expect(html.indexOf('<script type="importmap">')).toBeLessThan(html.indexOf('<script type="module">'));
		expect(html).toContain('rel="icon" href="data:,"');
	});

	it('says when no gate run is recorded', () => {
		const html = fs.readFileSync(path.join(dist, 'lessons/02-phase/index.html'), 'utf8');
		expect(html).toContain('No gate run recorded yet; run <code>npm run test:gates</code>');
	});

	it('lists lessons and references on the index', () => {
		const index = fs.readFileSync(path.join(dist, 'index.html'), 'utf8');
		expect(index).toContain('id="site-lessons"');
		expect(index.indexOf('Beer–Lambert transmittance')).toBeLessThan(index.indexOf('Phase functions'));
		expect(index).toContain('id="site-references"');
	});
});

describe('site builder on this repository', () => {
	it('builds with only resolvable relative links', () => {
		const dist = path.join(tmp('site-repo-dist-'), 'dist');
		const result = buildSite({ root: REPO_ROOT, outDir: dist });
		expect(result.pages).toContain('index.html');
		for (const p of result.pages) expect(fs.existsSync(path.join(dist, p)), p).toBe(true);
		expect(brokenLinks(dist)).toEqual([]);
		expect(brokenImports(dist)).toEqual([]);
		for (const page of result.manifest.pages) {
			if (!page.hasMath) continue;
			const html = fs.readFileSync(path.join(dist, page.path), 'utf8');
			expect(html, page.path).toContain('class="katex"');
			expect(html, page.path).not.toContain('class="katex-error"');
		}
		fs.rmSync(path.dirname(dist), { recursive: true, force: true });
	});
});

describe('site builder: code listings from #region markers', () => {
	it('renders a named region highlighted, links the file, and fails the build when the region is missing', () => {
		const root = tmp('site-listing-');
		write(root, 'README.md', '# Home\n');
		write(root, 'examples/webgpu-weather-volume-clouds/march/step.js', [
			'const before = 0;',
			'  // #region lesson-01-step',
			'  const tau = sigma * h;          // optical depth of the step',
			'  T *= Math.exp(-tau);',
			'  // #endregion',
			'export default before;',
		].join('\n'));
		write(root, 'lessons/01-one/README.md', '# One\n\nThe step:\n\n```listing\nexamples/webgpu-weather-volume-clouds/march/step.js#lesson-01-step\n```\n');
		const dist = path.join(tmp('site-listing-dist-'), 'dist');
		const r = buildSite({ root, outDir: dist });
		expect(r.listings).toEqual([{ page: 'lessons/01-one/README.md', dist: 'lessons/01-one/index.html', file: 'examples/webgpu-weather-volume-clouds/march/step.js', region: 'lesson-01-step' }]);
		const html = fs.readFileSync(path.join(dist, 'lessons/01-one/index.html'), 'utf8');
		expect(html).toMatch(/<figure class="listing">/);
		expect(html).toMatch(/<span class="hljs-keyword">const<\/span> tau/);
		expect(html).not.toMatch(/#endregion/);
		expect(html).not.toMatch(/before = 0/);
		expect(html).toMatch(/href="\.\.\/\.\.\/examples\/webgpu-weather-volume-clouds\/march\/step\.js"/);
		expect(brokenLinks(dist)).toEqual([]);
		write(root, 'lessons/01-one/README.md', '# One\n\n```listing\nexamples/webgpu-weather-volume-clouds/march/step.js#lesson-01-gone\n```\n');
		expect(() => buildSite({ root, outDir: dist })).toThrow(/region "lesson-01-gone" not found/);
	});
});
