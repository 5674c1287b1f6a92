// `npm run test:gates`: one Chromium, reused across every gate; writes the evidence the site shows.
// Closing line "N passed, M failed"; exit 1 on any failure or when Chromium is missing.
import { mkdirSync, writeFileSync, existsSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { openLab, launchChromium, findChromium, ChromiumMissingError, REPO_ROOT } from './harness.js';
import { writePng } from './png.js';
import * as lesson01 from './gates/lesson-01.js';
import * as lesson02 from './gates/lesson-02.js';
import * as lesson03 from './gates/lesson-03.js';
import * as lesson04 from './gates/lesson-04.js';
import * as lesson05 from './gates/lesson-05.js';
import * as lesson07 from './gates/lesson-07.js';
import * as lesson06 from './gates/lesson-06.js';
import * as lesson08 from './gates/lesson-08.js';
import * as lesson09 from './gates/lesson-09.js';
import * as lesson10 from './gates/lesson-10.js';
import * as lesson11 from './gates/lesson-11.js';
import * as cloudsNode from './gates/clouds-node.js';
import * as debugViews from './gates/debug-views.js';
import * as quickstart from './gates/quickstart.js';
import * as stress from './gates/stress.js';

const LESSONS = [quickstart, cloudsNode, debugViews, lesson01, lesson02, lesson03, lesson04, lesson05, lesson06, lesson07, lesson08, lesson09, lesson10, lesson11, stress];
const EVIDENCE = join(REPO_ROOT, 'validation', 'evidence');
const log = (s) => console.log(s);

async function main() {
  try { findChromium(); } catch (e) {
    if (e instanceof ChromiumMissingError) { console.error(e.message); return 1; }
    throw e;
  }
  const args = process.argv.slice(2), skipViewers = args.includes('--no-viewers');
  const only = args.filter((a) => !a.startsWith('--'));
  const t0 = Date.now();
  const browser = await launchChromium();
  let passed = 0, failed = 0;
  try {
    const lab = await openLab({ browser });
    log(`adapter: ${lab.adapter.vendor} ${lab.adapter.architecture} (${lab.adapter.description}), three r${lab.adapter.revision}`);
    mkdirSync(join(EVIDENCE, 'bundles'), { recursive: true });
    for (const lesson of LESSONS) {
      if (only.length && !only.includes(lesson.LESSON)) continue;
      const t = Date.now();
      log(`lesson ${lesson.LESSON}`);
      // Each phase line a gate file logs carries the seconds since its lesson began (where the time goes).
      const phaseLog = (s) => log(`${s}  [${((Date.now() - t) / 1000).toFixed(0)} s]`);
      const { gates, bundles = [], tables = [], images = [], extraFiles = [] } = await lesson.runGates({ lab, log: phaseLog });
      for (const g of gates) {
        const v = Number.isInteger(g.value) ? g.value : g.value.toExponential(3);
        log(`  ${g.pass ? 'PASS' : 'FAIL'}  ${g.id}  ${g.metric} = ${v} (threshold ${g.threshold})${g.note ? '  — ' + g.note : ''}`);
        if (g.pass) passed++; else failed++;
      }
      for (const { id, bundle } of bundles) writeFileSync(join(EVIDENCE, 'bundles', `${id}.json`), JSON.stringify(bundle, null, 1) + '\n');
      for (const f of extraFiles) writeFileSync(join(EVIDENCE, f.name), JSON.stringify(f.json, null, 1) + '\n');
      for (const im of images) if (im.pngBytes) writeFileSync(join(EVIDENCE, im.name), im.pngBytes); else if (!im.existing) writePng(join(EVIDENCE, im.name), im.rgba, im.width, im.height, im.scale);
      const evidence = { lesson: lesson.LESSON, generatedAt: new Date().toISOString(), command: 'npm run test:gates',
        adapter: { vendor: lab.adapter.vendor, architecture: lab.adapter.architecture, description: lab.adapter.description, revision: lab.adapter.revision },
        durationS: +((Date.now() - t) / 1000).toFixed(1), gates, tables,
        images: images.map((im) => ({ file: im.name, caption: im.caption })), bundles: bundles.map((b) => `bundles/${b.id}.json`) };
      writeFileSync(join(EVIDENCE, `${lesson.LESSON}.json`), JSON.stringify(evidence, null, 1) + '\n');
    }
    await lab.close();

    // The docs site, built from the evidence just written, opened page by page in the same browser.
    if ((!only.length || only.includes('site')) && existsSync(join(REPO_ROOT, 'site', 'build.js'))) {
      log('site');
      const { buildSite } = await import('../site/build.js');
      const { checkSite } = await import('./site-check.js');
      const { startStaticServer } = await import('./harness.js');
      const outDir = join(REPO_ROOT, 'site', 'dist');
      const { pages, listings } = await buildSite({ root: REPO_ROOT, outDir });
      const srv = await startStaticServer(outDir);
      // The live viewers (phone width): frames, screenshot = readback, drag, the panel, memory; their screenshots are the thumbnails.
      let v;
      if (!skipViewers) {
        log('viewers');
        const { checkViewers } = await import('./viewer-check.js');
        const manifest = JSON.parse(readFileSync(join(outDir, 'site-manifest.json'), 'utf8'));
        const viewerPages = manifest.pages.filter((p) => p.hasViewer).map((p) => ({ path: p.path, id: p.lesson, handle: '__lessonViewer', lesson: true }));
        for (const e of manifest.examples) viewerPages.push({ path: e.path, id: e.name, handle: e.name === 'quickstart' ? '__qsViewer' : '__viewer', quickstart: e.name === 'quickstart' });
        // --viewer=<id> checks one viewer (while developing); the evidence file is then left as it was.
        const oneViewer = args.find((a) => a.startsWith('--viewer='))?.slice(9);
        if (oneViewer) viewerPages.splice(0, viewerPages.length, ...viewerPages.filter((p) => p.id === oneViewer));
        mkdirSync(join(EVIDENCE, 'thumbs'), { recursive: true }); mkdirSync(join(outDir, 'thumbs'), { recursive: true });
        const onThumb = (id, png) => { writeFileSync(join(EVIDENCE, 'thumbs', `${id}.png`), png); writeFileSync(join(outDir, 'thumbs', `${id}.png`), png); };
        const t = Date.now();
        v = await checkViewers({ browser, baseUrl: srv.baseUrl, pages: viewerPages, log, onThumb });
        for (const g of v.gates) {
          const val = Number.isInteger(g.value) ? g.value : g.value.toExponential(3);
          log(`  ${g.pass ? 'PASS' : 'FAIL'}  ${g.id}  ${g.metric} = ${val} (threshold ${g.threshold})${g.note ? '  — ' + g.note : ''}`);
          if (g.pass) passed++; else failed++;
        }
        if (!oneViewer) writeFileSync(join(EVIDENCE, 'viewers.json'), JSON.stringify({ lesson: 'viewers', generatedAt: new Date().toISOString(), command: 'npm run test:gates',
          durationS: +((Date.now() - t) / 1000).toFixed(1), gates: v.gates, tables: v.tables }, null, 1) + '\n');
      }
      // --page=<part of a path> opens only the matching pages (while developing).
      const onePage = args.find((a) => a.startsWith('--page='))?.slice(7);
      const res = await checkSite({ browser, baseUrl: srv.baseUrl, pages: onePage ? pages.filter((p) => (typeof p === 'string' ? p : p.path).includes(onePage)) : pages, listings, timeoutMs: 240000, examples: v?.examples });
      await srv.close();
      for (const p of res.pages) {
        const detail = [p.consoleErrors?.length ? `console errors: ${p.consoleErrors.join(' | ')}` : '',
          p.example ? `example gates ${p.example.gates?.filter((g) => g.pass).length}/${p.example.gates?.length}${p.example.error ? ' error: ' + p.example.error : ''}` : '',
          p.mathCount ? `math ${p.mathCount}` : '', p.listings ? `listings ${p.listings}` : '', p.images ? `images ${p.images}` : ''].filter(Boolean).join('; ');
        log(`  ${p.ok ? 'PASS' : 'FAIL'}  site ${p.path}${detail ? '  — ' + detail : ''}`);
        if (p.ok) passed++; else failed++;
      }
    }
  } finally {
    await browser.close();
  }
  log(`gates finished in ${((Date.now() - t0) / 1000).toFixed(0)} s`);
  log(`${passed} passed, ${failed} failed`);
  return failed ? 1 : 0;
}

main().then((code) => process.exit(code), (e) => { console.error(e && e.stack || e); console.log('0 passed, 1 failed'); process.exit(1); });
