// Lesson 04's table of the split step against one source per step is npm run bench's committed run
// (validation/evidence/bench.json), digit for digit.
import { describe, it, expect } from 'vitest';
import { readFileSync } from 'node:fs';

const bench = JSON.parse(readFileSync(new URL('../validation/evidence/bench.json', import.meta.url), 'utf8'));
const lesson = readFileSync(new URL('../lessons/04-blue-noise-adaptive/README.md', import.meta.url), 'utf8');
const at = (fixture, variant, n) => bench.results.find((r) => r.fixture === fixture && r.variant === variant && r.primarySteps === n);
const pct = (x) => `${(100 * x).toPrecision(3)} %`;
const VIEWS = { horizon: 'weather-horizon', below: 'weather-below', above: 'weather-above' };

describe('lesson 04 against the committed npm run bench', () => {
  it('has the decided-at-the-sample, sun-at-step-ends and midpoint-source variants, the last scored against its own reference', () => {
    expect(bench.method.reference).toMatch(/midpointSource: a reference with thickSteps "midpoint"/);
    for (const v of ['jitteredAtSample', 'jitteredEnds', 'midpointSource']) expect(bench.results.filter((r) => r.variant === v), v).toHaveLength(18);
  });
  it('the split-step table is bench.json\'s', () => {
    for (const [view, n] of [['horizon', 64], ['horizon', 128], ['horizon', 256], ['below', 16], ['above', 16]]) {
      const f = VIEWS[view], row = `| ${view}, ${n} | ${['fixed', 'jittered', 'jitteredAtSample', 'jitteredEnds', 'midpointSource'].map((v) => pct(at(f, v, n).rmse)).join(' | ')} |`;
      expect(lesson, row).toContain(row);
    }
  });
  it('the fetches and adaptive numbers quoted beside it are bench.json\'s', () => {
    const flat = lesson.replace(/\s+/g, ' ');
    const fetches = (v, n = 256, f = 'weather-horizon') => Math.round(at(f, v, n).fetchesPerPixel);
    const P = (v, n, f = 'weather-horizon') => pct(at(f, v, n).rmse), q = (v, n) => P(v, n).replace(' %', '');
    expect(flat).toContain(`${fetches('jittered')} fetches per pixel against ${fetches('jitteredAtSample')} at the sample, at the horizon and 256 steps (the sun at the ends: ${fetches('jitteredEnds')}), and ${fetches('jittered', 8)} against ${fetches('jitteredAtSample', 8)} at 8 steps`);
    expect(flat).toContain(`128 steps decided at the centre (${P('jittered', 128)}, ${fetches('jittered', 128)} fetches) now beat 256 decided at the sample (${P('jitteredAtSample', 256)}, ${fetches('jitteredAtSample', 256)})`);
    expect(flat).toContain(`below ${P('jitteredAtSample', 8, 'weather-below').replace(' %', '')} → ${P('jittered', 8, 'weather-below')}, above ${P('jitteredAtSample', 8, 'weather-above').replace(' %', '')} → ${P('jittered', 8, 'weather-above')}`);
    expect(flat).toContain(`${P('midpointSource', 256)} at 256 steps, with ${fetches('midpointSource')} fetches per pixel, against ${P('jittered', 256)}`);
    expect(flat).toContain(`(${q('midpointSource', 128)} against ${q('jittered', 128)} %) and at 64 the split is ahead (${q('jittered', 64)} against ${q('midpointSource', 64)} %)`);
    expect(flat).toContain(`at 64 steps (${q('adaptive', 64)} against ${q('jittered', 64)} %) and at 128 and 256 (${q('adaptive', 128)} / ${q('adaptive', 256)} against ${q('jittered', 128)} / ${q('jittered', 256)} %)`);
  });
  it('the horizon figures at 256 steps quoted in lessons 01 and 04 and SKILL.md are bench.json\'s', () => {
    const h = (v) => pct(at('weather-horizon', v, 256).rmse);
    const flat = (rel) => readFileSync(new URL(rel, import.meta.url), 'utf8').replace(/\s+/g, ' ');
    expect(flat('../lessons/04-blue-noise-adaptive/README.md')).toContain(`jittering now takes ${h('fixed')} to ${h('jittered')} at 256 steps, against ${h('jitteredAtSample')} decided at the sample and ${h('jitteredEnds')} with the sun marched at the step's ends`);
    expect(flat('../lessons/01-beer-lambert/README.md')).toContain(`256 steps, ${h('jitteredEnds')} from the converged image, against ${h('jitteredAtSample')} with the sun marched per substep and ${h('jittered')} with the split also decided at the step's centre`);
    expect(flat('../SKILL.md')).toContain(`sits ${h('jittered')} from the split's 1024-step image, against ${h('jitteredAtSample')} decided at the sample, ${h('jitteredEnds')} with the sun at the step's ends and ${h('midpointSource')} with one source per step`);
  });
  it('a changed digit is caught: the rows are built from bench.json, not copied from the lesson', () => {
    const r = at('weather-horizon', 'jittered', 256);
    expect(lesson).not.toContain(`| horizon, 256 | ${pct(at('weather-horizon', 'fixed', 256).rmse)} | ${pct(r.rmse * 1.01)} |`);
  });
});
