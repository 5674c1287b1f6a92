// The 256×144 motion rows typed in lesson 10 ("What is left") and SKILL.md are the committed run's
// (validation/evidence/tier-motion-scaling.json, npm run bench:tier-motion -- --scaling).
import { describe, it, expect } from 'vitest';
import { readFileSync } from 'node:fs';

const run = JSON.parse(readFileSync(new URL('../validation/evidence/tier-motion-scaling.json', import.meta.url), 'utf8'));
const lesson = readFileSync(new URL('../lessons/10-error-bounded-tiers/README.md', import.meta.url), 'utf8');
const skill = readFileSync(new URL('../SKILL.md', import.meta.url), 'utf8');
const row = (tier, path) => run.rows.find((r) => r.tier === tier && r.path === path);
const pct = (x) => (100 * x).toFixed(2);

describe('tier-motion --scaling in the docs', () => {
  it('lesson 10\'s table is the run\'s, tier by tier', () => {
    const budget = { ultra: 1, high: 2, default: 4 };
    for (const tier of ['ultra', 'high', 'default']) {
      const still = row(tier, 'none'), path = row(tier, 'all');
      const line = `| ${tier} | ${pct(still.relRmse)} % (${budget[tier]} %) | ${pct(path.relRmse)} % (${2 * budget[tier]} %) | ${pct(path.relRmseBox3)} % |`;
      expect(lesson).toContain(line);
    }
    expect(lesson).toContain(`tier-motion-scaling.json\`, ${Math.round(run.durationS / 60)} min)`);
  });
  it('SKILL.md quotes the same rows', () => {
    const p = (t, path) => pct(row(t, path).relRmse);
    expect(skill).toContain(`ultra and high, with that 2 px decay, stayed at ${p('ultra', 'all')} / ${p('high', 'all')} %`);
    expect(skill).toContain(`default falls to ${p('default', 'all')} %`);
    expect(skill).toContain(`(${p('ultra', 'none')} / ${p('high', 'none')} / ${p('default', 'none')} %)`);
  });
});
