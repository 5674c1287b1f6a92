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
  it('has the midpoint-source variant, scored against its own reference', () => {
    expect(bench.method.reference).toMatch(/midpointSource: a reference with thickSteps "midpoint"/);
    expect(bench.results.filter((r) => r.variant === 'midpointSource')).toHaveLength(18);
  });
  it('the split-step table is bench.json\'s', () => {
    for (const [view, n] of [['horizon', 128], ['horizon', 256], ['below', 16], ['above', 64]]) {
      const f = VIEWS[view], row = `| ${view}, ${n} | ${['fixed', 'jittered', 'midpointSource'].map((v) => pct(at(f, v, n).rmse)).join(' | ')} |`;
      expect(lesson, row).toContain(row);
    }
  });
  it('the fetches and adaptive numbers quoted beside it are bench.json\'s', () => {
    const flat = lesson.replace(/\s+/g, ' ');
    const fetches = (v) => Math.round(at('weather-horizon', v, 256).fetchesPerPixel);
    expect(flat).toContain(`${fetches('jittered')} per pixel against ${fetches('midpointSource')} there`);
    const p = (v, n) => (100 * at('weather-horizon', v, n).rmse).toFixed(2);
    expect(flat).toContain(`(${p('adaptive', 64)} / ${p('adaptive', 128)} % against ${p('jittered', 64)} / ${p('jittered', 128)} %)`);
    expect(flat).toContain(`worse at 256 (${p('adaptive', 256)} against ${p('jittered', 256)} %)`);
  });
  it('the horizon figures at 256 steps quoted in lessons 01 and 04 and SKILL.md are bench.json\'s', () => {
    const h = (v) => pct(at('weather-horizon', v, 256).rmse);
    const flat = (rel) => readFileSync(new URL(rel, import.meta.url), 'utf8').replace(/\s+/g, ' ');
    expect(flat('../lessons/04-blue-noise-adaptive/README.md')).toContain(`jittering takes ${h('fixed')} only to ${h('jittered')} at 256 steps, against ${h('midpointSource')} with one source per step`);
    expect(flat('../lessons/01-beer-lambert/README.md')).toContain(`256 steps: ${h('jittered')} from its own converged image, against ${h('midpointSource')} with one source per step`);
    expect(flat('../SKILL.md')).toContain(`sits ${h('jittered')} from its own 1024-step image, against ${h('midpointSource')} with one source per step`);
  });
  it('a changed digit is caught: the rows are built from bench.json, not copied from the lesson', () => {
    const r = at('weather-horizon', 'jittered', 256);
    expect(lesson).not.toContain(`| horizon, 256 | ${pct(at('weather-horizon', 'fixed', 256).rmse)} | ${pct(r.rmse * 1.01)} |`);
  });
});
