// The config's JSON Schema: the committed files are what `npm run schema` generates, the editor
// schema (self-contained) accepts every shipped config and rejects a mistyped key, and the runtime
// validator (ajv-compiled) agrees with it.
import { describe, it, expect } from 'vitest';
import { readFileSync, readdirSync } from 'node:fs';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { schemaArtifacts, projectAjv } from '../validation/build-schema.js';
import { validateCloudConfig, CONFIG_SCHEMA, PARAMS_SCHEMA } from '../examples/webgpu-weather-volume-clouds/config/index.js';

const ROOT = fileURLToPath(new URL('..', import.meta.url));
const CONFIG_DIR = join(ROOT, 'examples', 'webgpu-weather-volume-clouds', 'config');

describe('config JSON Schema', () => {
  it('the committed schema files and compiled validator are what `npm run schema` generates', () => {
    for (const [name, text] of Object.entries(schemaArtifacts())) expect(readFileSync(join(CONFIG_DIR, name), 'utf8'), name).toBe(text);
  });

  it('the editor schema (self-contained, draft 2020-12) accepts every shipped config and rejects a mistyped key', () => {
    const ajv = projectAjv();
    const check = ajv.compile(CONFIG_SCHEMA), checkParams = ajv.compile(PARAMS_SCHEMA);
    const files = readdirSync(join(ROOT, 'validation', 'fixtures')).filter((f) => f.endsWith('.json')).map((f) => join(ROOT, 'validation', 'fixtures', f));
    for (const d of readdirSync(join(ROOT, 'lessons'))) for (const f of readdirSync(join(ROOT, 'lessons', d))) if (f.endsWith('.json') && f !== 'lesson.json') files.push(join(ROOT, 'lessons', d, f));
    expect(files.length).toBeGreaterThan(15);
    for (const f of files) {
      const raw = JSON.parse(readFileSync(f, 'utf8'));
      expect(check(raw), `${f}: ${JSON.stringify(check.errors)}`).toBe(true);
      expect(validateCloudConfig(raw, { baseDir: ROOT }).errors.filter((e) => e.code === 'unknown-key')).toEqual([]);
      const mistyped = { ...raw, shadows: { mode: 'map' } };
      expect(check(mistyped)).toBe(false);
      expect(validateCloudConfig(mistyped).errors.map((e) => e.code)).toContain('unknown-key');
    }
    expect(checkParams({ quality: 'high', shadow: { mode: 'map' } })).toBe(true);
    expect(checkParams({ camera: {} })).toBe(false);
  });
});
