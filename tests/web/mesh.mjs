// mesh.mjs WASM STREAM OFF - the mesh web/sgi.mjs hands a page (every
// part's positions and triangles) against sgi-decode's OFF of the same
// stream: as many triangles, the same area and the same signed volume
// (so the same orientation); and its normals each vertex's from its
// triangles.  Prints "ok" or what differs.
import { readFileSync } from 'node:fs';
import { loadDecoder } from '../../web/sgi.mjs';

const [wasm, stream, off] = process.argv.slice(2);
const sgi = await loadDecoder(readFileSync(wasm));
const r = sgi.decode(new Uint8Array(readFileSync(stream)));

// area and signed volume of triangles t over positions p
function measure(p, t) {
    let area = 0, volume = 0;
    for (let i = 0; i < t.length; i += 3) {
        const a = 3 * t[i], b = 3 * t[i + 1], c = 3 * t[i + 2];
        const u = [p[b] - p[a], p[b + 1] - p[a + 1], p[b + 2] - p[a + 2]];
        const w = [p[c] - p[a], p[c + 1] - p[a + 1], p[c + 2] - p[a + 2]];
        const n = [u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]];
        area += Math.hypot(...n) / 2;
        volume += (p[a] * n[0] + p[a + 1] * n[1] + p[a + 2] * n[2]) / 6;
    }
    return { faces: t.length / 3, area, volume };
}
const web = r.parts.map((q) => measure(q.positions, q.index))
    .reduce((s, m) => ({ faces: s.faces + m.faces, area: s.area + m.area, volume: s.volume + m.volume }));

const words = readFileSync(off, 'utf8').split(/\s+/).filter(Boolean);
const nv = +words[1], nf = +words[2], p = words.slice(4, 4 + 3 * nv).map(Number), t = [];
for (let i = 0, at = 4 + 3 * nv; i < nf; i++, at += 4)
    t.push(+words[at + 1], +words[at + 2], +words[at + 3]);
const nat = measure(p, t);
const close = (a, b) => Math.abs(a - b) <= 1e-4 * Math.max(Math.abs(a), Math.abs(b));
const bad = [];
if (web.faces !== nat.faces)
    bad.push(`${web.faces} triangles, sgi-decode ${nat.faces}`);
if (!close(web.area, nat.area))
    bad.push(`area ${web.area}, sgi-decode ${nat.area}`);
if (!close(web.volume, nat.volume))
    bad.push(`volume ${web.volume}, sgi-decode ${nat.volume}`);
// the normals: each vertex's the unit sum of its triangles' cross products
// (so outward, as the triangles turn); a vertex in no triangle 0 0 0
let worst = 0;
for (const q of r.parts) {
    const want = new Float64Array(q.positions.length), t = q.index, p = q.positions;
    for (let i = 0; i < t.length; i += 3) {
        const a = 3 * t[i], b = 3 * t[i + 1], c = 3 * t[i + 2];
        const u = [p[b] - p[a], p[b + 1] - p[a + 1], p[b + 2] - p[a + 2]];
        const w = [p[c] - p[a], p[c + 1] - p[a + 1], p[c + 2] - p[a + 2]];
        const n = [u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]];
        for (const v of [a, b, c])
            for (let k = 0; k < 3; k++)
                want[v + k] += n[k];
    }
    for (let v = 0; v < want.length; v += 3) {
        const l = Math.hypot(want[v], want[v + 1], want[v + 2]), g = q.normals;
        const d = l > 0 ? Math.hypot(g[v] - want[v] / l, g[v + 1] - want[v + 1] / l, g[v + 2] - want[v + 2] / l)
                        : Math.hypot(g[v], g[v + 1], g[v + 2]);
        worst = Math.max(worst, d);
    }
}
if (!(worst <= 1e-4))
    bad.push(`normals off by ${worst}`);
console.log(bad.length ? bad.join('; ') : `ok (${web.faces} triangles, volume ${web.volume.toPrecision(4)}, normals within ${worst.toExponential(1)})`);
