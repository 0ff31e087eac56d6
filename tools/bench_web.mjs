// bench_web.mjs WASM STREAM RUNS - the WebAssembly decoder's time on one
// stream under Node (V8, Chromium's JavaScript engine): RUNS decodes of the
// whole file through web/sgi.mjs, as a page calls it (the copy into the
// module's memory and the samples out included; the positions not).
// Prints "median MS best MS".
import { readFileSync } from 'node:fs';
import { loadDecoder } from '../web/sgi.mjs';

const [wasm, stream, runs] = process.argv.slice(2);
const sgi = await loadDecoder(readFileSync(wasm));
const bytes = new Uint8Array(readFileSync(stream));
const t = [];
for (let r = 0; r < +runs; r++) {
    const t0 = performance.now();
    const out = sgi.decode(bytes);
    t.push(performance.now() - t0);
    if (out.status !== 0)
        throw new Error(out.message);
}
t.sort((a, b) => a - b);
console.log(`median ${t[t.length >> 1].toFixed(2)} best ${t[0].toFixed(2)}`);
