// Lesson 08's ablation table (npm run bench:reprojection) is kept current by a gate: its own run of the
// shipped route must equal the gate run's. The check, on the committed table and on wrong ones.
import { describe, it, expect } from 'vitest';
import { readFileSync } from 'node:fs';
import { staleAblationRows, ABLATIONS_FILE, MOTION_CASE, DRIFT_CASE, WIND_ONLY_CASE } from '../validation/gates/lesson-08.js';

const committed = JSON.parse(readFileSync(ABLATIONS_FILE, 'utf8'));
const evidence = JSON.parse(readFileSync(new URL('../validation/evidence/08-temporal-reprojection.json', import.meta.url), 'utf8'));

describe('reprojection ablation table', () => {
  it('holds the shipped route, every ablation and the drift rows, and says which command wrote it', () => {
    expect(committed.command).toBe('npm run bench:reprojection');
    expect(committed.rows.filter((r) => r.case === MOTION_CASE).map((r) => r.variant)).toEqual(expect.arrayContaining(['sparse ¼, reprojected (shipped)', 'ablation: rays through pixel centres', 'ablation: clip γ 1.25']));
    expect(committed.rows.filter((r) => r.case === DRIFT_CASE).map((r) => r.variant)).toEqual(expect.arrayContaining(['sparse ¼, each layer reprojected with its own drift (shipped)',
      'ablation: count kept as the detail slides (driftPixels 1e6, earlier default)', 'ablation: count kept, τ 0.5 s', 'ablation: count kept, τ 8 s']));
    expect(committed.rows.filter((r) => r.case === WIND_ONLY_CASE).map((r) => r.variant)).toEqual(['sparse ¼ (shipped)', 'ablation: τ 8 s']);
  });

  it('holds the Catmull–Rom history the shipped Keys\' cubic replaced, worse on the motion path, as lesson 08 says', () => {
    const row = (v) => committed.rows.find((r) => r.case === MOTION_CASE && r.variant === v);
    const shipped = row('sparse ¼, reprojected (shipped)'), catmullRom = row('ablation: Catmull–Rom history (4×4, earlier default)');
    expect(catmullRom).toBeDefined();
    expect(shipped.relRmseL).toBeLessThan(catmullRom.relRmseL);
    const lesson = readFileSync(new URL('../lessons/08-temporal-reprojection/README.md', import.meta.url), 'utf8');
    const pct = (x) => (100 * x).toFixed(2);
    expect(lesson).toContain(`On this fixture's motion path Keys' cubic gives\n${pct(shipped.relRmseL)} % against Catmull–Rom's ${pct(catmullRom.relRmseL)} % (the ablation table)`);
  });

  it('agrees with the committed gate run (shipped rows equal), and fails on a changed or missing row', () => {
    const rows = evidence.tables[0].rows;
    const motion = rows.find((r) => r.case === MOTION_CASE && r.variant === 'sparse ¼, reprojected').relRmseL;
    const drift = rows.find((r) => r.case === DRIFT_CASE && r.variant.startsWith('sparse ¼')).relRmseLWithoutReferenceNoise;
    expect(staleAblationRows(committed, { motion, drift })).toBe(0);
    expect(staleAblationRows(committed, { motion: motion + 1e-4, drift })).toBe(1);
    expect(staleAblationRows(committed, { motion, drift: drift * 1.01 })).toBe(1);
    expect(staleAblationRows({ rows: [] }, { motion, drift })).toBe(2);
  });
});
