// The render CLI's bad-input contract: exit code 2, one message per offending field path, nothing written.
// (Validation runs before any browser starts, so this needs no GPU.)
import { describe, it, expect } from 'vitest';
import { spawnSync } from 'node:child_process';
import { mkdtempSync, writeFileSync, existsSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';

const CLI = new URL('../validation/render-cli.js', import.meta.url).pathname;
const run = (...args) => spawnSync(process.execPath, [CLI, ...args], { encoding: 'utf8' });

describe('render CLI bad input', () => {
  const dir = mkdtempSync(join(tmpdir(), 'cli-'));
  const good = JSON.parse(readFileSync(new URL('../validation/fixtures/layer-below.json', import.meta.url), 'utf8'));

  it('names each offending field and writes nothing', () => {
    const bad = structuredClone(good);
    bad.camera.width = 64.5; bad.sun.directionToSun = [0, 0, 0]; bad.medium.betaS = -1;
    bad.medium.density.boundsMax[2] = 500;
    const file = join(dir, 'bad.json'); writeFileSync(file, JSON.stringify(bad));
    const out = join(dir, 'out-bad');
    const r = run(file, '--out', out);
    expect(r.status).toBe(2);
    for (const path of ['camera.width:', 'sun.directionToSun:', 'medium.betaS:', 'medium.density.boundsMax[2]:']) expect(r.stderr).toContain(path);
    expect(existsSync(out)).toBe(false);
  });

  it('a missing grid file is a field error too', () => {
    const c = JSON.parse(readFileSync(new URL('../validation/fixtures/blob.json', import.meta.url), 'utf8'));
    const file = join(dir, 'nogrid.json'); writeFileSync(file, JSON.stringify(c));   // blob32.f32 is not next to it
    const r = run(file, '--out', join(dir, 'o2'));
    expect(r.status).toBe(2);
    expect(r.stderr).toContain('medium.density.file:');
    expect(existsSync(join(dir, 'o2'))).toBe(false);
  });

  it('unreadable JSON and missing arguments exit 2 with a usage line', () => {
    const file = join(dir, 'broken.json'); writeFileSync(file, '{ not json');
    expect(run(file, '--out', join(dir, 'o3')).status).toBe(2);
    const r = run(file);
    expect(r.status).toBe(2);
    expect(r.stderr).toContain('--out');
  });
});
