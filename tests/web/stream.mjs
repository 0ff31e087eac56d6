// stream.mjs WASM STREAM CHUNK - decodeStream (web/sgi.mjs) fed the stream in
// pieces of CHUNK bytes, as fetch delivers a slow download: one line per
// picture it hands out ("layer BYTES PARTS CHECKSUM..."), then the checks
// that each picture is the decode of its prefix, that one came at every
// layer's end, and that the last is the whole file's ("ok" or what failed).
import { readFileSync } from 'node:fs';
import { loadDecoder, decodeStream } from '../../web/sgi.mjs';

const [wasm, stream, chunk] = process.argv.slice(2);
const sgi = await loadDecoder(readFileSync(wasm));
const file = new Uint8Array(readFileSync(stream));
const sums = (r) => r.parts.map((p) => p.checksum.toString(16).padStart(8, '0')).join(' ');
async function* pieces() {
    for (let i = 0; i < file.length; i += +chunk)
        yield file.subarray(i, i + +chunk);
}
const seen = [];
const last = await decodeStream(sgi, pieces(), (r, bytes) => {
    seen.push({ r, bytes });
    console.log(`layer ${bytes} ${r.parts.length} ${sums(r)}`);
}, { checksum: true });
const fail = [];
const ends = sgi.layerEnds(file);
if (seen.length !== ends.length)
    fail.push(`${seen.length} pictures for ${ends.length} layer ends`);
seen.forEach(({ r, bytes }, i) => {
    if (bytes !== ends[i])
        fail.push(`picture ${i} at ${bytes} bytes, layer end ${ends[i]}`);
    if (sums(r) !== sums(sgi.decode(file.subarray(0, bytes), { checksum: true })))
        fail.push(`picture ${i} is not the decode of its prefix`);
});
if (sums(last) !== sums(sgi.decode(file, { checksum: true })) || last.status !== 0 || seen.at(-1).bytes !== file.length)
    fail.push('the last picture is not the whole file\'s');
console.log(fail.length ? `FAIL ${fail.join('; ')}` : 'ok');
