// The README's quickstart is the quickstart page's code, line for line, and stays ≤ 15 lines.
import { describe, it, expect } from 'vitest';
import { readFileSync } from 'node:fs';

const README = readFileSync(new URL('../README.md', import.meta.url), 'utf8');
const PAGE = readFileSync(new URL('../examples/quickstart/main.js', import.meta.url), 'utf8');

/** The lines of the README's quickstart code block (the ```js block after "## Quickstart"). */
function readmeBlock() {
  const section = README.slice(README.indexOf('## Quickstart'));
  const m = /```js\n([\s\S]*?)```/.exec(section);
  return m[1].split('\n').filter((l) => l.trim() !== '');
}

describe('README quickstart', () => {
  it('its code lines are the page\'s #region quickstart, and its imports are the page\'s', () => {
    const lines = readmeBlock();
    const region = PAGE.slice(PAGE.indexOf('// #region quickstart') + '// #region quickstart'.length, PAGE.indexOf('// #endregion')).split('\n').filter((l) => l.trim() !== '');
    const imports = lines.filter((l) => l.startsWith('import '));
    expect(lines.filter((l) => !l.startsWith('import '))).toEqual(region);
    for (const l of imports) expect(PAGE).toContain(l);
    expect(lines.length).toBeLessThanOrEqual(15);
  });
});
