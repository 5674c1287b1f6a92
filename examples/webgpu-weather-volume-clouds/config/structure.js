// Structural validation: the ajv-compiled JSON Schema (structure.generated.js, from schema.js), with
// each ajv error turned into the project's typed issue `{ path, code, message }`: a dotted path with
// array indices in brackets (`camera.position[1]`), a stable code (`required`, `not-finite`,
// `out-of-range`, `unknown-key`, …) and a message that starts with the path and says what the field
// must be. The `x-kind` annotation of the failing schema node decides the code.
import { validateConfig, validateParams } from './structure.generated.js';
import { schemaAt } from './schema.js';

/** @typedef {{ path: string, code: string, message: string }} ConfigIssue */

/** Human description of a value's type, safe for any input. */
export function describe(v) {
  if (v === null) return 'null';
  if (Array.isArray(v)) return `an array of length ${v.length}`;
  if (typeof v === 'number') {
    if (Number.isNaN(v)) return 'NaN';
    if (!Number.isFinite(v)) return v > 0 ? 'Infinity' : '-Infinity';
    return String(v);
  }
  if (typeof v === 'string') return v.length > 40 ? `a string of length ${v.length}` : JSON.stringify(v);
  if (typeof v === 'boolean') return String(v);
  return `a value of type ${typeof v}`;
}

export const enumList = (v, allowed) => `must be one of ${allowed.map((a) => JSON.stringify(a)).join(', ')}, got ${describe(v)}`;

/** Levenshtein distance, for did-you-mean. */
function distance(a, b) {
  const d = Array.from({ length: b.length + 1 }, (_, j) => j);
  for (let i = 1; i <= a.length; i++) {
    let prev = d[0]; d[0] = i;
    for (let j = 1; j <= b.length; j++) {
      const t = d[j];
      d[j] = Math.min(d[j] + 1, d[j - 1] + 1, prev + (a[i - 1].toLowerCase() === b[j - 1].toLowerCase() ? 0 : 1));
      prev = t;
    }
  }
  return d[b.length];
}

/** The allowed key closest to `key` (at most a third of its letters off), or null. */
export function didYouMean(key, allowed) {
  let best = null, bestD = Infinity;
  for (const a of allowed) { const dd = distance(key, a); if (dd < bestD) { best = a; bestD = dd; } }
  return best !== null && bestD <= Math.max(1, Math.floor(Math.max(key.length, best.length) / 3)) ? best : null;
}

/** What a field must be, in words, from its schema node. */
export function what(node) {
  if (!node) return 'a valid value';
  const why = node['x-why'] ?? '';
  switch (node['x-kind']) {
    case 'finite': return `a finite number${why}`;
    case 'nonNegative': return `a finite number >= 0${why}`;
    case 'positive': return `a finite number > 0${why}`;
    case 'positiveLength': return `a finite number > 0${why}`;
    case 'positiveInteger': return `a positive integer <= ${node.maximum}`;
    case 'integer': return node.maximum === undefined || node.maximum >= Number.MAX_SAFE_INTEGER ? `an integer >= ${node.minimum}` : `an integer in ${node.minimum}..${node.maximum}`;
    case 'interval':
      if (node.exclusiveMinimum !== undefined && node.exclusiveMaximum !== undefined) return `a finite number strictly between ${node.exclusiveMinimum} and ${node.exclusiveMaximum}${why}`;
      if (node.exclusiveMinimum !== undefined) return `a finite number in (${node.exclusiveMinimum}, ${node.maximum}]${why}`;
      return `a finite number in [${node.minimum}, ${node.maximum}]${why}`;
    case 'vector': case 'rgb': return node['x-what'];
    case 'enum': return node.enum ? `one of ${node.enum.map((a) => JSON.stringify(a)).join(', ')}${why}` : 'a string naming the kind';
    case 'layers': return `an array of 1..${node.maxItems} layer objects`;
    case 'path': return 'a non-empty string path';
    default:
      if (node.type === 'boolean') return 'true or false';
      if (node.type === 'object') return node.properties ? `an object ({ ${Object.keys(node.properties).filter((k) => !k.startsWith('$')).join(', ')} })` : 'an object';
      return 'a valid value';
  }
}

const isNumberType = (node) => node.type === 'number' || node.type === 'integer';

/** Dotted path of an ajv instancePath, with indices in brackets where the parent is an array. */
function dottedPath(data, instancePath) {
  let out = '', cur = data;
  for (const raw of instancePath.split('/').slice(1)) {
    const seg = raw.replace(/~1/g, '/').replace(/~0/g, '~');
    out = Array.isArray(cur) ? `${out}[${seg}]` : out ? `${out}.${seg}` : seg;
    cur = cur == null ? undefined : cur[seg];
  }
  return out;
}
const valueAt = (data, instancePath) => instancePath.split('/').slice(1).reduce((o, s) => (o == null ? undefined : o[s.replace(/~1/g, '/').replace(/~0/g, '~')]), data);
const join = (base, key) => (base ? `${base}.${key}` : key);
const parentPath = (schemaPath) => schemaPath.slice(0, schemaPath.lastIndexOf('/'));

/** Code of a range failure (minimum / maximum / exclusive*), by the field's kind. */
function rangeCode(node, v) {
  switch (node['x-kind']) {
    case 'nonNegative': case 'rgb': return 'negative';
    case 'positive': return 'not-positive';
    case 'positiveLength': return v < 0 ? 'negative' : 'not-positive';
    case 'positiveInteger': return v < 1 ? 'not-positive-integer' : 'out-of-range';
    case 'integer': return v < 0 && node.minimum === 0 ? 'negative' : 'out-of-range';
    default: return 'out-of-range';
  }
}

/** Code of a type failure, by what the field expects and what it got. */
function typeCode(node, v) {
  if (node['x-kind'] === 'enum') return 'bad-enum';
  const types = [].concat(node.type);
  if (types.includes('number') || types.includes('integer')) {
    if (typeof v !== 'number') return 'not-number';
    if (!Number.isFinite(v)) return 'not-finite';
    return node['x-kind'] === 'positiveInteger' ? 'not-positive-integer' : 'not-integer';
  }
  if (types.includes('object')) return 'not-object';
  if (types.includes('array')) return 'not-array';
  if (types.includes('boolean')) return 'not-boolean';
  return 'not-string';
}

/**
 * @param {unknown} data parsed config or params
 * @param {'config' | 'params'} kind
 * @returns {ConfigIssue[]} in schema order, at most one per (path, code)
 */
export function checkStructure(data, kind) {
  const validate = kind === 'params' ? validateParams : validateConfig;
  if (validate(data)) return [];
  const issues = [], seen = new Set();
  const add = (path, code, text) => {
    const key = `${path}#${code}`;
    if (seen.has(key)) return;
    seen.add(key);
    issues.push({ path, code, message: `${path || '(config)'}: ${text}` });
  };
  for (const e of validate.errors) {
    const path = dottedPath(data, e.instancePath), v = valueAt(data, e.instancePath);
    const node = schemaAt(parentPath(e.schemaPath), kind, e.instancePath);
    switch (e.keyword) {
      case 'required': {
        const key = e.params.missingProperty;
        let owner = node;
        if (owner && !owner.properties) owner = schemaAt(parentPath(parentPath(e.schemaPath)), kind, e.instancePath);   // if/then: the layer node
        const field = owner?.properties?.[key];
        if (key === 'kind' && field) add(join(path, key), 'required', `is required and must be one of ${kindsOf(owner).map((a) => JSON.stringify(a)).join(', ')}`);
        else add(join(path, key), 'required', `is required and must be ${what(field)}`);
        break;
      }
      case 'additionalProperties': {
        const key = e.params.additionalProperty, allowed = Object.keys(node?.properties ?? {}).filter((k) => !k.startsWith('$'));
        const guess = didYouMean(key, allowed);
        add(join(path, key), 'unknown-key', `unknown key "${key}"${guess ? ` (did you mean "${guess}"?)` : ''}; allowed: ${allowed.join(', ')}`);
        break;
      }
      case 'type':
        if (path === '' && kind === 'config') add('', 'not-object', `the config must be a JSON object with camera, sun and medium, got ${describe(v)}`);
        else if (path === '') add('', 'not-object', `the params must be an object ({ sun, medium, lighting, shadow, quality, march, debug }), got ${describe(v)}`);
        else if (node?.['x-kind'] === 'enum') add(path, 'bad-enum', node.enum ? enumList(v, node.enum) : enumList(v, kindsOf(schemaAt(parentPath(parentPath(parentPath(e.schemaPath))), kind, e.instancePath))));
        else add(path, typeCode(node ?? {}, v), `must be ${what(node)}, got ${describe(v)}`);
        break;
      case 'minimum': case 'maximum': case 'exclusiveMinimum': case 'exclusiveMaximum':
        add(path, rangeCode(node ?? {}, v), `must be ${what(node)}, got ${describe(v)}`);
        break;
      case 'minItems': case 'maxItems':
        add(path, 'bad-length', `must be ${what(node)}${node?.['x-kind'] === 'layers' ? ' (one per weather-map channel at most)' : ''}, got ${describe(v)}`);
        break;
      case 'enum':
        add(path, 'bad-enum', `${enumList(v, node.enum)}${node['x-why'] ?? ''}`);
        break;
      case 'discriminator': {
        const kinds = kindsOf(node);
        const tag = valueAt(data, e.instancePath)?.kind;
        if (e.params.error === 'tag' && tag === undefined) add(join(path, 'kind'), 'required', `is required and must be one of ${kinds.map((a) => JSON.stringify(a)).join(', ')}`);
        else add(join(path, 'kind'), 'bad-enum', enumList(tag, kinds));
        break;
      }
      default:
        // oneOf / if / const bookkeeping of the discriminated unions: the errors above say it.
        if (!['oneOf', 'if', 'const', 'anyOf', 'false schema'].includes(e.keyword)) add(path, 'invalid', `${e.message}`);
    }
  }
  return issues;
}

/** Kind names of a discriminated union node. */
function kindsOf(node) {
  return (node?.oneOf ?? []).map((b) => b.properties?.kind?.const).filter(Boolean);
}
