// parts.cc - a mesh split into its connected parts, the holes of each
// closed by a patch, so that every part is a closed genus-0 surface the
// method parametrizes on the sphere.
#include "sgi_mesh.h"

#include "om_mesh.hh"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace {

using sgi_om::Tri;

struct part_info {
    std::vector<int> faces;              // the mesh's, in order
    std::vector<std::vector<int>> loops; // boundary loops, as vertex cycles
};

Tri connectivity(const sgi_trimesh *m)
{
    Tri t;
    std::vector<Tri::VertexHandle> vh(m->nv);
    for (int i = 0; i < m->nv; i++)
        vh[i] = t.add_vertex(Tri::Point(m->v[3 * i], m->v[3 * i + 1], m->v[3 * i + 2]));
    ::omerr().disable();
    for (int f = 0; f < m->nf; f++)
        t.add_face(vh[m->f[3 * f]], vh[m->f[3 * f + 1]], vh[m->f[3 * f + 2]]);
    ::omerr().enable();
    return t;
}

// faces flooded across edges; comp[f] is the part of face f
int label_parts(const Tri &t, std::vector<int> &comp)
{
    comp.assign(t.n_faces(), -1);
    int n = 0;
    for (auto f0 : t.faces()) {
        if (comp[f0.idx()] >= 0)
            continue;
        std::vector<Tri::FaceHandle> stack{f0};
        comp[f0.idx()] = n;
        while (!stack.empty()) {
            auto f = stack.back();
            stack.pop_back();
            for (auto g : t.ff_range(f))
                if (comp[g.idx()] < 0) {
                    comp[g.idx()] = n;
                    stack.push_back(g);
                }
        }
        n++;
    }
    return n;
}

// each part's boundary loops, walked along the boundary halfedges
void find_loops(const Tri &t, const std::vector<int> &comp, std::vector<part_info> &parts)
{
    std::vector<char> seen(t.n_halfedges(), 0);
    for (auto h : t.halfedges()) {
        if (!t.is_boundary(h) || seen[h.idx()])
            continue;
        int p = comp[t.face_handle(t.opposite_halfedge_handle(h)).idx()];
        std::vector<int> loop;
        for (auto g = h; !seen[g.idx()]; g = t.next_halfedge_handle(g)) {
            seen[g.idx()] = 1;
            loop.push_back(t.from_vertex_handle(g).idx());
        }
        parts[p].loops.push_back(loop);
    }
}

// Euler's formula for a part with b boundary loops: V - E + F = 2 - 2g - b
long genus_of(const Tri &t, const part_info &p)
{
    std::vector<char> vseen(t.n_vertices(), 0), eseen(t.n_edges(), 0);
    long V = 0, E = 0, F = (long)p.faces.size();
    for (int f : p.faces)
        for (auto h : t.fh_range(t.face_handle(f))) {
            int v = t.to_vertex_handle(h).idx(), e = t.edge_handle(h).idx();
            V += !vseen[v];
            E += !eseen[e];
            vseen[v] = eseen[e] = 1;
        }
    return (2 - (long)p.loops.size() - (V - E + F)) / 2;
}

// a vertex met twice by the part's boundary loops, or -1
int touching_vertex(const part_info &p, std::vector<char> &on_loop)
{
    int found = -1;
    for (const auto &loop : p.loops)
        for (int v : loop) {
            if (on_loop[v] && found < 0)
                found = v;
            on_loop[v] = 1;
        }
    for (const auto &loop : p.loops)
        for (int v : loop)
            on_loop[v] = 0;
    return found;
}

// A hole's patch, ring by ring from its boundary loop inward: each ring
// has half the vertices of the one outside it, a ring's width about its
// edges' length, until a fan closes the last few.  So its triangles are
// well shaped and its vertices of low valence, whatever the hole's size
// (one fan of a long loop is a vertex the simplification cannot remove).
struct patcher {
    std::vector<double> &v;
    std::vector<int> &f;

    int add_vertex(const double p[3])
    {
        v.insert(v.end(), p, p + 3);
        return (int)(v.size() / 3) - 1;
    }
    const double *at(int i) const { return &v[3 * (size_t)i]; }

    // the face (a, b, c) on the boundary halfedge a -> b
    void face(int a, int b, int c) { f.insert(f.end(), {a, b, c}); }

    // close the loop; returns its last centre
    int close(std::vector<int> loop)
    {
        for (;;) {
            size_t k = loop.size();
            double c[3] = {0, 0, 0}, r = 0, e = 0;
            for (int i : loop)
                for (int d = 0; d < 3; d++)
                    c[d] += at(i)[d] / (double)k;
            for (size_t i = 0; i < k; i++) {
                const double *p = at(loop[i]), *q = at(loop[(i + 1) % k]);
                r += std::sqrt(sq(p[0] - c[0]) + sq(p[1] - c[1]) + sq(p[2] - c[2])) / (double)k;
                e += std::sqrt(sq(p[0] - q[0]) + sq(p[1] - q[1]) + sq(p[2] - q[2])) / (double)k;
            }
            if (k <= 6) {
                int ci = add_vertex(c);
                for (size_t i = 0; i < k; i++)
                    face(loop[i], loop[(i + 1) % k], ci);
                return ci;
            }
            loop = ring(loop, c, r > 0 ? std::max(0.25, 1 - 0.87 * e / r) : 0.5);
        }
    }

    // the ring inside `loop`: vertex j the apex of its edges 2j and 2j + 1
    // (the last one's of the odd edge too), a fraction t of the way from
    // the centre c to their midpoint
    std::vector<int> ring(const std::vector<int> &loop, const double c[3], double t)
    {
        size_t k = loop.size(), m = k / 2;
        std::vector<int> in(m);
        for (size_t j = 0; j < m; j++) {
            const double *a = at(loop[2 * j]), *b = at(loop[2 * j + 1]);
            double p[3];
            for (int d = 0; d < 3; d++)
                p[d] = c[d] + t * ((a[d] + b[d]) / 2 - c[d]);
            in[j] = add_vertex(p);
        }
        auto apex = [&](size_t i) { return in[std::min(i / 2, m - 1)]; };
        for (size_t i = 0; i < k; i++) {
            int a = loop[i], b = loop[(i + 1) % k];
            face(a, b, apex(i));
            // where the apex changes, the triangle between the two apexes
            int next = apex((i + 1) % k);
            if (next != apex(i))
                face(b, next, apex(i));
        }
        return in;
    }

    static double sq(double x) { return x * x; }
};

// the part as arrays, its own vertices and faces first, then its patches
int build(const sgi_trimesh *m, const part_info &p, std::vector<int> &local, sgi_mesh_part *out)
{
    std::vector<int> own;
    for (int f : p.faces)
        for (int k = 0; k < 3; k++)
            own.push_back(m->f[3 * f + k]);
    std::sort(own.begin(), own.end());
    own.erase(std::unique(own.begin(), own.end()), own.end());
    std::vector<double> v;
    std::vector<int> f;
    for (size_t i = 0; i < own.size(); i++) {
        local[own[i]] = (int)i;
        v.insert(v.end(), m->v + 3 * own[i], m->v + 3 * own[i] + 3);
    }
    for (int g : p.faces)
        for (int k = 0; k < 3; k++)
            f.push_back(local[m->f[3 * g + k]]);
    out->nv_own = (int)own.size();
    out->nf_own = (int)p.faces.size();
    out->holes = (int)p.loops.size();
    out->centre = (int *)std::malloc(sizeof(int) * (p.loops.size() + 1));
    out->vertex_of = (int *)std::malloc(sizeof(int) * (own.size() + 1));
    if (!out->centre || !out->vertex_of)
        return -1;
    std::copy(own.begin(), own.end(), out->vertex_of);
    patcher pt{v, f};
    for (size_t h = 0; h < p.loops.size(); h++) {
        std::vector<int> loop;
        for (int i : p.loops[h])
            loop.push_back(local[i]);
        out->centre[h] = pt.close(loop);
    }
    sgi_trimesh *t = &out->mesh;
    t->nv = (int)(v.size() / 3);
    t->nf = (int)(f.size() / 3);
    t->v = (double *)std::malloc(sizeof(double) * v.size());
    t->f = (int *)std::malloc(sizeof(int) * f.size());
    if (!t->v || !t->f)
        return -1;
    std::copy(v.begin(), v.end(), t->v);
    std::copy(f.begin(), f.end(), t->f);
    return 0;
}

std::string part_name(int i, int n, const part_info &p)
{
    return n == 1 ? std::string("the mesh")
                  : "part " + std::to_string(i + 1) + " of " + std::to_string(n) + " (" +
                        std::to_string(p.faces.size()) + " faces)";
}

} // namespace

extern "C" void sgi_mesh_parts_free(sgi_mesh_part *parts, int n)
{
    for (int i = 0; parts && i < n; i++) {
        sgi_trimesh_free(&parts[i].mesh);
        std::free(parts[i].vertex_of);
        std::free(parts[i].centre);
    }
    std::free(parts);
}

extern "C" int sgi_mesh_parts(const sgi_trimesh *m, sgi_mesh_part **out, char *err, size_t errlen)
{
    Tri t = connectivity(m);
    std::vector<int> comp;
    int n = label_parts(t, comp);
    std::vector<part_info> parts(n);
    for (int f = 0; f < (int)comp.size(); f++)
        parts[comp[f]].faces.push_back(f);
    find_loops(t, comp, parts);
    std::stable_sort(parts.begin(), parts.end(), [](const part_info &a, const part_info &b) {
        return a.faces.size() > b.faces.size();
    });
    std::vector<std::string> problems;
    std::vector<char> on_loop(m->nv, 0);
    for (int i = 0; i < n; i++) {
        long g = genus_of(t, parts[i]);
        int v = touching_vertex(parts[i], on_loop);
        if (g != 0)
            problems.push_back(part_name(i, n, parts[i]) + " has genus " + std::to_string(g) +
                               " (the method needs genus 0: a sphere, or a sphere with holes)");
        else if (v >= 0)
            problems.push_back(part_name(i, n, parts[i]) + ": its boundary touches itself at vertex " +
                               std::to_string(v) + ", so its holes cannot be closed");
    }
    if (!problems.empty()) {
        std::string s;
        for (size_t i = 0; i < problems.size() && i < 4; i++)
            s += (i ? "; " : "") + problems[i];
        if (problems.size() > 4)
            s += "; and " + std::to_string(problems.size() - 4) + " more";
        std::snprintf(err, errlen, "%s", s.c_str());
        return -1;
    }
    sgi_mesh_part *res = (sgi_mesh_part *)std::calloc((size_t)n, sizeof *res);
    std::vector<int> local(m->nv, -1);
    for (int i = 0; res && i < n; i++)
        if (build(m, parts[i], local, &res[i]) < 0) {
            sgi_mesh_parts_free(res, n);
            res = nullptr;
        }
    if (!res) {
        std::snprintf(err, errlen, "out of memory");
        return -1;
    }
    for (int i = 0; i < n; i++) {
        char why[512];
        if (res[i].holes && sgi_mesh_validate(&res[i].mesh, why, sizeof why) < 0) {
            std::snprintf(err, errlen, "%s: its holes cannot be closed: %s",
                          part_name(i, n, parts[i]).c_str(), why);
            sgi_mesh_parts_free(res, n);
            return -1;
        }
    }
    *out = res;
    return n;
}
