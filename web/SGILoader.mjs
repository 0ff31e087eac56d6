// SGILoader.mjs - sgi files for three.js, in the shape of its DRACOLoader:
//
//   import { SGILoader } from './SGILoader.mjs';
//   const loader = new SGILoader();            // sgi.wasm beside this file
//   loader.load('shape.sgi', (geometry) => scene.add(new THREE.Mesh(geometry, material)));
//
// The file streams: with loader.onLayer = (geometry, bytes) => ..., a new
// geometry is handed out at each quality layer as fetch delivers it, the
// last the whole file's (what onLoad gets too).  A geometry holds every
// part of the file; its triangles are the decoder's grid (holes left
// out), its normals computed from them.
import { BufferAttribute, BufferGeometry, Loader } from 'three';
import { decodeStream, loadDecoder } from './sgi.mjs';

// every part of a decode (SGIDecoder.decode's result) as one geometry,
// its normals the decoder's
export function sgiGeometry(result) {
    let nv = 0, ni = 0;
    for (const p of result.parts)
        nv += p.positions.length, ni += p.index.length;
    const position = new Float32Array(nv), normal = new Float32Array(nv), index = new Uint32Array(ni);
    let v = 0, i = 0;
    for (const p of result.parts) {
        position.set(p.positions, v);
        normal.set(p.normals, v);
        // a hole's sample (NaN) is in no triangle; it takes a real sample's
        // place so that the bounding box and sphere stay the shape's
        const real = p.index.length ? 3 * p.index[0] : 0;
        for (let k = 0; p.holes && k < p.positions.length; k += 3)
            if (Number.isNaN(p.positions[k]))
                for (let c = 0; c < 3; c++)
                    position[v + k + c] = p.positions[real + c];
        if (v === 0)
            index.set(p.index, i);
        else
            for (let k = 0; k < p.index.length; k++)
                index[i + k] = p.index[k] + v / 3;
        v += p.positions.length, i += p.index.length;
    }
    const g = new BufferGeometry();
    g.setAttribute('position', new BufferAttribute(position, 3));
    g.setAttribute('normal', new BufferAttribute(normal, 3));
    g.setIndex(new BufferAttribute(index, 1));
    g.userData.sgi = {
        status: result.status, message: result.message, parts: result.parts.length,
        level: result.parts.length ? result.parts[0].level : 0,
        checksums: result.parts.map((p) => p.checksum),
    };
    return g;
}

export class SGILoader extends Loader {
    constructor(manager) {
        super(manager);
        this.decoderPath = null; // sgi.wasm beside this module
        this.level = undefined; // the finest; 0 is the coarsest
        this.onLayer = null;    // (geometry, bytes, ms) at each quality layer
        this.checksum = false;  // each part's checksum in geometry.userData.sgi
        this.decoder = null;
    }

    // where sgi.wasm is, when it is not beside this module
    setDecoderPath(url) {
        this.decoderPath = url;
        this.decoder = null;
        return this;
    }

    getDecoder() {
        this.decoder ??= loadDecoder(this.decoderPath ?? new URL('./sgi.wasm', import.meta.url));
        return this.decoder;
    }

    load(url, onLoad, onProgress, onError) {
        this.loadAsync(url, onProgress).then(onLoad, (e) => {
            if (onError)
                onError(e);
            else
                console.error(e);
            this.manager.itemError(url);
        });
    }

    // the geometry of the file at url, streamed; rejects with the decoder's
    // message on a damaged or foreign file
    async loadAsync(url, onProgress) {
        this.manager.itemStart(url);
        const response = await fetch(this.manager.resolveURL(url), { headers: this.requestHeader });
        if (!response.ok)
            throw new Error(`sgi: ${url}: ${response.status} ${response.statusText}`);
        const total = +response.headers.get('Content-Length') || 0;
        let loaded = 0;
        const body = response.body.getReader(), self = this;
        async function* chunks() { // the pieces as they come, progress reported
            for (;;) {
                const { done, value } = await body.read();
                if (done)
                    return;
                loaded += value.length;
                if (onProgress)
                    onProgress({ loaded, total, lengthComputable: total > 0 });
                yield value;
            }
        }
        const decoder = await this.getDecoder();
        const options = { checksum: this.checksum, copy: false }; // sgiGeometry copies
        if (this.level !== undefined)
            options.level = this.level;
        const last = await decodeStream(decoder, chunks(), (r, bytes, ms) => {
            if (self.onLayer && r.parts.length && r.status >= 0)
                self.onLayer(sgiGeometry(r), bytes, ms);
        }, options);
        this.manager.itemEnd(url);
        if (last.status < 0 || !last.parts.length)
            throw new Error(`sgi: ${url}: ${last.message}`);
        return sgiGeometry(last);
    }

    // the geometry of a whole file already in memory
    async parse(bytes) {
        const options = { copy: false };
        if (this.level !== undefined)
            options.level = this.level;
        const r = (await this.getDecoder()).decode(bytes, options);
        if (r.status < 0 || !r.parts.length)
            throw new Error(`sgi: ${r.message}`);
        return sgiGeometry(r);
    }
}
