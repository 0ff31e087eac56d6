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
import { readFileSync } from 'node:fs';
import { resolve } from 'node:path';
import { serve, launch, sleep } from './chromium.mjs';

const [webdir, ...cases] = process.argv.slice(2);
const SIZE = 512;
const files = new Map();
const server = await serve(webdir, files), base = server.base;
const browser = await launch();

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
