// Upgrade tripwire: three must be r185, and every three symbol the library, lessons and harness
// import must be exported by the public entry points (no three/src internals).
import { describe, it, expect } from 'vitest';
import { readFileSync, readdirSync, statSync } from 'node:fs';
import { join, relative } from 'node:path';
import * as THREE_WEBGPU from 'three/webgpu';
import * as TSL from 'three/tsl';

const ROOT = new URL('..', import.meta.url).pathname;
const SCAN = ['examples/webgpu-weather-volume-clouds', 'lessons', 'validation'];

function jsFiles(dir) {
  const out = [];
  for (const name of readdirSync(dir)) {
    const p = join(dir, name);
    if (statSync(p).isDirectory()) out.push(...jsFiles(p));
    else if (/\.m?js$/.test(name)) out.push(p);
  }
  return out;
}

const files = SCAN.flatMap((d) => { try { return jsFiles(join(ROOT, d)); } catch { return []; } });
const importsOf = (src) => [...src.matchAll(/import\s*\{([^}]*)\}\s*from\s*['"]([^'"]+)['"]/g)]
  .map((m) => ({ names: m[1].split(',').map((s) => s.trim().split(/\s+as\s+/)[0]).filter(Boolean), from: m[2] }));

describe('three r185 public API', () => {
  it('REVISION is 185', () => { expect(THREE_WEBGPU.REVISION).toBe('185'); });

  it('no file imports three internals', () => {
    const bad = files.filter((f) => /from\s*['"]three\/src\//.test(readFileSync(f, 'utf8'))).map((f) => relative(ROOT, f));
    expect(bad).toEqual([]);
  });

  it('every imported three/webgpu and three/tsl symbol exists', () => {
    const missing = [];
    let count = 0;
    for (const f of files) for (const { names, from } of importsOf(readFileSync(f, 'utf8'))) {
      const mod = from === 'three/webgpu' ? THREE_WEBGPU : from === 'three/tsl' ? TSL : null;
      if (!mod) continue;
      for (const n of names) { count++; if (!(n in mod)) missing.push(`${relative(ROOT, f)}: ${n} from ${from}`); }
    }
    expect(missing).toEqual([]);
    expect(count).toBeGreaterThan(40);
  });

  it('the symbols the design depends on are there', () => {
    for (const n of ['WebGPURenderer', 'RenderPipeline', 'StorageTexture', 'Storage3DTexture', 'TempNode', 'NodeUpdateType']) expect(THREE_WEBGPU[n], n).toBeTruthy();
    for (const n of ['Fn', 'pass', 'mrt', 'renderOutput', 'storageTexture', 'storageTexture3D', 'textureStore', 'texture3D', 'textureLoad']) expect(TSL[n], n).toBeTruthy();
  });
});
