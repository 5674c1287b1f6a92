// The floor table typed in lesson 10 ("What sets the floor") and the SKILL.md sentence are the committed
// runs' (validation/evidence/tier-motion-floor.json, npm run bench:tier-motion -- --floor; the 256×144 row at
// 2 px from tier-motion-scaling.json), and the tiers' angle turns into the pixels the text says.
import { describe, it, expect } from 'vitest';
import { readFileSync } from 'node:fs';
import { TIER_TEMPORAL } from '../examples/webgpu-weather-volume-clouds/config/index.js';
import { countDecayPixels } from '../examples/webgpu-weather-volume-clouds/temporal/CloudHistory.js';

const json = (f) => JSON.parse(readFileSync(new URL(`../validation/evidence/${f}`, import.meta.url), 'utf8'));
const floor = json('tier-motion-floor.json'), scaling = json('tier-motion-scaling.json');
const lesson = readFileSync(new URL('../lessons/10-error-bounded-tiers/README.md', import.meta.url), 'utf8');
const skill = readFileSync(new URL('../SKILL.md', import.meta.url), 'utf8');
const pct = (x) => (100 * x).toFixed(2);
const row = (tier, width, variant, path = 'all') => {
  if (tier === 'ultra' && width === 256 && variant === 'countDecay2px') return scaling.rows.find((r) => r.tier === 'ultra' && r.path === path);
  return floor.rows.find((r) => r.tier === tier && r.width === width && r.variant === variant && r.path === path);
};
const cell = (tier, width, variant, path) => { const r = row(tier, width, variant, path); return r ? `${pct(r.relRmse)} %` : ''; };

describe('tier-motion --floor in the docs', () => {
  it('lesson 10\'s table is the runs\', row by row', () => {
    const lines = [['count decay over 1 px', 'countDecay1px'], ['over 2 px (shipped until this bullet)', 'countDecay2px'], ['over 4 px', 'countDecay4px'], ['over 8 px', 'countDecay8px'],
      ['no count decay', 'noCountDecay'], ['2 px, sun and column samples at their midpoints', 'lightFixed'], ['4 px, sun and column samples at their midpoints', 'countDecay4pxLightFixed'],
      ['full route: one frame\'s samples, no history', 'fullRoute'], ['3.7° of view (shipped since: 2.01 / 4.03 px)', 'shipped']];
    for (const [label, v] of lines) expect(lesson).toContain(`| ${label} | ${[64, 128, 256].map((w) => cell('ultra', w, v)).join(' | ')} |`.replace(/\|  \|/g, '| |').replace(/\|  \|/g, '| |'));
    expect(lesson).toContain(`2 px sits at ${pct(row('ultra', 128, 'countDecay2px', 'none').relRmse)} % at 128×72`);
    expect(lesson).toContain(`one frame's samples at ${pct(row('ultra', 128, 'fullRoute', 'none').relRmse)} %`);
    const high = row('high', 256, 'countDecay8px'), highBefore = scaling.rows.find((r) => r.tier === 'high' && r.path === 'all');
    expect(lesson).toContain(`high at 256×144 ${pct(highBefore.relRmse)} → ${pct(high.relRmse)} %`);
  });
  it('the angle the tiers ship turns into the pixels lesson 10 and SKILL.md give (60° field of view)', () => {
    const p11 = 1 / Math.tan(Math.PI / 6), px = [36, 72, 144].map((H) => countDecayPixels(TIER_TEMPORAL.ultra, p11, H).toFixed(2));
    expect(TIER_TEMPORAL.high.motionDegrees).toBe(TIER_TEMPORAL.ultra.motionDegrees);
    expect(lesson).toContain(`\`temporal.motionDegrees: ${TIER_TEMPORAL.ultra.motionDegrees}\``);
    expect(lesson).toContain(`${px[0]} px at 64×36, ${px[1]} at 128×72, ${px[2]}\n  at 256×144`);
    expect(skill).toContain(`${px[0]} /\n    ${px[1]} / ${px[2]} px at the three sizes`);
  });
  it('lesson 10 quotes the runs that moved default and reduced to Keys\' cubic, which they ship', async () => {
    const { TEMPORAL_DEFAULTS } = await import('../examples/webgpu-weather-volume-clouds/config/presets.js');
    expect(TEMPORAL_DEFAULTS.historyFilter).toBe('keys6');
    for (const t of ['ultra', 'high', 'default', 'reduced']) expect(TIER_TEMPORAL[t].historyFilter).toBeUndefined();   // every tier takes the default
    const p1 = (tier, v) => pct(row(tier, 64, v).relRmse);
    expect(lesson).toContain(`default ${p1('default', 'catmullRom')} → ${p1('default', 'keys6')} %, reduced ${p1('reduced', 'catmullRom')} → ${p1('reduced', 'keys6')} %`);
    expect(lesson).toContain(`decay reads ${p1('default', 'keys6Degrees')} %, so its 4 px stays`);
    // what the rows were run for: Keys' cubic better than Catmull–Rom on both tiers, the angle no better than 4 px
    expect(row('default', 64, 'keys6').relRmse).toBeLessThan(row('default', 64, 'catmullRom').relRmse);
    expect(row('reduced', 64, 'keys6').relRmse).toBeLessThan(row('reduced', 64, 'catmullRom').relRmse);
    expect(row('default', 64, 'keys6Degrees').relRmse).toBeGreaterThanOrEqual(row('default', 64, 'keys6').relRmse);
  });
  it('SKILL.md quotes the same rows', () => {
    const p = (w, v) => pct(row('ultra', w, v).relRmse);
    expect(skill).toContain(`2 px at 64×36, ${p(64, 'countDecay2px')} against\n    ${p(64, 'countDecay4px')} % for 4 px; 4 px at 128×72, ${p(128, 'countDecay4px')} against ${p(128, 'countDecay2px')} %; 8 px (or more) at 256×144, ${p(256, 'countDecay8px')} against ${p(256, 'countDecay2px')} %;
    high there ${pct(row('high', 256, 'countDecay8px').relRmse)} against ${pct(scaling.rows.find((r) => r.tier === 'high' && r.path === 'all').relRmse)} %`);
    expect(skill).toContain(`One frame's samples alone are ${p(128, 'fullRoute')} % at 128×72`);
  });
});
