// Lesson 10's tier table and its count of met budgets are bench:tiers' committed run
// (validation/evidence/tiers.json), digit for digit: a rerun that moves a row fails this until the
// lesson is rewritten from it.
import { describe, it, expect } from 'vitest';
import { readFileSync } from 'node:fs';

const bench = JSON.parse(readFileSync(new URL('../validation/evidence/tiers.json', import.meta.url), 'utf8'));
const lesson = readFileSync(new URL('../lessons/10-error-bounded-tiers/README.md', import.meta.url), 'utf8');
const pct = (x, d) => `${(100 * x).toFixed(d)} %`;
const FIXTURE_ORDER = ['bench', 'thick-above', 'horizon'];
const rowOf = (name, fixture) => [...bench.tiers.flatMap((t) => t.fixtures.map((f) => ({ name: t.name, ...f }))), ...bench.variants]
  .find((r) => r.name === name && r.fixture === fixture);

/** The lesson's table row for a tier, as bench:tiers' numbers would write it (bold: within budget). */
export function expectedTierRow(t) {
  // Three significant digits, as the lesson writes them.
  const cell = (f) => { const s = pct(f.static.relRmse, f.static.relRmse < 0.1 ? 2 : 1); return f.static.relRmse <= t.budget ? `**${s}**` : s; };
  const byFixture = FIXTURE_ORDER.map((k) => t.fixtures.find((f) => f.fixture === k));
  return `| ${t.name} (${pct(t.budget, 0)}) | ${byFixture.map(cell).join(' | ')} | ${pct(t.motion.relRmse, 1)} (${pct(t.motionBudget, 0)}) |`;
}

describe('lesson 10 against the committed bench:tiers run', () => {
  it('the tier table is tiers.json\'s rows (still per fixture, worst motion, bold where met)', () => {
    for (const t of bench.tiers) expect(lesson, t.name).toContain(expectedTierRow(t));
  });
  it('the count of met budget checks is tiers.json\'s', () => {
    const met = bench.tiers.reduce((n, t) => n + t.fixtures.reduce((m, f) => m + (f.static.relRmse <= t.budget) + (f.motion.relRmse <= t.motionBudget), 0), 0);
    expect(lesson).toContain(`**${met} of the ${bench.tiers.length * FIXTURE_ORDER.length * 2} budget checks are met**`);
  });
  it('the motion rows quoted for Keys\' cubic and the count decay are the committed run\'s', () => {
    const m = (name, f) => (100 * rowOf(name, f).motion.relRmse).toFixed(2);
    for (const tier of ['ultra', 'high']) {
      const shipped = FIXTURE_ORDER.map((f) => m(tier, f)).join(' / ');
      const cr = FIXTURE_ORDER.map((f) => m(`${tier}, Catmull–Rom history (earlier default)`, f)).join(' / ');
      expect(lesson.replace(/\s+/g, ' '), tier).toContain(`${cr} %${tier === 'ultra' ? ' with Catmull–Rom' : ''} against ${shipped} %`);
      const decay = FIXTURE_ORDER.map((f) => `${m(`${tier}, count decay over 4 px (earlier default)`, f)} → ${m(tier, f)}`);
      expect(lesson.replace(/\s+/g, ' '), tier).toContain(tier === 'ultra'
        ? `ultra ${decay[0]} % (bench), ${decay[1]} % (thick), ${decay[2]} % (horizon)`
        : `high ${decay.join(', ')} %`);
    }
  });
  it('a changed digit is caught (the row builder is not the lesson\'s own text)', () => {
    const t = structuredClone(bench.tiers[0]);
    t.fixtures[0].static.relRmse += 0.0001;
    expect(lesson).not.toContain(expectedTierRow(t));
  });
});
