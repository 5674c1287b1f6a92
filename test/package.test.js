// The package as a user gets it: `npm pack` ships the library, README, SKILL.md and references/
// (not the validation evidence, lessons or tests); the tarball installs into an empty folder and
// `import('webgpu-volumetric-clouds')` works in Node with three as the app's own (peer) dependency.
import { describe, it, expect } from 'vitest';
import { mkdtempSync, writeFileSync, mkdirSync, symlinkSync, rmSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { spawnSync } from 'node:child_process';
import { fileURLToPath } from 'node:url';

const ROOT = fileURLToPath(new URL('..', import.meta.url));
const run = (cmd, args, cwd) => {
  const r = spawnSync(cmd, args, { cwd, encoding: 'utf8', env: { ...process.env, npm_config_update_notifier: 'false' } });
  if (r.status !== 0) throw new Error(`${cmd} ${args.join(' ')} failed (${r.status}):\n${r.stdout}\n${r.stderr}`);
  return r.stdout;
};

describe('npm package', () => {
  it('declares three as a 0.185.x peer (pinned exactly for the tests) and exports ".", "./config" and the schemas', () => {
    const pkg = JSON.parse(readFileSync(join(ROOT, 'package.json'), 'utf8'));
    expect(pkg.private).toBeUndefined();
    expect(pkg.peerDependencies).toEqual({ three: '0.185.x' });
    expect(pkg.devDependencies.three).toBe('0.185.0');
    expect(pkg.dependencies).toBeUndefined();
    expect(Object.keys(pkg.exports)).toEqual(expect.arrayContaining(['.', './config', './config.schema.json', './params.schema.json']));
  });

  it('packs, installs into an empty folder and imports in Node', () => {
    const tmp = mkdtempSync(join(tmpdir(), 'clouds-pack-'));
    try {
      const [packed] = JSON.parse(run('npm', ['pack', '--json', '--pack-destination', tmp], ROOT));
      const files = packed.files.map((f) => f.path);
      for (const f of ['README.md', 'SKILL.md', 'LICENSE', 'examples/webgpu-weather-volume-clouds/index.js', 'examples/webgpu-weather-volume-clouds/config/cloud-config.schema.json',
        'references/render-config.md']) expect(files).toContain(f);
      for (const bad of ['validation/', 'test/', 'site/', 'node_modules/']) expect(files.filter((f) => f.startsWith(bad))).toEqual([]);
      // lessons ship their text only (the README links to it); their examples need the repo's harness
      expect(files.filter((f) => f.startsWith('lessons/') && !/^lessons\/[^/]+\/README\.md$/.test(f))).toEqual([]);
      expect(files).toContain('lessons/01-beer-lambert/README.md');
      const app = join(tmp, 'app');
      mkdirSync(app);
      writeFileSync(join(app, 'package.json'), JSON.stringify({ name: 'app', private: true, type: 'module' }));
      // Peers are the app's: link the repo's pinned three instead of fetching it.
      run('npm', ['install', join(tmp, packed.filename), '--legacy-peer-deps', '--offline', '--no-audit', '--no-fund', '--no-package-lock'], app);
      symlinkSync(join(ROOT, 'node_modules', 'three'), join(app, 'node_modules', 'three'), 'dir');
      const probe = `
        const m = await import('webgpu-volumetric-clouds');
        const c = await import('webgpu-volumetric-clouds/config');
        const { PerspectiveCamera } = await import('three/webgpu');
        const sky = m.clouds(null, new PerspectiveCamera(60, 1, 1, 1e4));
        console.log(JSON.stringify({ clouds: typeof m.clouds, validateCloudConfig: typeof m.validateCloudConfig, presets: Object.keys(m.QUALITY_PRESETS),
          config: typeof c.validateCloudParams, over: typeof sky.over, quality: sky.params.quality }));`;
      const out = JSON.parse(run(process.execPath, ['--input-type=module', '-e', probe], app));
      expect(out).toEqual({ clouds: 'function', validateCloudConfig: 'function', presets: ['reference', 'ultra', 'high', 'default', 'reduced'], config: 'function', over: 'function', quality: 'default' });
    } finally {
      rmSync(tmp, { recursive: true, force: true });
    }
  }, 60000);
});
