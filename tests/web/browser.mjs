// browser.mjs WEBDIR CASE... - the viewer (web/viewer.html) in headless
// Chromium, driven by puppeteer-core; WebGL through its software renderer.
// WEBDIR is `make web`'s output with three.js in it (make web-three).  A
// case is NAME=FILE.sgi[,option...]; the page is opened on that file and
// one line is printed per case:
//   NAME status STATUS layers N frames F1,F2,... sums C1,C2,... silhouette S [message M]
// where the sums are each part's checksum at the end and S the fraction of
// the picture the shape covers.  Options:
//   slow=B/MS   the file served B bytes at a time, MS ms apart
//   png=FILE    write the picture (the canvas, view=front) to FILE
//   html        FILE is an sgi-view page, opened from the disk (no server)
//   same=NAME   also print "NAME same P": the fraction of pixels that
//               differ from case NAME's picture
//   ref=FILE    also print "NAME iou I": the silhouettes' intersection over
//               union against sgi-render's picture FILE (black background)
import { createServer } from 'node:http';
import { readFileSync, writeFileSync, existsSync } from 'node:fs';
import { extname, resolve } from 'node:path';
import puppeteer from 'puppeteer-core';

const [webdir, ...cases] = process.argv.slice(2);
const SIZE = 512;
const types = { '.html': 'text/html', '.mjs': 'text/javascript', '.js': 'text/javascript',
                '.wasm': 'application/wasm', '.sgi': 'application/octet-stream', '.png': 'image/png' };
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

// /web/...: WEBDIR; /file/N?slow=B/MS: the stream of case N, throttled
const files = new Map();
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
    const path = resolve(webdir, '.' + decodeURIComponent(url.pathname.replace(/^\/web/, '')));
    if (!path.startsWith(resolve(webdir)) || !existsSync(path))
        return res.writeHead(404).end();
    res.writeHead(200, { 'Content-Type': types[extname(path)] || 'application/octet-stream' });
    res.end(readFileSync(path));
});
await new Promise((r) => server.listen(0, '127.0.0.1', r));
const base = `http://127.0.0.1:${server.address().port}`;

const browser = await puppeteer.launch({
    executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
    headless: true,
    args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
});

// the canvas's pixels, read in the page (preserveDrawingBuffer keeps them)
async function pixels(page) {
    return Buffer.from(await page.evaluate(() => {
        const c = document.querySelector('canvas'), d = document.createElement('canvas');
        d.width = c.width, d.height = c.height;
        const g = d.getContext('2d');
        g.drawImage(c, 0, 0);
        return Array.from(g.getImageData(0, 0, d.width, d.height).data);
    }));
}

// a PNG's pixels, decoded by the browser
async function pngPixels(page, file) {
    const url = 'data:image/png;base64,' + readFileSync(file).toString('base64');
    return Buffer.from(await page.evaluate(async (u, n) => {
        const img = new Image();
        img.src = u;
        await img.decode();
        const d = document.createElement('canvas');
        d.width = d.height = n;
        const g = d.getContext('2d');
        g.drawImage(img, 0, 0, n, n);
        return Array.from(g.getImageData(0, 0, n, n).data);
    }, url, SIZE));
}

const covered = (px, i) => px[i] + px[i + 1] + px[i + 2] > 24; // not the black background
const pictures = new Map();
let failed = 0;
for (const c of cases) {
    const [name, spec] = c.split(/=(.*)/s);
    const [file, ...opts] = spec.split(',');
    const opt = Object.fromEntries(opts.map((o) => (o.includes('=') ? o.split(/=(.*)/s).slice(0, 2) : [o, true])));
    const page = await browser.newPage();
    await page.setViewport({ width: SIZE, height: SIZE, deviceScaleFactor: 1 });
    const errors = [];
    page.on('pageerror', (e) => errors.push(e.message));
    let url;
    if (opt.html) {
        url = 'file://' + resolve(file) + '?checksum&view=front';
    } else {
        files.set(name, readFileSync(file));
        const slow = opt.slow ? `%3Fslow%3D${encodeURIComponent(opt.slow)}` : '';
        url = `${base}/web/viewer.html?checksum&view=front&src=${base}/file/${name}${slow}`;
    }
    await page.goto(url);
    try {
        await page.waitForFunction(() => window.sgiViewer && window.sgiViewer.done, { timeout: 30000 });
    } catch (e) {
        console.log(`${name} status timeout ${errors.join('; ')}`);
        failed++;
        await page.close();
        continue;
    }
    await sleep(300); // a few frames of the last geometry
    const s = await page.evaluate(() => ({
        ...window.sgiViewer, text: document.getElementById('status').textContent,
        cls: document.getElementById('status').className,
    }));
    const px = await pixels(page);
    pictures.set(name, px);
    let cover = 0;
    for (let i = 0; i < px.length; i += 4)
        cover += covered(px, i);
    const sums = s.final ? s.final.checksums.map((x) => (x >>> 0).toString(16).padStart(8, '0')).join(',') : '-';
    const status = s.error ? 'error' : s.final.status;
    console.log(`${name} status ${status} layers ${s.layers.length} frames ${s.layers.map((l) => l.frame).join(',') || '-'}` +
                ` sums ${sums} silhouette ${(cover / (px.length / 4)).toFixed(4)}` +
                ` class ${s.cls || '-'} message ${s.text}${errors.length ? ' pageerror ' + errors.join('; ') : ''}`);
    if (opt.png)
        await page.screenshot({ path: opt.png });
    if (opt.same) {
        const o = pictures.get(opt.same);
        let diff = 0;
        for (let i = 0; i < px.length; i += 4)
            diff += px[i] !== o[i] || px[i + 1] !== o[i + 1] || px[i + 2] !== o[i + 2];
        console.log(`${name} same ${(diff / (px.length / 4)).toFixed(5)}`);
    }
    if (opt.ref) {
        const r = await pngPixels(page, opt.ref);
        let both = 0, either = 0;
        for (let i = 0; i < px.length; i += 4) {
            const a = covered(px, i), b = covered(r, i);
            both += a && b, either += a || b;
        }
        console.log(`${name} iou ${(both / Math.max(either, 1)).toFixed(4)}`);
    }
    await page.close();
}
await browser.close();
server.close();
process.exit(failed ? 1 : 0);
