// pinned.mjs WASM CORPUS - the WebAssembly decoder (web/sgi.mjs) on every
// stream that tests/pinned.txt pins, at its finest level and at level 1,
// printed as sgi-decode --checksum prints the native decoder's: the lines
// must be tests/pinned.txt's, bit for bit (tests/web_tests.sh compares).
import { readFileSync, readdirSync } from 'node:fs';
import { loadDecoder } from '../../web/sgi.mjs';

const [wasm, corpus] = process.argv.slice(2);
const sgi = await loadDecoder(readFileSync(wasm));
const files = new Set(readFileSync('tests/pinned.txt', 'utf8').split('\n')
    .filter((l) => l && !l.startsWith('#')).map((l) => l.split(' ')[0]));
const hex = (x) => x.toString(16).padStart(8, '0');
for (const f of readdirSync(corpus).filter((n) => files.has(n)).sort()) {
    const bytes = readFileSync(`${corpus}/${f}`);
    for (const level of [undefined, 1]) {
        const r = sgi.decode(bytes, level === undefined ? { checksum: true } : { level, checksum: true });
        if (r.status !== 0) {
            console.log(`${f} does not decode: ${r.message}`);
            continue;
        }
        for (const p of r.parts) {
            const part = bytes[3] >= 4 ? `part ${p.part + 1} of ${p.parts} ` : '';
            console.log(`${f} ${part}grid ${p.grid} level ${p.level} checksum ${hex(p.checksum)}`);
        }
    }
}
