// sgi.mjs - the sgi decoder in a web page or in Node: the C decoder of
// decoder/, unmodified, built for WebAssembly (`make web`), called on
// memory this module owns and lends it, as a device's firmware does.
// The .wasm uses WebAssembly SIMD (Chrome 91, Firefox 89, Safari 16.4,
// Node 16.4 and later).
//
//   import { loadDecoder } from './sgi.mjs';
//   const sgi = await loadDecoder(new URL('./sgi.wasm', import.meta.url));
//   const { parts, message } = sgi.decode(bytes);       // a Uint8Array
//   parts[0].positions // Float32Array, grid * grid xyz, NaN in a hole
//
// Every part of a file decodes in turn into the same buffer; a stream cut
// short decodes to what it holds (SGI_PARTIAL); a damaged one gives the
// parts before the damage, a negative status and the decoder's message.

// the decoder's statuses (include/sgi_decoder.h)
export const SGI_OK = 0;
export const SGI_NEED_MORE = 1;
export const SGI_PARTIAL = 2;
export const SGI_LEVEL_FINEST = 255;

// sgi_web_layout's fields, in web/sgi_web.c's order
const LAYOUT = ['stateBytes', 'imageBytes', 'infoBytes', 'imageSamples', 'imageGrid', 'imageLevel',
    'version', 'gridLog2', 'levels', 'layers', 'offsetBits', 'scaleBits', 'headerBytes',
    'payloadBytes', 'part', 'parts', 'maskBytes', 'layerBytes', 'layerLength'];

// Instantiate the decoder from `source`: a URL (or its string), a Response,
// the .wasm bytes (ArrayBuffer or typed array) or a WebAssembly.Module.
export async function loadDecoder(source) {
    let module;
    if (source instanceof WebAssembly.Module) {
        module = source;
    } else {
        let bytes = source;
        if (typeof source === 'string' || source instanceof URL)
            source = await fetch(source);
        if (typeof Response !== 'undefined' && source instanceof Response) {
            if (!source.ok)
                throw new Error(`sgi: the decoder could not be fetched (${source.status} ${source.url})`);
            bytes = await source.arrayBuffer();
        }
        module = await WebAssembly.compile(bytes);
    }
    return new SGIDecoder(await WebAssembly.instantiate(module, {}));
}

const align = (n, a) => Math.ceil(n / a) * a;
const bits = new DataView(new ArrayBuffer(4)); // a float's bit pattern to the float
const HEADER_MOST = 4096; // more than any header and part table

export class SGIDecoder {
    constructor(instance) {
        this.x = instance.exports;
        this.layout = {};
        LAYOUT.forEach((name, i) => { this.layout[name] = this.x.sgi_web_layout(i); });
        this.base = align(this.x.__heap_base.value, 16);
    }

    // memory of at least `bytes` past the heap's base, grown as needed
    reserve(bytes) {
        const need = this.base + bytes, have = this.x.memory.buffer.byteLength;
        if (need > have)
            this.x.memory.grow(Math.ceil((need - have) / 65536));
        return new DataView(this.x.memory.buffer);
    }

    // the decoder's one-line description of status code st
    message(st) {
        const mem = new Uint8Array(this.x.memory.buffer);
        let p = this.x.sgi_status_str(st), s = '';
        while (mem[p])
            s += String.fromCharCode(mem[p++]);
        return s;
    }

    // The header of the stream at the start of `bytes`: its fields, or
    // null with status when it has not arrived whole or is bad.
    header(bytes) {
        bytes = bytes.subarray(0, HEADER_MOST);
        const L = this.layout, info = this.base, data = align(info + L.infoBytes, 16);
        const view = this.reserve(data - this.base + bytes.length);
        new Uint8Array(this.x.memory.buffer, data, bytes.length).set(bytes);
        const st = this.x.sgi_read_header(data, bytes.length, info);
        if (st !== SGI_OK)
            return { status: st };
        const u8 = (o) => view.getUint8(info + o), u16 = (o) => view.getUint16(info + o, true);
        const u32 = (o) => view.getUint32(info + o, true);
        const f32 = (o) => { bits.setUint32(0, u32(o)); return bits.getFloat32(0); };
        const h = {
            status: st, version: u8(L.version), gridLog2: u8(L.gridLog2), levels: u8(L.levels),
            layers: u8(L.layers), part: u16(L.part), parts: u16(L.parts),
            offset: [f32(L.offsetBits), f32(L.offsetBits + 4), f32(L.offsetBits + 8)],
            scale: f32(L.scaleBits),
        };
        h.layersAt = u32(L.headerBytes) + u32(L.maskBytes);
        h.payload = u32(L.payloadBytes);
        h.bytes = h.layersAt + h.payload;
        h.grid = (1 << h.gridLog2) + 1;
        return h;
    }

    // Where each quality layer of each part of `bytes` ends (the offsets
    // of the file's cuts that decode to a whole layer), as far as the
    // layer tables in `bytes` tell.
    layerEnds(bytes) {
        const ends = [], L = this.layout;
        for (let pos = 0; pos < bytes.length;) {
            const h = this.header(bytes.subarray(pos));
            if (h.status !== SGI_OK)
                break;
            // the header() left its info at this.base; a layer table after it
            const info = this.base, layer = align(info + L.infoBytes, 16), data = layer + 64;
            let at = pos + h.layersAt, left = h.payload;
            for (let j = 0; j < h.layers; j++) {
                const n = Math.min(bytes.length - at, HEADER_MOST);
                if (n <= 0)
                    return ends;
                this.reserve(data - this.base + n);
                new Uint8Array(this.x.memory.buffer, data, n).set(bytes.subarray(at, at + n));
                if (this.x.sgi_read_layer(data, n, info, j, left, layer) !== SGI_OK)
                    return ends;
                const len = new DataView(this.x.memory.buffer).getUint32(layer + L.layerLength, true);
                at += len, left -= len;
                ends.push(at);
            }
            pos += h.bytes;
            if (h.part + 1 >= h.parts)
                break;
        }
        return ends;
    }

    // Decode every part of the file `bytes` (a Uint8Array, whole or a
    // prefix) at `level` (0 the coarsest; default the finest).  Returns
    // { status, message, parts }, each part { part, parts, grid, level,
    // holes (how many samples are in holes), samples (Int32Array),
    // positions (Float32Array, NaN in holes), index (Uint32Array: the
    // decoder's triangles, as sgi-decode forms them), normals (Float32Array,
    // each vertex's, from those triangles),
    // checksum (as sgi-decode --checksum prints it, with `checksum: true`) }.
    // With `copy: false`, positions, normals and index are views of this
    // decoder's memory, valid until its next call, and samples is null: a
    // page that copies them into its own buffers at once saves two copies.
    // With `mesh: false`, only the samples (as a shader that draws the
    // image itself wants them; with `copy: false` too, a view).
    decode(bytes, { level = SGI_LEVEL_FINEST, checksum = false, copy = true, mesh = true } = {}) {
        bytes = bytes instanceof Uint8Array ? bytes : new Uint8Array(bytes);
        // the parts' headers first: the buffer the largest needs
        const heads = [];
        for (let pos = 0; pos < bytes.length || heads.length === 0;) {
            const h = this.header(bytes.subarray(pos));
            if (h.status !== SGI_OK) {
                if (heads.length === 0)
                    return { status: h.status, message: this.message(h.status), parts: [] };
                break; // a part cut inside its header: the parts before it stand
            }
            heads.push(h);
            pos += h.bytes;
            if (h.part + 1 >= h.parts)
                break;
        }
        const L = this.layout, grid = Math.max(...heads.map((h) => h.grid));
        const state = this.base, image = align(state + L.stateBytes, 16);
        const used = align(image + L.imageBytes, 16), data = used + 16;
        const buffer = align(data + bytes.length, 16), bufferBytes = grid * grid * 12;
        // then each part's positions and triangles, all reserved now (a
        // later grow would detach the views of the parts before)
        let out = align(buffer + bufferBytes, 16);
        const outs = heads.map((h) => {
            const at = out, tri = align(at + 12 * h.grid * h.grid, 16);
            const nrm = align(tri + 24 * (h.grid - 1) * (h.grid - 1), 16);
            out = align(nrm + 12 * h.grid * h.grid, 16);
            return { at, tri, nrm };
        });
        this.reserve(out - this.base);
        new Uint8Array(this.x.memory.buffer, data, bytes.length).set(bytes);

        const parts = [];
        let pos = 0, status = SGI_OK;
        for (const [i, h] of heads.entries()) {
            let st = this.x.sgi_decoder_init(state, buffer, bufferBytes, level);
            if (st === SGI_OK)
                st = this.x.sgi_decoder_feed_part(state, data + pos, bytes.length - pos, used);
            if (st < 0)
                return { status: st, message: this.message(st), parts };
            const view = new DataView(this.x.memory.buffer);
            pos += view.getUint32(used, true);
            st = this.x.sgi_decoder_finish(state, image);
            if (st < 0)
                return { status: st, message: this.message(st), parts };
            parts.push(this.part(h, image, outs[i], { checksum, copy, mesh }));
            if (st === SGI_PARTIAL) {
                status = SGI_PARTIAL;
                break;
            }
        }
        if (status === SGI_OK && pos < bytes.length) // bytes past the last part
            return { status: -7, message: this.message(-7), parts };
        if (status === SGI_OK && heads.length && heads[heads.length - 1].part + 1 < heads[0].parts)
            status = SGI_PARTIAL; // the file ends between parts
        return { status, message: this.message(status), parts };
    }

    // the decoded image at `image` as part of header h, its positions,
    // triangles and normals written at o.at, o.tri and o.nrm (its samples
    // at o.at without the mesh and the copy; its checksum, a CRC over its
    // samples, only when asked for: it takes longer than the positions)
    part(h, image, o, { checksum, copy, mesh }) {
        const L = this.layout, mem = this.x.memory.buffer, view = new DataView(mem);
        const grid = view.getUint32(image + L.imageGrid, true);
        const at = view.getUint32(image + L.imageSamples, true);
        const level = view.getUint8(image + L.imageLevel);
        const n = grid * grid * 3;
        if (!mesh) { // the next part decodes into the same buffer: a view of a copy
            const samples = copy ? new Int32Array(mem, at, n).slice() : new Int32Array(mem, o.at, n);
            if (!copy)
                samples.set(new Int32Array(mem, at, n));
            return {
                part: h.part, parts: h.parts, grid, level, samples,
                checksum: checksum ? this.x.sgi_image_checksum(image) >>> 0 : undefined,
            };
        }
        const holes = this.x.sgi_web_positions(image, o.at);
        const nt = this.x.sgi_web_triangles(image, o.at, o.tri);
        this.x.sgi_web_normals(o.at, grid * grid, o.tri, nt, o.nrm);
        const positions = new Float32Array(mem, o.at, n), index = new Uint32Array(mem, o.tri, 3 * nt);
        const normals = new Float32Array(mem, o.nrm, n);
        return {
            part: h.part, parts: h.parts, grid, level, holes,
            samples: copy ? new Int32Array(mem, at, n).slice() : null,
            positions: copy ? positions.slice() : positions,
            normals: copy ? normals.slice() : normals,
            index: copy ? index.slice() : index,
            checksum: checksum ? this.x.sgi_image_checksum(image) >>> 0 : undefined,
        };
    }
}

// The positions of every part of `bytes`, for a caller without three.js:
// an array of { grid, positions } (throws with the decoder's message on
// a bad stream).
export async function decodePositions(wasm, bytes, options) {
    const r = (await loadDecoder(wasm)).decode(bytes, options);
    if (r.status < 0)
        throw new Error(`sgi: ${r.message}`);
    return r.parts.map((p) => ({ grid: p.grid, positions: p.positions }));
}

// Decode a stream as it arrives: `chunks` a ReadableStream (a fetch
// Response's body) or any async iterable of Uint8Array pieces.  Each time
// the bytes so far end a quality layer (of any part; of several that one
// piece completes, the last), onLayer(result,
// bytes) is called with decoder.decode() of that prefix; the result of the
// whole stream is returned (and handed to onLayer too, if it ends between
// layers, as a damaged or cut stream may); onLayer's third argument is the
// decode's time in ms.  With options.copy false, a result is good only
// until onLayer returns.
export async function decodeStream(decoder, chunks, onLayer, options) {
    let bytes = new Uint8Array(0), next = 0, shown = -1;
    const iterate = chunks.getReader
        ? async function* () {
            const reader = chunks.getReader();
            for (;;) {
                const { done, value } = await reader.read();
                if (done)
                    return;
                yield value;
            }
        }()
        : chunks;
    for await (const chunk of iterate) {
        const grown = new Uint8Array(bytes.length + chunk.length);
        grown.set(bytes);
        grown.set(chunk, bytes.length);
        bytes = grown;
        const ends = decoder.layerEnds(bytes);
        let cut = -1;
        while (next < ends.length && ends[next] <= bytes.length)
            cut = ends[next++];
        if (cut > shown) {
            shown = cut;
            const t0 = performance.now(), r = decoder.decode(bytes.subarray(0, cut), options);
            onLayer(r, cut, performance.now() - t0);
        }
    }
    const t0 = performance.now(), last = decoder.decode(bytes, options);
    if (shown !== bytes.length)
        onLayer(last, bytes.length, performance.now() - t0);
    return last;
}
