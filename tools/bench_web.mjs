// bench_web.mjs WASM STREAM RUNS - the WebAssembly decoder's time on one
// stream under Node (V8, Chromium's JavaScript engine): RUNS decodes of the
// whole file through web/sgi.mjs after 10 to warm up: the samples alone
// (mesh: false, copy: false), then as SGILoader calls it (positions,
// triangles and normals computed in the module's memory).  Prints
// "MEDIAN BEST MESH-MEDIAN MESH-BEST" (ms).
import { readFileSync } from 'node:fs';
import { loadDecoder } from '../web/sgi.mjs';

const [wasm, stream, runs] = process.argv.slice(2);
const sgi = await loadDecoder(readFileSync(wasm));
const bytes = new Uint8Array(readFileSync(stream));
// the median and best of RUNS decodes with these options, after 10
function time(options) {
    const t = [];
    for (let r = 0; r < 10 + +runs; r++) {
        const t0 = performance.now();
        const out = sgi.decode(bytes, options);
        if (r >= 10)
            t.push(performance.now() - t0);
        if (out.status !== 0)
            throw new Error(out.message);
    }
    t.sort((a, b) => a - b);
    return `${t[t.length >> 1].toFixed(2)} ${t[0].toFixed(2)}`;
}
console.log(`${time({ mesh: false, copy: false })} ${time({ copy: false })}`);
