// File paths in configs: resolved against the config's folder, by hand so the module stays browser-safe.

/**
 * Joins a relative file onto a base directory and collapses `.`/`..` segments, by hand so this
 * module stays browser-safe.
 */
export function resolveRelativePath(baseDir, file) {
  if (file.startsWith('/') || /^[A-Za-z]:[\\/]/.test(file)) return file;
  const joined = `${baseDir.replace(/\/+$/, '')}/${file}`, absolute = joined.startsWith('/'), out = [];
  for (const seg of joined.split('/')) {
    if (seg === '' || seg === '.') continue;
    if (seg === '..') { if (out.length > 0 && out[out.length - 1] !== '..') out.pop(); else if (!absolute) out.push('..'); continue; }
    out.push(seg);
  }
  const body = out.join('/');
  return absolute ? `/${body}` : body || '.';
}

/** A non-empty path, resolved against `baseDir` when given; null (and an error) when empty. */
export function filePath(R, file, path, baseDir) {
  if (file.length === 0) { R.error(path, 'empty', 'must be a non-empty string path'); return null; }
  return typeof baseDir === 'string' && baseDir.length > 0 ? resolveRelativePath(baseDir, file) : file;
}

