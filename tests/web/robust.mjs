// robust.mjs WASM STREAM - the WebAssembly decoder on a good stream cut,
// damaged and padded: each prints one line "NAME STATUS PARTS MESSAGE"
// for tests/web_tests.sh to check, and a cut's last part matches the
// native decoder's decode of the same prefix (its checksum, printed).
import { readFileSync } from 'node:fs';
import { loadDecoder } from '../../web/sgi.mjs';

const [wasm, stream] = process.argv.slice(2);
const sgi = await loadDecoder(readFileSync(wasm));
const good = readFileSync(stream);
const show = (name, bytes) => {
    const r = sgi.decode(bytes, { checksum: true });
    const last = r.parts.length ? r.parts[r.parts.length - 1].checksum.toString(16).padStart(8, '0') : '-';
    console.log(`${name} ${r.status} ${r.parts.length} ${last} ${r.message}`);
};
show('whole', good);
show('half', good.subarray(0, good.length >> 1));
show('header-cut', good.subarray(0, 5));
show('empty', good.subarray(0, 0));
const bad = Uint8Array.from(good);
bad[good.length - 10] ^= 0x40;
show('flipped', bad);
const magic = Uint8Array.from(good);
magic[0] ^= 0xff;
show('magic', magic);
show('padded', Uint8Array.from([...good, 0, 0, 0]));
