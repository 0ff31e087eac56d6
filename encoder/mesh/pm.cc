// pm.cc - progressive mesh down to a tetrahedron, and its replay.
#include "sgi_mesh.h"

#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModNormalFlippingT.hh>
#include <OpenMesh/Tools/Decimater/ModProgMeshT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>

#include <cstdio>
#include <cstdlib>
#include <algorithm>
#include <string>
#include <vector>

#include "om_mesh.hh"

namespace {

typedef sgi_om::Tri Mesh;

// The mesh the decimater works on.  Debian builds libOpenMeshCore with its
// assertions, and every property access there compares type names: the
// queries the decimater asks for each candidate collapse took half the
// simplification's time.  These three answer the same, walking halfedges
// in code compiled here.
struct DecMesh : Mesh {
    std::vector<unsigned> mark; // ring membership, by stamp
    unsigned stamp = 0;

    // TriConnectivity::is_collapse_ok, for closed meshes: the two rings
    // meet in vl and vr alone (the link condition)
    bool is_collapse_ok(HalfedgeHandle v0v1)
    {
        HalfedgeHandle v1v0 = opposite_halfedge_handle(v0v1);
        VertexHandle v0 = to_vertex_handle(v1v0), v1 = to_vertex_handle(v0v1);
        if (status(edge_handle(v0v1)).deleted() || status(v0).deleted() || status(v1).deleted() ||
            is_boundary(v0v1) || is_boundary(v1v0))
            return false;
        VertexHandle vl = to_vertex_handle(next_halfedge_handle(v0v1));
        VertexHandle vr = to_vertex_handle(next_halfedge_handle(v1v0));
        if (vl == vr)
            return false;
        if (mark.size() < n_vertices())
            mark.assign(n_vertices(), 0);
        if (++stamp == 0) { // wrapped: start the marks again
            std::fill(mark.begin(), mark.end(), 0u);
            stamp = 1;
        }
        each_outgoing(v1, [&](HalfedgeHandle h) {
            mark[(size_t)to_vertex_handle(h).idx()] = stamp;
            return true;
        });
        return each_outgoing(v0, [&](HalfedgeHandle h) {
            VertexHandle w = to_vertex_handle(h);
            return mark[(size_t)w.idx()] != stamp || w == vl || w == vr;
        });
    }

    HalfedgeHandle find_halfedge(VertexHandle a, VertexHandle b) const
    {
        HalfedgeHandle found;
        each_outgoing(a, [&](HalfedgeHandle h) {
            if (to_vertex_handle(h) == b)
                found = h;
            return !found.is_valid();
        });
        return found;
    }

    // TriMeshT::calc_face_normal, its corners taken in the same order
    Normal calc_face_normal(FaceHandle f) const
    {
        HalfedgeHandle h0 = halfedge_handle(f), h1 = next_halfedge_handle(h0),
                       h2 = next_halfedge_handle(h1);
        return Mesh::PolyMesh::calc_face_normal(point(to_vertex_handle(h0)), point(to_vertex_handle(h1)),
                                      point(to_vertex_handle(h2)));
    }

  private:
    // f on each halfedge out of v while it returns true; false if it stopped
    template <class F> bool each_outgoing(VertexHandle v, F f) const
    {
        HalfedgeHandle start = halfedge_handle(v), h = start;
        if (!h.is_valid())
            return true;
        do {
            if (!f(h))
                return false;
            h = cw_rotated_halfedge_handle(h);
        } while (h != start);
        return true;
    }
};

typedef OpenMesh::Decimater::DecimaterT<DecMesh> Decimater;
typedef OpenMesh::Decimater::ModQuadricT<DecMesh>::Handle ModQuadric;
typedef OpenMesh::Decimater::ModProgMeshT<DecMesh>::Handle ModProgMesh;
typedef OpenMesh::Decimater::ModNormalFlippingT<DecMesh>::Handle ModFlip;

bool build(Mesh &m, const sgi_trimesh *t)
{
    // sized once: grown by doubling, the arrays of a million-face mesh
    // held up to twice their size, and both copies while they moved
    m.reserve((size_t)t->nv, (size_t)t->nf * 3 / 2, (size_t)t->nf);
    std::vector<Mesh::VertexHandle> vh(t->nv);
    for (int i = 0; i < t->nv; i++)
        vh[i] = m.add_vertex(Mesh::Point(t->v[3 * i], t->v[3 * i + 1], t->v[3 * i + 2]));
    for (int f = 0; f < t->nf; f++)
        if (!m.add_face(vh[t->f[3 * f]], vh[t->f[3 * f + 1]], vh[t->f[3 * f + 2]]).is_valid())
            return false;
    return true;
}

int live_vertices(const Mesh &m)
{
    int n = 0;
    for (auto v : m.vertices())
        if (!m.status(v).deleted())
            n++;
    return n;
}

// Collapse any legal half-edge, shortest first among a sweep, until four
// vertices remain: every triangulated sphere but the tetrahedron has one.
bool finish_by_hand(Mesh &m, std::vector<sgi_vsplit> &rec)
{
    while (live_vertices(m) > 4) {
        Mesh::HalfedgeHandle best;
        double bl = 1e300;
        for (auto h : m.halfedges()) {
            if (m.status(m.edge_handle(h)).deleted() || !m.is_collapse_ok(h))
                continue;
            double l = (m.point(m.to_vertex_handle(h)) - m.point(m.from_vertex_handle(h))).sqrnorm();
            if (l < bl) {
                bl = l;
                best = h;
            }
        }
        if (!best.is_valid())
            return false;
        sgi_vsplit s;
        s.v0 = m.from_vertex_handle(best).idx();
        s.v1 = m.to_vertex_handle(best).idx();
        s.vl = m.to_vertex_handle(m.next_halfedge_handle(best)).idx();
        s.vr = m.to_vertex_handle(m.next_halfedge_handle(m.opposite_halfedge_handle(best))).idx();
        m.collapse(best);
        rec.push_back(s);
    }
    return true;
}

} // namespace

struct sgi_pm {
    std::vector<sgi_vsplit> splits; // coarse to fine
    int base_v[4];
    int base_f[12];
    Mesh cur; // connectivity as refined so far
    int next = 0;
};

extern "C" sgi_pm *sgi_pm_build(const sgi_trimesh *t, char *err, size_t errlen)
{
    DecMesh m;
    if (!build(m, t)) {
        std::snprintf(err, errlen, "the mesh is not a 2-manifold");
        return nullptr;
    }
    m.request_face_normals(); // the normal-flip check keeps them up to date
    m.update_face_normals();
    std::vector<sgi_vsplit> rec; // fine to coarse
    {
        Decimater dec(m);
        ModQuadric quadric;
        ModProgMesh pm;
        ModFlip flip;
        dec.add(quadric);
        dec.add(pm);
        dec.add(flip);
        dec.module(quadric).unset_max_err();
        // no collapse may turn a face by more than 150 degrees: a thin part
        // collapsed across folds the coarse mesh onto itself, and its
        // slivers then jam the spherical embedding
        dec.module(flip).set_max_normal_deviation(150.0);
        if (!dec.initialize()) {
            std::snprintf(err, errlen, "decimater initialisation failed");
            return nullptr;
        }
        dec.decimate_to(4);
        for (auto &i : dec.module(pm).pmi())
            rec.push_back({i.v0.idx(), i.v1.idx(), i.vl.idx(), i.vr.idx()});
    }
    // the priority may stall before the tetrahedron: go on by hand
    if (!finish_by_hand(m, rec)) {
        std::snprintf(err, errlen, "simplification stalled at %d vertices", live_vertices(m));
        return nullptr;
    }
    sgi_pm *pm = new sgi_pm;
    pm->splits.assign(rec.rbegin(), rec.rend());
    int nb = 0, nf = 0;
    for (auto v : m.vertices())
        if (!m.status(v).deleted() && nb < 4)
            pm->base_v[nb++] = v.idx();
    for (auto f : m.faces()) {
        if (m.status(f).deleted())
            continue;
        int k = 0;
        for (auto v : m.fv_range(f))
            if (nf < 4)
                pm->base_f[3 * nf + k++] = v.idx();
        nf++;
    }
    if (nb != 4 || nf != 4) {
        std::snprintf(err, errlen, "simplification ended at %d vertices and %d faces, not a tetrahedron", nb, nf);
        delete pm;
        return nullptr;
    }
    // replay from the base, keeping the full mesh's vertex ids
    std::vector<Mesh::VertexHandle> vh(t->nv);
    for (int i = 0; i < t->nv; i++)
        vh[i] = pm->cur.add_vertex(Mesh::Point(t->v[3 * i], t->v[3 * i + 1], t->v[3 * i + 2]));
    for (int f = 0; f < 4; f++)
        pm->cur.add_face(vh[pm->base_f[3 * f]], vh[pm->base_f[3 * f + 1]], vh[pm->base_f[3 * f + 2]]);
    return pm;
}

extern "C" int sgi_mesh_decimate(const sgi_trimesh *t, int vertices, sgi_trimesh *out, char *err,
                                 size_t errlen)
{
    DecMesh m;
    if (!build(m, t)) {
        std::snprintf(err, errlen, "the mesh is not a 2-manifold");
        return -1;
    }
    {
        Decimater dec(m);
        ModQuadric quadric;
        dec.add(quadric);
        dec.module(quadric).unset_max_err();
        dec.initialize();
        dec.decimate_to((size_t)(vertices < 4 ? 4 : vertices));
    }
    m.garbage_collection();
    out->nv = (int)m.n_vertices();
    out->nf = (int)m.n_faces();
    out->v = (double *)std::malloc(sizeof(double) * 3 * (size_t)out->nv);
    out->f = (int *)std::malloc(sizeof(int) * 3 * (size_t)out->nf);
    if (!out->v || !out->f) {
        std::snprintf(err, errlen, "out of memory");
        return -1;
    }
    for (auto v : m.vertices())
        for (int k = 0; k < 3; k++)
            out->v[3 * v.idx() + k] = m.point(v)[k];
    for (auto f : m.faces()) {
        int k = 0;
        for (auto v : m.fv_range(f))
            out->f[3 * f.idx() + k++] = v.idx();
    }
    return 0;
}

extern "C" void sgi_pm_free(sgi_pm *pm)
{
    delete pm;
}

extern "C" int sgi_pm_num_splits(const sgi_pm *pm)
{
    return (int)pm->splits.size();
}

extern "C" sgi_vsplit sgi_pm_split(const sgi_pm *pm, int i)
{
    return pm->splits[(size_t)i];
}

extern "C" void sgi_pm_base(const sgi_pm *pm, int v[4], int faces[12])
{
    for (int i = 0; i < 4; i++)
        v[i] = pm->base_v[i];
    for (int i = 0; i < 12; i++)
        faces[i] = pm->base_f[i];
}

extern "C" int sgi_pm_refine(sgi_pm *pm)
{
    if (pm->next >= (int)pm->splits.size())
        return -1;
    const sgi_vsplit &s = pm->splits[(size_t)pm->next];
    Mesh &m = pm->cur;
    m.vertex_split(m.vertex_handle(s.v0), m.vertex_handle(s.v1), m.vertex_handle(s.vl),
                   m.vertex_handle(s.vr));
    return pm->next++;
}

extern "C" int sgi_pm_ring(const sgi_pm *pm, int v, int *ring, int max)
{
    const Mesh &m = pm->cur;
    auto vh = m.vertex_handle(v);
    if (!vh.is_valid() || m.is_isolated(vh))
        return -1;
    int n = 0;
    for (auto w : m.vv_ccw_range(vh)) {
        if (n == max)
            break;
        ring[n++] = w.idx();
    }
    return n;
}

extern "C" int sgi_pm_faces(const sgi_pm *pm, int *f, int max)
{
    int n = 0;
    for (auto fh : pm->cur.faces()) {
        if (n == max)
            break;
        int k = 0;
        for (auto v : pm->cur.fv_range(fh))
            f[3 * n + k++] = v.idx();
        n++;
    }
    return n;
}
