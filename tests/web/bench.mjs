// bench.mjs WEBDIR RUNS STREAM... - the WebAssembly decoder in headless
// Chromium (part of `make bench`, tools/bench_web.sh):
//   decode FILE MEDIAN BEST MESH-MEDIAN MESH-BEST
//                             RUNS decodes of the whole file through
//                             web/sgi.mjs in a page, after 10 to warm up (ms):
//                             the samples alone (mesh: false), then with
//                             positions, triangles and normals in the
//                             module's memory, as SGILoader asks for them
//   first FILE GEOM DRAWN     the viewer, the file sent whole: from its first
//                             byte to the first geometry (decoded, normals
//                             computed), and to its picture drawn (ms; the
//                             drawing is Chromium's software WebGL here)
//   first-slow FILE GEOM DRAWN  the same over a 100 KB/s link (1 KB each 10 ms)
import { readFileSync } from 'node:fs';
import { basename } from 'node:path';
import { serve, launch } from './chromium.mjs';

const [webdir, runs, ...streams] = process.argv.slice(2);
const files = new Map();
const server = await serve(webdir, files), browser = await launch();
const page = await browser.newPage();
await page.goto(`${server.base}/web/viewer.html`);
for (const f of streams) {
    const name = basename(f);
    files.set(name, readFileSync(f));
    const times = await page.evaluate(async (url, n) => {
        const sgi = await import('/web/sgi.mjs');
        const d = await sgi.loadDecoder('/web/sgi.wasm');
        const bytes = new Uint8Array(await (await fetch(url)).arrayBuffer());
        const time = (options) => {
            const t = [];
            for (let r = 0; r < 10 + n; r++) {
                const t0 = performance.now(), out = d.decode(bytes, options);
                if (r >= 10)
                    t.push(performance.now() - t0);
                if (out.status !== 0)
                    throw new Error(out.message);
            }
            t.sort((a, b) => a - b);
            return [t[t.length >> 1], t[0]];
        };
        return [...time({ mesh: false, copy: false }), ...time({ copy: false })];
    }, `/file/${name}`, +runs);
    console.log(`decode ${f} ${times.map((t) => t.toFixed(2)).join(' ')}`);
    for (const [what, slow] of [['first', ''], ['first-slow', '%3Fslow%3D1000%2F10']]) {
        const p = await browser.newPage();
        await p.setViewport({ width: 512, height: 512 });
        await p.goto(`${server.base}/web/viewer.html?src=${server.base}/file/${name}${slow}`);
        await p.waitForFunction(() => window.sgiViewer.done, { timeout: 60000 });
        const [shown, drawn] = await p.evaluate(() => [window.sgiViewer.layers[0].shown - window.sgiViewer.firstByte,
                                                       window.sgiViewer.layers[0].at - window.sgiViewer.firstByte]);
        console.log(`${what} ${f} ${shown.toFixed(1)} ${drawn.toFixed(1)}`);
        await p.close();
    }
}
await browser.close();
server.close();
