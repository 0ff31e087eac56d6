// mesh_io.cc - reading and validating meshes with OpenMesh.
#include "sgi_mesh.h"

#include <OpenMesh/Core/IO/MeshIO.hh>

#include "mesh_head.hh"
#include "om_mesh.hh"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <sys/stat.h>

namespace {

using sgi_om::Poly;
using sgi_om::Tri;

void say(char *err, size_t len, const std::string &s)
{
    if (err && len)
        std::snprintf(err, len, "%s", s.c_str());
}

int count_of(const std::string &log, const char *what)
{
    int n = 0;
    for (size_t p = log.find(what); p != std::string::npos; p = log.find(what, p + 1))
        n++;
    return n;
}

// ---- the checks, one per kind of problem; each appends what it finds --

typedef std::vector<std::string> problems;

bool empty(const sgi_trimesh *m, problems &out)
{
    if (m->nv == 0 || m->nf == 0)
        out.push_back("the mesh is empty (" + std::to_string(m->nv) + " vertices, " +
                      std::to_string(m->nf) + " faces)");
    return m->nv == 0 || m->nf == 0;
}

bool not_finite(const sgi_trimesh *m, problems &out)
{
    for (int i = 0; i < m->nv * 3; i++)
        if (!std::isfinite(m->v[i])) {
            out.push_back("vertex " + std::to_string(i / 3) + " has a NaN or infinite coordinate");
            return true;
        }
    return false;
}

bool bad_index(const sgi_trimesh *m, problems &out)
{
    for (int f = 0; f < m->nf; f++)
        for (int k = 0; k < 3; k++)
            if (m->f[3 * f + k] < 0 || m->f[3 * f + k] >= m->nv) {
                out.push_back("face " + std::to_string(f) + " refers to a vertex that does not exist");
                return true;
            }
    return false;
}

// The faces into OpenMesh: a face with a repeated vertex is left out and
// counted, and so is one that cannot join the surface as a 2-manifold.
bool not_manifold(const sgi_trimesh *m, Tri &t, problems &out)
{
    std::vector<Tri::VertexHandle> vh(m->nv);
    for (int i = 0; i < m->nv; i++)
        vh[i] = t.add_vertex(Tri::Point(m->v[3 * i], m->v[3 * i + 1], m->v[3 * i + 2]));
    int nonmanifold = 0, first_nm = -1, repeated = 0, first_rep = -1;
    ::omerr().disable();
    for (int f = 0; f < m->nf; f++) {
        int a = m->f[3 * f], b = m->f[3 * f + 1], c = m->f[3 * f + 2];
        if (a == b || b == c || a == c) {
            if (!repeated++)
                first_rep = f;
        } else if (!t.add_face(vh[a], vh[b], vh[c]).is_valid()) {
            if (!nonmanifold++)
                first_nm = f;
        }
    }
    ::omerr().enable();
    if (repeated)
        out.push_back(std::to_string(repeated) + " degenerate faces with a repeated vertex (e.g. face " +
                      std::to_string(first_rep) + ")");
    if (nonmanifold)
        out.push_back("non-manifold edges or vertices: " + std::to_string(nonmanifold) +
                      " faces cannot join the surface as a 2-manifold (e.g. face " +
                      std::to_string(first_nm) + ")");
    return repeated || nonmanifold;
}

// isolated vertices are not part of any surface
int isolated_vertices(const Tri &t, problems &out)
{
    int isolated = 0;
    for (auto v : t.vertices())
        if (t.is_isolated(v))
            isolated++;
    if (isolated)
        out.push_back(std::to_string(isolated) + " vertices belong to no face");
    return isolated;
}

int components(const Tri &t, problems &out)
{
    std::vector<int> comp(t.n_faces(), -1);
    int ncomp = 0;
    for (auto f0 : t.faces()) {
        if (comp[f0.idx()] >= 0)
            continue;
        std::vector<Tri::FaceHandle> stack{f0};
        comp[f0.idx()] = ncomp;
        while (!stack.empty()) {
            auto f = stack.back();
            stack.pop_back();
            for (auto g : t.ff_range(f))
                if (comp[g.idx()] < 0) {
                    comp[g.idx()] = ncomp;
                    stack.push_back(g);
                }
        }
        ncomp++;
    }
    if (ncomp > 1)
        out.push_back(std::to_string(ncomp) + " connected components (the method needs one)");
    return ncomp;
}

int boundary_loops(const Tri &t, problems &out)
{
    std::vector<char> seen(t.n_halfedges(), 0);
    int loops = 0;
    for (auto h : t.halfedges()) {
        if (!t.is_boundary(h) || seen[h.idx()])
            continue;
        loops++;
        for (auto g = h; !seen[g.idx()]; g = t.next_halfedge_handle(g))
            seen[g.idx()] = 1;
    }
    if (loops)
        out.push_back(std::to_string(loops) + " boundary loop" + (loops > 1 ? "s" : "") +
                      " (the surface must be closed)");
    return loops;
}

// of one closed, connected surface
void genus(const Tri &t, problems &out)
{
    long chi = (long)t.n_vertices() - (long)t.n_edges() + (long)t.n_faces();
    if (chi != 2)
        out.push_back("genus " + std::to_string((2 - chi) / 2) + " (Euler characteristic " +
                      std::to_string(chi) + "; the method needs genus 0)");
}

// zero-area faces, relative to the bounding box
void zero_area(const sgi_trimesh *m, problems &out)
{
    double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
    for (int i = 0; i < m->nv; i++)
        for (int k = 0; k < 3; k++) {
            lo[k] = std::min(lo[k], m->v[3 * i + k]);
            hi[k] = std::max(hi[k], m->v[3 * i + k]);
        }
    double d2 = 0;
    for (int k = 0; k < 3; k++)
        d2 += (hi[k] - lo[k]) * (hi[k] - lo[k]);
    int zero = 0, first_zero = -1;
    for (int f = 0; f < m->nf; f++) {
        const double *a = m->v + 3 * m->f[3 * f], *b = m->v + 3 * m->f[3 * f + 1],
                     *c = m->v + 3 * m->f[3 * f + 2];
        double u[3], w[3];
        for (int k = 0; k < 3; k++) {
            u[k] = b[k] - a[k];
            w[k] = c[k] - a[k];
        }
        double x = u[1] * w[2] - u[2] * w[1], y = u[2] * w[0] - u[0] * w[2],
               z = u[0] * w[1] - u[1] * w[0];
        if (std::sqrt(x * x + y * y + z * z) <= 1e-14 * d2 && !zero++)
            first_zero = f;
    }
    if (zero)
        out.push_back(std::to_string(zero) + " zero-area faces (e.g. face " +
                      std::to_string(first_zero) + ")");
}

// Every check on a triangle mesh held as arrays, in an order where each
// one can rely on the ones before; with `parts`, the parts and their holes
// are left to sgi_mesh_parts (parts.cc).
void check_arrays(const sgi_trimesh *m, problems &out, bool parts = false)
{
    if (empty(m, out) || not_finite(m, out) || bad_index(m, out))
        return;
    Tri t; // connectivity through OpenMesh, so that non-manifold faces show
    t.request_vertex_status();
    t.request_face_status();
    t.request_edge_status();
    if (not_manifold(m, t, out))
        return;
    if (parts) {
        isolated_vertices(t, out);
        zero_area(m, out);
        return;
    }
    int isolated = isolated_vertices(t, out), ncomp = components(t, out), loops = boundary_loops(t, out);
    if (ncomp == 1 && !loops && !isolated)
        genus(t, out);
    zero_area(m, out);
}

std::string join(const std::vector<std::string> &v)
{
    std::string s;
    for (size_t i = 0; i < v.size(); i++)
        s += (i ? "; " : "") + v[i];
    return s;
}

} // namespace

extern "C" int sgi_mesh_validate(const sgi_trimesh *m, char *err, size_t errlen)
{
    std::vector<std::string> problems;
    check_arrays(m, problems);
    if (problems.empty())
        return 0;
    say(err, errlen, join(problems));
    return -1;
}

// The vertex coordinates of a text OFF or OBJ file, read as numbers: a
// coordinate that is not one, or not a finite one within the float range
// (inf, nan, 1e39), stops OpenMesh's reader in the middle of the vertex
// list, so that what it reports is faces referring to vertices that do not
// exist.  This finds the vertex and says what is wrong with it.
static std::string bad_text_coordinate(const char *path, const std::string &ext)
{
    FILE *f = std::fopen(path, "rb");
    if (!f)
        return "";
    char line[4096];
    long vertex = 0, declared = -1, header_lines = 0;
    std::string found;
    while (found.empty() && std::fgets(line, sizeof line, f)) {
        char *p = line;
        while (*p == ' ' || *p == '\t')
            p++;
        if (*p == '#' || *p == '\n' || *p == '\r' || !*p)
            continue;
        if (ext == "obj") {
            if (p[0] != 'v' || (p[1] != ' ' && p[1] != '\t'))
                continue;
            p += 2;
        } else {
            if (header_lines == 0 && std::strncmp(p, "OFF", 3) == 0) { /* OFF, maybe with counts */
                p += 3;
                header_lines++;
                while (*p == ' ' || *p == '\t')
                    p++;
                if (*p == '\n' || *p == '\r' || !*p)
                    continue;
            }
            if (declared < 0) {
                declared = std::strtol(p, nullptr, 10);
                header_lines++;
                continue;
            }
            if (vertex >= declared)
                break;
        }
        for (int k = 0; k < 3; k++) {
            while (*p == ' ' || *p == '\t')
                p++;
            char *end;
            double x = std::strtod(p, &end);
            std::string tok(p, std::strcspn(p, " \t\r\n"));
            if (end == p || !std::isfinite(x) || std::fabs(x) > 3.4028234e38)
                found = "vertex " + std::to_string(vertex) + " has the coordinate '" + tok +
                        "': coordinates must be finite numbers within the float range (|x| < 3.4e38)";
            if (!found.empty())
                break;
            p = end;
        }
        vertex++;
    }
    std::fclose(f);
    return found;
}

// Read and triangulate; problems found by the reader go to `problems`.
static int read_file(const char *path, sgi_trimesh *m, int *dropped, std::vector<std::string> &problems,
                     char *err, size_t errlen)
{
    m->nv = m->nf = 0;
    m->v = nullptr;
    m->f = nullptr;
    if (dropped)
        *dropped = 0;
    FILE *probe = std::fopen(path, "rb");
    if (!probe) {
        say(err, errlen, std::string(path) + ": " + std::strerror(errno));
        return -1;
    }
    struct stat st;
    bool regular = fstat(fileno(probe), &st) == 0 && S_ISREG(st.st_mode);
    std::fclose(probe);
    if (!regular) { // a device or a pipe has no size to check its counts against
        say(err, errlen, std::string(path) + ": not a regular file");
        return -1;
    }
    long size = (long)st.st_size;
    if (size == 0) {
        say(err, errlen, std::string(path) + ": empty file");
        return -1;
    }
    std::string ext = path;
    ext = ext.substr(ext.find_last_of('.') == std::string::npos ? ext.size() : ext.find_last_of('.') + 1);
    for (auto &ch : ext)
        ch = (char)std::tolower((unsigned char)ch);
    if (ext != "off" && ext != "obj" && ext != "ply" && ext != "stl") {
        say(err, errlen, std::string(path) + ": unknown mesh format '." + ext +
                             "' (OFF, OBJ, PLY or STL)");
        return -1;
    }
    // what the file declares, against what it has, before anything is
    // allocated for it (mesh_head.hh)
    sgi_head::head head;
    std::string why;
    if (!sgi_head::check(path, ext, size, head, why)) {
        say(err, errlen, std::string(path) + ": " + why);
        return -1;
    }
    Poly mesh;
    mesh.request_vertex_status();
    mesh.request_face_status();
    mesh.request_edge_status();
    // OpenMesh reports what it skips on omerr, which writes to std::cerr:
    // catch it by lending std::cerr our buffer (connect() would leak)
    std::ostringstream log;
    ::omlog().disable();
    std::streambuf *saved = std::cerr.rdbuf(log.rdbuf());
    OpenMesh::IO::Options opt;
    bool ok;
    if (head.rewritten) { // a text OFF without its comments
        std::istringstream text(head.text);
        head.text.clear();
        ok = OpenMesh::IO::read_mesh(mesh, text, ".off", opt);
    } else {
        ok = OpenMesh::IO::read_mesh(mesh, path, opt);
    }
    ::omerr().flush();
    std::cerr.rdbuf(saved);
    // a coordinate OpenMesh cannot read derails it: say which, not what it saw next
    bool troubled = !ok || count_of(log.str(), "equal vertices") || count_of(log.str(), "invalid vertex");
    std::string coord = troubled && (ext == "off" || ext == "obj") ? bad_text_coordinate(path, ext) : "";
    if (!coord.empty()) {
        say(err, errlen, std::string(path) + ": " + coord);
        return -1;
    }
    if (!ok) {
        std::string why = log.str();
        while (!why.empty() && (why.back() == '\n' || why.back() == ' '))
            why.pop_back();
        say(err, errlen, std::string(path) + ": cannot be read as " + ext +
                             (why.empty() ? "" : " (" + why + ")"));
        return -1;
    }
    // fewer than declared: the reader stopped at something it could not parse
    if ((head.vertices >= 0 && (long long)mesh.n_vertices() < head.vertices) ||
        (head.faces >= 0 && (long long)mesh.n_faces() + count_of(log.str(), "equal vertices") +
                                    count_of(log.str(), "invalid vertex") < head.faces)) {
        say(err, errlen, std::string(path) + ": the header declares " + std::to_string(head.vertices) +
                             " vertices and " + std::to_string(head.faces) + " faces; " + ext +
                             " reading stopped at " + std::to_string(mesh.n_vertices()) + " and " +
                             std::to_string(mesh.n_faces()) + " (the file is damaged or cut short)");
        return -1;
    }
    int repeated = count_of(log.str(), "equal vertices"), bad = count_of(log.str(), "invalid vertex");
    if (repeated)
        problems.push_back(std::to_string(repeated) + " degenerate faces with a repeated vertex");
    if (bad)
        problems.push_back(bad == 1 ? "1 face refers to a vertex that does not exist"
                                    : std::to_string(bad) + " faces refer to vertices that do not exist");
    int nonmanifold = 0;
    for (auto f : mesh.faces())
        if (mesh.status(f).fixed_nonmanifold())
            nonmanifold++;
    if (nonmanifold)
        problems.push_back("non-manifold edges or vertices: " + std::to_string(nonmanifold) +
                           " faces cannot join the surface as a 2-manifold");
    // drop vertices that no face uses
    int isolated = 0;
    for (auto v : mesh.vertices())
        if (mesh.is_isolated(v)) {
            mesh.delete_vertex(v, false);
            isolated++;
        }
    mesh.garbage_collection();
    if (dropped)
        *dropped = isolated;
    mesh.triangulate();
    m->nv = (int)mesh.n_vertices();
    m->nf = (int)mesh.n_faces();
    m->v = (double *)std::malloc(sizeof(double) * 3 * (m->nv ? m->nv : 1));
    m->f = (int *)std::malloc(sizeof(int) * 3 * (m->nf ? m->nf : 1));
    if (!m->v || !m->f) {
        sgi_trimesh_free(m);
        say(err, errlen, "out of memory");
        return -1;
    }
    for (auto v : mesh.vertices())
        for (int k = 0; k < 3; k++)
            m->v[3 * v.idx() + k] = mesh.point(v)[k];
    for (auto f : mesh.faces()) {
        int k = 0;
        for (auto v : mesh.fv_range(f))
            if (k < 3)
                m->f[3 * f.idx() + k++] = v.idx();
        if (k != 3)
            problems.push_back("face " + std::to_string(f.idx()) + " is not a triangle after triangulation");
    }
    return 0;
}

static int load(const char *path, sgi_trimesh *m, int *dropped, bool parts, char *err,
                size_t errlen)
{
    std::vector<std::string> problems;
    if (read_file(path, m, dropped, problems, err, errlen) < 0)
        return -1;
    if (problems.empty())
        check_arrays(m, problems, parts);
    if (!problems.empty()) {
        say(err, errlen, std::string(path) + ": " + join(problems));
        sgi_trimesh_free(m);
        return -1;
    }
    return 0;
}

extern "C" int sgi_mesh_load(const char *path, sgi_trimesh *m, int *dropped, char *err,
                             size_t errlen)
{
    return load(path, m, dropped, false, err, errlen);
}

extern "C" int sgi_mesh_load_open(const char *path, sgi_trimesh *m, int *dropped, char *err,
                                  size_t errlen)
{
    return load(path, m, dropped, true, err, errlen);
}

extern "C" int sgi_mesh_read_any(const char *path, sgi_trimesh *m, char *err, size_t errlen)
{
    std::vector<std::string> problems;
    if (read_file(path, m, nullptr, problems, err, errlen) < 0)
        return -1;
    for (int i = 0; i < 3 * m->nv; i++)
        if (!std::isfinite(m->v[i])) {
            say(err, errlen, std::string(path) + ": a vertex has a NaN or infinite coordinate");
            sgi_trimesh_free(m);
            return -1;
        }
    if (m->nf == 0) {
        say(err, errlen, std::string(path) + ": the mesh has no faces");
        sgi_trimesh_free(m);
        return -1;
    }
    return 0;
}

extern "C" void sgi_trimesh_free(sgi_trimesh *m)
{
    std::free(m->v);
    std::free(m->f);
    m->v = nullptr;
    m->f = nullptr;
    m->nv = m->nf = 0;
}

extern "C" int sgi_trimesh_face_adjacency(const sgi_trimesh *m, int *adj)
{
    Tri t;
    std::vector<Tri::VertexHandle> vh(m->nv);
    for (int i = 0; i < m->nv; i++)
        vh[i] = t.add_vertex(Tri::Point(m->v[3 * i], m->v[3 * i + 1], m->v[3 * i + 2]));
    for (int f = 0; f < m->nf; f++)
        if (!t.add_face(vh[m->f[3 * f]], vh[m->f[3 * f + 1]], vh[m->f[3 * f + 2]]).is_valid())
            return -1;
    for (auto f : t.faces())
        for (auto h : t.fh_range(f)) {
            // the halfedge from f[i] to f[i+1] gives slot i
            int a = t.from_vertex_handle(h).idx();
            int i = m->f[3 * f.idx()] == a ? 0 : m->f[3 * f.idx() + 1] == a ? 1 : 2;
            auto g = t.opposite_face_handle(h);
            adj[3 * f.idx() + i] = g.is_valid() ? g.idx() : -1;
        }
    return 0;
}
