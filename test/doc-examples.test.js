// The JSON examples of references/render-config.md validate as they are written: the whole config,
// and the weather density block placed in it (a reader copies them; the first once had its up vector
// along the view direction, which the validator refuses).
import { describe, it, expect } from 'vitest';
import { readFileSync } from 'node:fs';
import { join, dirname } from 'node:path';
import { fileURLToPath } from 'node:url';
import { validateCloudConfig } from '../examples/webgpu-weather-volume-clouds/config/index.js';

const ROOT = join(dirname(fileURLToPath(import.meta.url)), '..');
const blocks = [...readFileSync(join(ROOT, 'references', 'render-config.md'), 'utf8').matchAll(/```json\n([\s\S]*?)```/g)].map((m) => JSON.parse(m[1]));
const check = (raw) => validateCloudConfig(raw, { baseDir: join(ROOT, 'validation', 'fixtures') });

describe('references/render-config.md examples', () => {
  it('has the config example and the weather density example', () => {
    expect(blocks.length).toBe(2);
    expect(blocks[0].camera).toBeTruthy();
    expect(blocks[1].kind).toBe('weather');
  });
  it('the config example validates', () => {
    const r = check(blocks[0]);
    expect(r.errors).toEqual([]);
    expect(r.ok).toBe(true);
  });
  it('the weather density example validates inside it', () => {
    const r = check({ ...blocks[0], medium: { ...blocks[0].medium, density: blocks[1] } });
    expect(r.errors).toEqual([]);
    expect(r.ok).toBe(true);
  });
  it('the earlier example (up along the view direction) is refused, naming camera.up', () => {
    const r = check({ ...blocks[0], camera: { ...blocks[0].camera, up: [0, 0, 1] } });
    expect(r.ok).toBe(false);
    expect(r.errors.map((e) => e.path)).toContain('camera.up');
  });
});
