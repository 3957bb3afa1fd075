#!/usr/bin/env node
// A tiny static server for the demo page (node:http, no dependencies).
//
//   node scripts/serve.mjs            # PORT from the environment, else 8080,
//                                     # else any free port
//
//   /              -> www/
//   /pkg/          -> pkg/            (the built npm package)
//   /vendor/three/ -> node_modules/three (for www/examples/three.html)
//   /fixtures/     -> tests/fixtures/ (the test meshes, read-only)
//
// Listens on 127.0.0.1 only. Also usable in-process:
//   const { url, close } = await startServer({ port: 0 });

import { createReadStream } from 'node:fs';
import { stat } from 'node:fs/promises';
import { createServer } from 'node:http';
import { dirname, extname, join, normalize, sep } from 'node:path';
import { fileURLToPath } from 'node:url';

const ROOT = join(dirname(fileURLToPath(import.meta.url)), '..');

export const MOUNTS = [
  ['/pkg/', join(ROOT, 'pkg')],
  ['/fixtures/', join(ROOT, 'tests', 'fixtures')],
  // three.js from npm, for www/examples/three.html.
  ['/vendor/three/', join(ROOT, 'node_modules', 'three')],
  ['/', join(ROOT, 'www')],
];

export const MIME = {
  '.html': 'text/html; charset=utf-8',
  '.js': 'text/javascript; charset=utf-8',
  '.mjs': 'text/javascript; charset=utf-8',
  '.css': 'text/css; charset=utf-8',
  '.json': 'application/json; charset=utf-8',
  '.map': 'application/json; charset=utf-8',
  '.wasm': 'application/wasm',
  '.ts': 'text/plain; charset=utf-8',
  '.md': 'text/markdown; charset=utf-8',
  '.txt': 'text/plain; charset=utf-8',
  '.svg': 'image/svg+xml',
  '.png': 'image/png',
  '.jpg': 'image/jpeg',
  '.ico': 'image/x-icon',
  '.glb': 'model/gltf-binary',
  '.gltf': 'model/gltf+json',
};

/** Maps a URL path to a file path inside one of the mounts, or null. */
export function resolvePath(urlPath) {
  let decoded;
  try {
    decoded = decodeURIComponent(urlPath.split('?')[0].split('#')[0]);
  } catch {
    return null;
  }
  if (decoded.includes('\0')) return null;
  for (const [prefix, dir] of MOUNTS) {
    if (!decoded.startsWith(prefix) && decoded !== prefix.slice(0, -1)) continue;
    const rest = decoded.slice(prefix.length);
    const file = normalize(join(dir, rest));
    if (file !== dir && !file.startsWith(dir + sep)) return null; // ../ escape
    return file;
  }
  return null;
}

function send(res, status, text, extra = {}) {
  res.writeHead(status, { 'content-type': 'text/plain; charset=utf-8', ...extra });
  res.end(text);
}

async function handle(req, res) {
  if (req.method !== 'GET' && req.method !== 'HEAD') {
    return send(res, 405, 'method not allowed\n', { allow: 'GET, HEAD' });
  }
  const url = new URL(req.url, 'http://localhost');
  // /pkg and /fixtures without the slash: redirect, so relative URLs work.
  for (const [prefix] of MOUNTS) {
    if (prefix !== '/' && url.pathname === prefix.slice(0, -1)) {
      res.writeHead(301, { location: prefix });
      return res.end();
    }
  }
  let file = resolvePath(url.pathname);
  if (!file) return send(res, 400, 'bad path\n');
  let info;
  try {
    info = await stat(file);
    if (info.isDirectory()) {
      if (!url.pathname.endsWith('/')) {
        res.writeHead(301, { location: url.pathname + '/' + url.search });
        return res.end();
      }
      file = join(file, 'index.html');
      info = await stat(file);
    }
  } catch {
    return send(res, 404, `not found: ${url.pathname}\n`);
  }
  if (!info.isFile()) return send(res, 404, `not found: ${url.pathname}\n`);
  res.writeHead(200, {
    'content-type': MIME[extname(file).toLowerCase()] ?? 'application/octet-stream',
    'content-length': info.size,
    'cache-control': 'no-store',
    'x-content-type-options': 'nosniff',
  });
  if (req.method === 'HEAD') return res.end();
  createReadStream(file)
    .on('error', () => res.destroy())
    .pipe(res);
}

function listen(server, port, host) {
  return new Promise((resolve, reject) => {
    const onError = (err) => {
      server.off('listening', onListening);
      reject(err);
    };
    const onListening = () => {
      server.off('error', onError);
      resolve();
    };
    server.once('error', onError);
    server.once('listening', onListening);
    server.listen(port, host);
  });
}

/**
 * Starts the server. `port` 0 picks a free port; a busy port falls back to a
 * free one unless `strictPort`. Resolves to { server, port, url, close }.
 */
export async function startServer({ port = 8080, host = '127.0.0.1', strictPort = false } = {}) {
  const server = createServer((req, res) => {
    handle(req, res).catch((err) => {
      if (!res.headersSent) send(res, 500, `internal error: ${err.message}\n`);
      else res.destroy();
    });
  });
  try {
    await listen(server, port, host);
  } catch (err) {
    if (err.code !== 'EADDRINUSE' || strictPort || port === 0) throw err;
    console.warn(`[serve] port ${port} is busy; using a free port instead`);
    await listen(server, 0, host);
  }
  const actual = server.address().port;
  const url = `http://${host}:${actual}/`;
  const close = () => new Promise((resolve) => {
    server.closeAllConnections?.();
    server.close(() => resolve());
  });
  return { server, port: actual, url, close };
}

async function main() {
  const envPort = process.env.PORT;
  const port = envPort !== undefined && envPort !== '' ? Number(envPort) : 8080;
  if (!Number.isInteger(port) || port < 0 || port > 65535) {
    console.error(`[serve] PORT must be a port number, got ${JSON.stringify(envPort)}`);
    process.exit(2);
  }
  const { url, close } = await startServer({ port });
  console.log(`[serve] serving www/ and pkg/ at ${url}  (Ctrl+C to stop)`);
  const stop = () => close().then(() => process.exit(0));
  process.on('SIGINT', stop);
  process.on('SIGTERM', stop);
}

if (process.argv[1] && fileURLToPath(import.meta.url) === process.argv[1]) {
  main().catch((err) => {
    console.error(`[serve] ${err.message}`);
    process.exit(1);
  });
}
