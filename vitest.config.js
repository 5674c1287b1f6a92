// Unit tests only (browser gates run through validation/run-gates.js). Generous timeouts: the machine
// has two cores and the property tests share them.
import { defineConfig } from 'vitest/config';

export default defineConfig({ test: { include: ['test/**/*.test.js'], testTimeout: 60000 } });
