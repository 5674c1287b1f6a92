// Serve the built docs site (site/dist) on 127.0.0.1 with vite's preview
// server. `npm start` builds first, then runs this file.
//
//   PORT=8080 node site/serve.js [--dir site/dist]
//   import { serveSite } from './site/serve.js'; const s = await serveSite({ port: 0 }); ... await s.close();

import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';
import { preview } from 'vite';

const SITE_DIR = path.dirname(fileURLToPath(import.meta.url));

/**
 * @param {{ distDir?: string, host?: string, port?: number, strictPort?: boolean }} [options]
 * @returns {Promise<{ url: string, server: import('vite').PreviewServer, close: () => Promise<void> }>}
 */
export async function serveSite({ distDir = path.join(SITE_DIR, 'dist'), host = '127.0.0.1', port = 5173, strictPort = false } = {}) {
	const dir = path.resolve(distDir);
	if (!fs.existsSync(path.join(dir, 'index.html'))) {
		throw new Error(`serve-site: ${dir}/index.html not found; run \`npm run build:site\` first`);
	}
	const server = await preview({
		root: path.dirname(dir),
		configFile: false,
		logLevel: 'warn',
		// Multi-page static site: missing files must 404, not fall back to index.html.
		appType: 'mpa',
		build: { outDir: path.basename(dir) },
		preview: { host, port, strictPort, open: false },
	});
	const addr = server.httpServer.address();
	const actualPort = addr && typeof addr === 'object' ? addr.port : port;
	const url = (server.resolvedUrls && server.resolvedUrls.local && server.resolvedUrls.local[0]) || `http://${host}:${actualPort}/`;
	return {
		url,
		server,
		close: async () => {
			const s = server.httpServer;
			if (s && typeof s.closeAllConnections === 'function') s.closeAllConnections();
			await server.close();
		},
	};
}

if (process.argv[1] && import.meta.url === pathToFileURL(path.resolve(process.argv[1])).href) {
	const args = process.argv.slice(2);
	const i = args.indexOf('--dir');
	const distDir = i >= 0 ? path.resolve(args[i + 1]) : path.join(SITE_DIR, 'dist');
	const port = Number.parseInt(process.env.PORT ?? '', 10);
	try {
		const { url, close } = await serveSite({ distDir, port: Number.isFinite(port) ? port : 5173 });
		console.log(`Docs site: ${url}`);
		console.log('Lesson pages run their live examples with WebGPU; press Ctrl+C to stop.');
		const stop = () => { close().finally(() => process.exit(0)); };
		process.on('SIGINT', stop);
		process.on('SIGTERM', stop);
	} catch (e) {
		console.error(String(e && e.message || e));
		process.exitCode = 1;
	}
}
