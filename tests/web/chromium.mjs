// chromium.mjs - what the browser tests and the browser benchmark share:
// a local server for the viewer's files and the streams, and Debian's
// Chromium started headless by puppeteer-core (WebGL through SwiftShader).
import { createServer } from 'node:http';
import { readFileSync, existsSync } from 'node:fs';
import { extname, resolve } from 'node:path';
import puppeteer from 'puppeteer-core';

export const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
const types = { '.html': 'text/html', '.mjs': 'text/javascript', '.js': 'text/javascript',
                '.wasm': 'application/wasm', '.sgi': 'application/octet-stream', '.png': 'image/png' };

// /web/...: WEBDIR's files; /file/NAME?slow=B/MS: files.get(NAME), B bytes
// at a time, MS ms apart.  Resolves to the server, its address in .base.
export async function serve(webdir, files) {
    const root = resolve(webdir);
    const server = createServer(async (req, res) => {
        const url = new URL(req.url, 'http://x');
        if (url.pathname.startsWith('/file/')) {
            const data = files.get(url.pathname.slice(6));
            if (!data)
                return res.writeHead(404).end();
            res.writeHead(200, { 'Content-Type': types['.sgi'], 'Content-Length': data.length });
            const [b, ms] = (url.searchParams.get('slow') || `${data.length}/0`).split('/').map(Number);
            for (let i = 0; i < data.length; i += b) {
                res.write(data.subarray(i, i + b));
                if (ms)
                    await sleep(ms);
            }
            return res.end();
        }
        const path = resolve(root, '.' + decodeURIComponent(url.pathname.replace(/^\/web/, '')));
        if (!path.startsWith(root) || !existsSync(path))
            return res.writeHead(404).end();
        res.writeHead(200, { 'Content-Type': types[extname(path)] || 'application/octet-stream' });
        res.end(readFileSync(path));
    });
    await new Promise((r) => server.listen(0, '127.0.0.1', r));
    server.base = `http://127.0.0.1:${server.address().port}`;
    return server;
}

// $CHROMIUM, else Debian's
export function launch() {
    return puppeteer.launch({
        executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
        headless: true,
        args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
    });
}
