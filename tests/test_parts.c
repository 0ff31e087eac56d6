/* test_parts - shapes of several parts and with holes: the mesh split
 * into parts and its holes closed, the hole mask chosen on the image, coded
 * and applied by the decoder, and version 4 part streams, whole, cut and
 * hostile. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cmocka.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#include "bitstream.h"
#include "helpers.h"
#include "hole_mask.h"
#include "mask_coder.h"
#include "mesh_encode.h"
#include "mesh_to_gim.h"
#include "parts_encode.h"
#include "reproject.h"
#include "sgi_decoder.h"
#include "sgi_mesh.h"

/* ---- meshes --------------------------------------------------------- */

/* A latitude-longitude sphere of `rings` x `segs` about c, radius r:
 * vertex 0 the north pole, 1 the south, then the rings; the faces of the
 * top `cut_top` and bottom `cut_bottom` bands are left out (holes). */
static void sphere(sgi_trimesh *m, int rings, int segs, const double c[3], double r, int cut_top,
                   int cut_bottom)
{
    int nv = 2 + (rings - 1) * segs;
    m->v = malloc(sizeof(double) * 3 * (size_t)nv);
    m->f = malloc(sizeof(int) * 3 * (size_t)(2 * rings * segs));
    m->nv = nv;
    m->nf = 0;
    double pole[2][3] = {{0, 0, 1}, {0, 0, -1}};
    for (int p = 0; p < 2; p++)
        for (int k = 0; k < 3; k++)
            m->v[3 * p + k] = c[k] + r * pole[p][k];
    for (int i = 1; i < rings; i++)
        for (int j = 0; j < segs; j++) {
            double th = M_PI * i / rings, ph = 2 * M_PI * j / segs;
            double *v = m->v + 3 * (2 + (i - 1) * segs + j);
            v[0] = c[0] + r * sin(th) * cos(ph);
            v[1] = c[1] + r * sin(th) * sin(ph);
            v[2] = c[2] + r * cos(th);
        }
#define RV(i, j) (2 + ((i) - 1) * segs + ((j) % segs))
    for (int j = 0; j < segs; j++) {
        int *f = m->f + 3 * m->nf;
        if (cut_top < 1) {
            f[0] = 0, f[1] = RV(1, j), f[2] = RV(1, j + 1);
            f += 3, m->nf++;
        }
        if (cut_bottom < 1) {
            f[0] = 1, f[1] = RV(rings - 1, j + 1), f[2] = RV(rings - 1, j);
            m->nf++;
        }
    }
    for (int i = 1; i < rings - 1; i++) {
        if (i < cut_top || rings - 1 - i < cut_bottom)
            continue;
        for (int j = 0; j < segs; j++) {
            int *f = m->f + 3 * m->nf;
            int a = RV(i, j), b = RV(i, j + 1), cc = RV(i + 1, j), d = RV(i + 1, j + 1);
            f[0] = a, f[1] = cc, f[2] = b, f[3] = b, f[4] = cc, f[5] = d;
            m->nf += 2;
        }
    }
#undef RV
    /* drop the poles no face uses any more */
    int *used = calloc((size_t)nv, sizeof(int)), k = 0;
    for (int i = 0; i < 3 * m->nf; i++)
        used[m->f[i]] = 1;
    for (int v = 0; v < nv; v++)
        if (used[v]) {
            memmove(m->v + 3 * k, m->v + 3 * v, 3 * sizeof(double));
            used[v] = k++;
        }
    for (int i = 0; i < 3 * m->nf; i++)
        m->f[i] = used[m->f[i]];
    m->nv = k;
    free(used);
}

/* a and b side by side as one mesh */
static sgi_trimesh join(const sgi_trimesh *a, const sgi_trimesh *b)
{
    sgi_trimesh m = {a->nv + b->nv, a->nf + b->nf, malloc(sizeof(double) * 3 * (size_t)(a->nv + b->nv)),
                     malloc(sizeof(int) * 3 * (size_t)(a->nf + b->nf))};
    memcpy(m.v, a->v, sizeof(double) * 3 * (size_t)a->nv);
    memcpy(m.v + 3 * a->nv, b->v, sizeof(double) * 3 * (size_t)b->nv);
    memcpy(m.f, a->f, sizeof(int) * 3 * (size_t)a->nf);
    for (int i = 0; i < 3 * b->nf; i++)
        m.f[3 * a->nf + i] = b->f[i] + a->nv;
    return m;
}

static const double origin[3] = {0, 0, 0};

static void one_hole_closed(void **state)
{
    (void)state;
    sgi_trimesh m;
    sphere(&m, 12, 16, origin, 1, 2, 0); /* the pole and its first ring cut away */
    sgi_mesh_part *p;
    char err[512];
    assert_int_equal(sgi_mesh_parts(&m, &p, err, sizeof err), 1);
    assert_int_equal(p->holes, 1);
    assert_int_equal(p->nv_own, m.nv);
    assert_int_equal(p->nf_own, m.nf);
    /* a loop of 16: rings of 8 and 4 inside it, then a fan to a centre; a
     * closed surface, so F = 2V - 4 */
    assert_int_equal(p->mesh.nv, m.nv + 8 + 4 + 1);
    assert_int_equal(p->mesh.nf, 2 * p->mesh.nv - 4);
    assert_int_equal(p->centre[0], p->mesh.nv - 1);
    assert_int_equal(sgi_mesh_validate(&p->mesh, err, sizeof err), 0);
    /* the part's own faces are the mesh's, in order */
    assert_memory_equal(p->mesh.f, m.f, sizeof(int) * 3 * (size_t)m.nf);
    /* the centre sits on the loop's axis, at its height */
    const double *c = p->mesh.v + 3 * p->centre[0];
    assert_true(fabs(c[0]) < 1e-9 && fabs(c[1]) < 1e-9);
    assert_true(fabs(c[2] - cos(M_PI * 2 / 12)) < 1e-9);
    sgi_mesh_parts_free(p, 1);
    sgi_trimesh_free(&m);
}

static void parts_largest_first(void **state)
{
    (void)state;
    sgi_trimesh a, b;
    double far[3] = {5, 0, 0};
    sphere(&a, 6, 8, origin, 1, 0, 0);
    sphere(&b, 10, 12, far, 1, 1, 1); /* a tube: two holes */
    sgi_trimesh m = join(&a, &b);
    sgi_mesh_part *p;
    char err[512];
    assert_int_equal(sgi_mesh_parts(&m, &p, err, sizeof err), 2);
    assert_int_equal(p[0].nf_own, b.nf);
    assert_int_equal(p[0].holes, 2);
    assert_int_equal(p[1].nf_own, a.nf);
    assert_int_equal(p[1].holes, 0);
    /* each part's vertices point back at the mesh's */
    assert_int_equal(p[0].vertex_of[0], a.nv);
    assert_int_equal(p[1].vertex_of[p[1].nv_own - 1], a.nv - 1);
    for (int i = 0; i < 2; i++)
        assert_int_equal(sgi_mesh_validate(&p[i].mesh, err, sizeof err), 0);
    sgi_mesh_parts_free(p, 2);
    sgi_trimesh_free(&m);
    sgi_trimesh_free(&a);
    sgi_trimesh_free(&b);
}

/* a torus of r x s quads, genus 1 */
static sgi_trimesh torus(int r, int s)
{
    sgi_trimesh m = {r * s, 2 * r * s, malloc(sizeof(double) * 3 * (size_t)(r * s)),
                     malloc(sizeof(int) * 6 * (size_t)(r * s))};
    for (int i = 0; i < r; i++)
        for (int j = 0; j < s; j++) {
            double u = 2 * M_PI * i / r, v = 2 * M_PI * j / s, *p = m.v + 3 * (i * s + j);
            p[0] = (2 + cos(v)) * cos(u), p[1] = (2 + cos(v)) * sin(u), p[2] = sin(v);
            int a = i * s + j, b = ((i + 1) % r) * s + j, c = i * s + (j + 1) % s,
                d = ((i + 1) % r) * s + (j + 1) % s, *f = m.f + 6 * a;
            f[0] = a, f[1] = b, f[2] = d, f[3] = a, f[4] = d, f[5] = c;
        }
    return m;
}

static void refused_precisely(void **state)
{
    (void)state;
    char err[512];
    sgi_mesh_part *p = NULL;
    sgi_trimesh t = torus(12, 8), s;
    sphere(&s, 6, 8, origin, 0.5, 0, 0);
    sgi_trimesh m = join(&s, &t);
    assert_int_equal(sgi_mesh_parts(&m, &p, err, sizeof err), -1);
    print_message("%s\n", err);
    assert_non_null(strstr(err, "part 1 of 2 (192 faces) has genus 1"));
    assert_null(strstr(err, "part 2"));
    sgi_trimesh_free(&m);
    sgi_trimesh_free(&t);
    /* two faces that meet at one vertex left out: the boundary passes
     * twice through that vertex */
    sgi_trimesh b;
    sphere(&b, 8, 8, origin, 1, 0, 0);
    int v = -1, drop[2] = {-1, -1};
    for (int f = 0; f < b.nf && drop[1] < 0; f++)
        for (int g = f + 1; g < b.nf && drop[1] < 0; g++) {
            int shared = 0, at = -1;
            for (int i = 0; i < 3; i++)
                for (int j = 0; j < 3; j++)
                    if (b.f[3 * f + i] == b.f[3 * g + j])
                        shared++, at = b.f[3 * f + i];
            if (shared == 1 && at > 1) /* not a pole */
                drop[0] = f, drop[1] = g, v = at;
        }
    assert_true(drop[1] > 0);
    memmove(b.f + 3 * drop[1], b.f + 3 * (drop[1] + 1), sizeof(int) * 3 * (size_t)(b.nf - drop[1] - 1));
    memmove(b.f + 3 * drop[0], b.f + 3 * (drop[0] + 1), sizeof(int) * 3 * (size_t)(b.nf - drop[0] - 1));
    b.nf -= 2;
    assert_int_equal(sgi_mesh_parts(&b, &p, err, sizeof err), -1);
    print_message("%s\n", err);
    char want[128];
    snprintf(want, sizeof want, "boundary touches itself at vertex %d", v);
    assert_non_null(strstr(err, want));
    sgi_trimesh_free(&b);
    sgi_trimesh_free(&s);
}

/* the grid a part gets: 128 triangles a face under 65 x 65 for a part of
 * SGI_FEW_FACES faces or fewer, 32 from 65 up, capped by its share */
static void part_grid_by_faces(void **state)
{
    (void)state;
    assert_int_equal(sgi_part_grid(2, 112, 513), 17);
    assert_int_equal(sgi_part_grid(4, 112, 513), 17);
    assert_int_equal(sgi_part_grid(5, 112, 513), 33);
    assert_int_equal(sgi_part_grid(16, 112, 513), 33);
    assert_int_equal(sgi_part_grid(17, 112, 513), 65);
    assert_int_equal(sgi_part_grid(256, 400, 513), 65);
    assert_int_equal(sgi_part_grid(257, 400, 513), 129);
    assert_int_equal(sgi_part_grid(5000, 400, 513), 129);  /* a share under 600 */
    assert_int_equal(sgi_part_grid(5000, 1999, 513), 257); /* under 2000 */
    assert_int_equal(sgi_part_grid(562, 1999, 513), 129);  /* by its faces */
    assert_int_equal(sgi_part_grid(562, 2000, 513), 513);  /* the whole grid */
    assert_int_equal(sgi_part_grid(2, 3000, 513), 513);
    assert_int_equal(sgi_part_grid(5000, 3000, 513), 513);
    assert_int_equal(sgi_part_grid(5000, 3000, 65), 65);   /* the largest */
}

/* A quad beside a sphere: the quad, closed by its patch, is coded on a
 * 17 x 17 grid, and the file decodes to both parts with the quad's one
 * boundary loop */
static void quad_part_on_a_small_grid(void **state)
{
    (void)state;
    sgi_trimesh a, q = {4, 2, malloc(sizeof(double) * 12), malloc(sizeof(int) * 6)};
    sphere(&a, 6, 8, origin, 1, 0, 0);
    const double v[12] = {3, 0, 0, 5, 0, 0, 5, 0.5, 0, 3, 0.5, 0.2};
    const int f[6] = {0, 1, 2, 0, 2, 3};
    memcpy(q.v, v, sizeof v);
    memcpy(q.f, f, sizeof f);
    sgi_trimesh m = join(&a, &q);
    sgi_mesh_part *p;
    char err[512] = "";
    assert_int_equal(sgi_mesh_parts(&m, &p, err, sizeof err), 2);
    assert_int_equal(p[1].nf_own, 2);
    sgi_mesh_settings ms;
    sgi_gim_defaults(&ms.gim);
    sgi_encode_defaults(&ms.code);
    sgi_param_options params[2];
    sgi_default_params(&ms.gim.param, 600, params);
    ms.params = params, ms.nparams = 1, ms.limb = NULL, ms.rotations = 1, ms.passes = 1;
    sgi_part_report rep[2];
    uint8_t *file;
    size_t len;
    /* the floor: 72 for the sphere (closed), 64 and 16 for its mask for
     * the quad */
    ms.code.max_bytes = 151;
    assert_int_equal(sgi_encode_parts(p, 2, &ms, &file, &len, rep, err, sizeof err), -1);
    assert_non_null(strstr(err, "2 parts need at least 152 bytes"));
    ms.code.max_bytes = 600;
    assert_int_equal(sgi_encode_parts(p, 2, &ms, &file, &len, rep, err, sizeof err), 0);
    assert_int_equal(rep[1].grid, 17);
    assert_int_equal(rep[1].loops, 1);
    sgi_info in;
    assert_int_equal(sgi_read_header(file + rep[0].bytes, len - rep[0].bytes, &in), SGI_OK);
    assert_int_equal(in.part, 1);
    assert_int_equal(in.grid_log2, 4);
    free(file);
    sgi_mesh_parts_free(p, 2);
    sgi_trimesh_free(&m);
    sgi_trimesh_free(&a);
    sgi_trimesh_free(&q);
}

/* ---- the mask on the image ------------------------------------------ */

static void grid_counts(void **state)
{
    (void)state;
    int n = 33, loops, pieces;
    uint8_t *hole = calloc((size_t)n * n, 1);
    assert_int_equal(sgi_grid_surface_counts(NULL, n, &loops, &pieces), 0);
    assert_int_equal(loops, 0);
    assert_int_equal(pieces, 1);
    hole[10 * n + 7] = 1;
    hole[20 * n + 20] = 1;
    assert_int_equal(sgi_grid_surface_counts(hole, n, &loops, &pieces), 0);
    assert_int_equal(loops, 2);
    assert_int_equal(pieces, 1);
    /* four half-meridians from the pole at the centre: no piece cut off */
    memset(hole, 0, (size_t)n * n);
    for (int x = 0; x < n; x++)
        hole[16 * n + x] = hole[x * n + 16] = 1;
    assert_int_equal(sgi_grid_surface_counts(hole, n, &loops, &pieces), 0);
    assert_int_equal(pieces, 1);
    assert_int_equal(loops, 1);
    /* the equator (the diamond between the edges' midpoints): two pieces */
    memset(hole, 0, (size_t)n * n);
    for (int y = 0; y < n; y++)
        for (int x = 0; x < n; x++)
            hole[y * n + x] = abs(x - 16) + abs(y - 16) == 16;
    assert_int_equal(sgi_grid_surface_counts(hole, n, &loops, &pieces), 0);
    assert_int_equal(pieces, 2);
    assert_int_equal(loops, 2);
    free(hole);
}

/* the sphere with one hole, parametrized: the mask finds the hole and the
 * masked grid has one boundary loop, every masked sample far from the
 * part's own faces or nearest the patch's centre */
static void mask_finds_the_hole(void **state)
{
    (void)state;
    sgi_trimesh m;
    sphere(&m, 16, 24, origin, 1, 3, 0);
    sgi_mesh_part *p;
    char err[512];
    assert_int_equal(sgi_mesh_parts(&m, &p, err, sizeof err), 1);
    sgi_gim_options o;
    sgi_gim_defaults(&o);
    o.size = 65;
    int n = o.size;
    float *xyz = malloc(sizeof(float) * 3 * (size_t)n * n);
    assert_int_equal(sgi_mesh_to_gim(&p->mesh, &o, xyz, NULL, NULL, err, sizeof err), 0);
    uint8_t *hole = malloc((size_t)n * n);
    sgi_hole_mask_stats st;
    assert_int_equal(sgi_hole_mask(p, xyz, NULL, n, 1.0, hole, &st), 0);
    assert_int_equal(st.holes, 1);
    assert_true(st.masked > 0);
    int loops, pieces;
    assert_int_equal(sgi_grid_surface_counts(hole, n, &loops, &pieces), 0);
    assert_int_equal(loops, 1);
    assert_int_equal(pieces, 1);
    /* the cap cut away is the flat fan at z = cos(3 pi / 16), out to a
     * radius of sin(3 pi / 16): every masked sample lies near it, every
     * sample well inside it is masked */
    double zc = cos(M_PI * 3 / 16), rc = sin(M_PI * 3 / 16);
    long inside = 0, masked_inside = 0;
    for (int i = 0; i < n * n; i++) {
        double z = xyz[3 * i + 2], r = hypot(xyz[3 * i], xyz[3 * i + 1]);
        if (hole[i])
            assert_true(z > cos(M_PI * 4 / 16));
        if (fabs(z - zc) < 1e-5 && r < 0.7 * rc)
            inside++, masked_inside += hole[i];
    }
    assert_true(inside > 0);
    assert_int_equal(masked_inside, inside);
    free(hole);
    free(xyz);
    sgi_mesh_parts_free(p, 1);
    sgi_trimesh_free(&m);
}

/* part p remeshed onto an n x n image: xyz and each sample's face */
static void part_image(const sgi_mesh_part *p, int n, float *xyz, int *face)
{
    sgi_gim_options o;
    sgi_gim_defaults(&o);
    o.size = n;
    sgi_remesher r;
    sgi_gim_stats st;
    char err[256];
    double *sph = malloc(sizeof(double) * 3 * (size_t)p->mesh.nv);
    assert_int_equal(sgi_mesh_to_remesher(&p->mesh, &o, 1, sph, &r, &st, err, sizeof err), 0);
    assert_int_equal(sgi_gim_image(&r, 0, xyz, face, &st, err, sizeof err), 0);
    sgi_remesher_free(&r);
    free(sph);
}

/* mesh m as one part remeshed onto an n x n image, with room for its
 * hole mask: what the mask tests start from */
typedef struct {
    sgi_mesh_part *p;
    int n;
    float *xyz;
    int *face;
    uint8_t *hole;
} part_grid_t;

static void part_grid_init(const sgi_trimesh *m, int n, part_grid_t *g)
{
    char err[512];
    assert_int_equal(sgi_mesh_parts(m, &g->p, err, sizeof err), 1);
    g->n = n;
    g->xyz = malloc(sizeof(float) * 3 * (size_t)n * n);
    g->face = malloc(sizeof(int) * (size_t)n * n);
    g->hole = malloc((size_t)n * n);
    part_image(g->p, n, g->xyz, g->face);
}

static void part_grid_free(part_grid_t *g)
{
    free(g->hole);
    free(g->face);
    free(g->xyz);
    sgi_mesh_parts_free(g->p, 1);
}

/* the largest count of boundary edges at one vertex of the grid's surface
 * with the hole samples' triangles dropped, as a decoder builds it (2 on a
 * surface; a vertex where two fans meet has 4) */
static int most_boundary_edges(const float *xyz, const uint8_t *hole, int n)
{
    gim g = {n, malloc(sizeof(float) * 3 * (size_t)n * n)};
    memcpy(g.xyz, xyz, sizeof(float) * 3 * (size_t)n * n);
    for (int i = 0; i < n * n; i++)
        if (hole[i])
            g.xyz[3 * i] = g.xyz[3 * i + 1] = g.xyz[3 * i + 2] = NAN;
    gim_mesh d;
    assert_int_equal(gim_to_mesh(&g, &d), 0);
    /* each undirected edge's uses, by sorting its vertex pairs */
    long ne = 3L * d.nf;
    long long *e = malloc(sizeof(long long) * (size_t)ne);
    for (long i = 0; i < ne; i++) {
        long long a = d.f[i], b = d.f[i % 3 == 2 ? i - 2 : i + 1];
        e[i] = a < b ? a * d.nv + b : b * d.nv + a;
    }
    for (long i = 1; i < ne; i++) /* insertion sort: the grids are small */
        for (long j = i; j > 0 && e[j - 1] > e[j]; j--) {
            long long t = e[j];
            e[j] = e[j - 1], e[j - 1] = t;
        }
    int *count = calloc((size_t)d.nv, sizeof(int)), most = 0;
    for (long i = 0; i < ne; i++)
        if ((i == 0 || e[i - 1] != e[i]) && (i + 1 == ne || e[i + 1] != e[i])) {
            int a = (int)(e[i] / d.nv), b = (int)(e[i] % d.nv);
            count[a]++, count[b]++;
            most = count[a] > most ? count[a] : most;
            most = count[b] > most ? count[b] : most;
        }
    free(count);
    free(e);
    gim_mesh_free(&d);
    gim_free(&g);
    return most;
}

/* A hole smaller than half a sample spacing, which no sample lies far
 * inside, still gets its hole sample, the one nearest the patch's centre:
 * the decode keeps the hole. */
/* the patch kept beyond the rim: a spacing up to 3000 bytes, half from
 * 12000, shrinking between */
static void rim_keep_by_budget(void **state)
{
    (void)state;
    assert_true(sgi_rim_keep(800) == 1.0 && sgi_rim_keep(3000) == 1.0);
    assert_true(sgi_rim_keep(12000) == 0.5 && sgi_rim_keep(48000) == 0.5);
    double last = 1.0;
    for (size_t b = 3100; b < 12000; b += 100) {
        double k = sgi_rim_keep(b);
        assert_true(k < last && k > 0.5);
        last = k;
    }
    assert_true(fabs(sgi_rim_keep(6000) - 0.75) < 1e-9);
}

static void mask_keeps_a_tiny_hole(void **state)
{
    (void)state;
    sgi_trimesh m;
    sphere(&m, 128, 24, origin, 1, 1, 0); /* the pole's fan: a radius of 0.025 */
    part_grid_t g;
    part_grid_init(&m, 65, &g); /* half a spacing: 0.028 */
    sgi_hole_mask_stats st;
    assert_int_equal(sgi_hole_mask(g.p, g.xyz, g.face, g.n, 1.0, g.hole, &st), 0);
    assert_int_equal(st.holes, 1);
    assert_true(st.masked >= 1);
    part_grid_free(&g);
    sgi_trimesh_free(&m);
}

/* The choices' samples each way: a small part's 65 x 65 decode gets a
 * quarter of them (its 8,192 triangles), from 129 x 129 up every image
 * the full 100,000, as before; never more as the grid shrinks. */
static void choice_samples_by_grid(void **state)
{
    (void)state;
    assert_int_equal(sgi_choice_samples(65), 25600);
    assert_int_equal(sgi_choice_samples(129), SGI_CHOICE_SAMPLES);
    assert_int_equal(sgi_choice_samples(513), SGI_CHOICE_SAMPLES);
    assert_int_equal(sgi_choice_samples(1025), SGI_CHOICE_SAMPLES);
    for (int n = 9; n < 1025; n = 2 * n - 1)
        assert_true(sgi_choice_samples(n) <= sgi_choice_samples(2 * n - 1));
}

/* ---- what the reprojection works against ------------------------------ */

/* a sphere cut open at a pole, remeshed 65 x 65, its mask with a whole
 * sample spacing of patch kept at the rim, and the target a part's passes
 * work against: its closed mesh, its own faces (no patches), its holes */
typedef struct {
    sgi_trimesh m, own;
    part_grid_t pg;
    size_t count;
    sgi_target t;
} holed_sphere_t;

static void holed_sphere_init(holed_sphere_t *h)
{
    sphere(&h->m, 12, 16, origin, 1, 3, 0);
    part_grid_init(&h->m, 65, &h->pg);
    sgi_hole_mask_stats st;
    assert_int_equal(sgi_hole_mask(h->pg.p, h->pg.xyz, h->pg.face, h->pg.n, 1.0, h->pg.hole, &st), 0);
    assert_true(st.masked >= 10);
    h->own = sgi_part_own(h->pg.p);
    h->count = (size_t)h->pg.n * h->pg.n;
    h->t = (sgi_target){.surface = &h->pg.p->mesh, .own = &h->own, .hole = h->pg.hole};
}

static void holed_sphere_free(holed_sphere_t *h)
{
    part_grid_free(&h->pg);
    sgi_trimesh_free(&h->m);
}

/* A pass moves the samples onto the surface (those in the sphere's own
 * faces onto the sphere, and past it inward), but those in a hole stay
 * where the decode put them: the patch is no detail to code. */
static void reprojection_leaves_holes(void **state)
{
    (void)state;
    holed_sphere_t h;
    holed_sphere_init(&h);
    gim dec = {h.pg.n, malloc(sizeof(float) * 3 * h.count)};
    float *out = malloc(sizeof(float) * 3 * h.count);
    for (size_t i = 0; i < 3 * h.count; i++)
        dec.xyz[i] = 1.2f * h.pg.xyz[i]; /* a decode fallen outside the surface */
    assert_int_equal(sgi_reproject(&h.t, &dec, out), 0);
    long kept = 0, moved = 0, holes = 0;
    for (size_t i = 0; i < h.count; i++) {
        const float *q = out + 3 * i, *d = dec.xyz + 3 * i;
        double r = sqrt((double)q[0] * q[0] + (double)q[1] * q[1] + (double)q[2] * q[2]);
        int same = q[0] == d[0] && q[1] == d[1] && q[2] == d[2];
        holes += h.pg.hole[i];
        if (h.pg.hole[i])
            kept += same;
        else /* onto the sphere */
            moved += !same && (h.pg.face[i] >= h.pg.p->nf_own || (r > 0.9 && r < 1));
    }
    assert_int_equal(kept, holes);
    assert_int_equal(moved, (long)h.count - holes);
    free(out);
    free(dec.xyz);
    holed_sphere_free(&h);
}

/* A decode is measured on the part's own faces with its holes dropped:
 * its samples in the hole can be anywhere, the figure is the same; the
 * same image measured against the closed mesh sees them. */
static void measure_ignores_patches(void **state)
{
    (void)state;
    holed_sphere_t h;
    holed_sphere_init(&h);
    gim dec = {h.pg.n, h.pg.xyz};
    double before = sgi_target_psnr(&h.t, &dec);
    for (size_t i = 0; i < h.count; i++)
        if (h.pg.hole[i])
            for (int c = 0; c < 3; c++)
                h.pg.xyz[3 * i + c] *= 3; /* far off the patch */
    double after = sgi_target_psnr(&h.t, &dec);
    double closed = sgi_target_psnr(&(sgi_target){.surface = &h.pg.p->mesh}, &dec);
    print_message("holes dropped %.2f dB, moved %.2f; against the closed mesh %.2f\n", before,
                  after, closed);
    assert_true(before > 40);
    assert_true(before == after);
    assert_true(closed < before - 20);
    holed_sphere_free(&h);
}

/* A flat open sheet: its patch lies on the sheet itself, where a sample's
 * place cannot tell the two apart, and its face does.  About half the
 * image samples the patch, and the mask holds exactly the samples in patch
 * faces off the rim: the decode is the sheet, not the sheet twice. */
static void mask_of_a_flat_sheet(void **state)
{
    (void)state;
    enum { K = 17 };
    sgi_trimesh m = {K * K, 2 * (K - 1) * (K - 1), malloc(sizeof(double) * 3 * K * K),
                     malloc(sizeof(int) * 6 * (K - 1) * (K - 1))};
    for (int y = 0; y < K; y++)
        for (int x = 0; x < K; x++) {
            double *v = m.v + 3 * (y * K + x);
            v[0] = x / (K - 1.0), v[1] = y / (K - 1.0), v[2] = 0;
        }
    for (int y = 0, *f = m.f; y < K - 1; y++)
        for (int x = 0; x < K - 1; x++, f += 6) {
            int a = y * K + x, b = a + 1, c = a + K, d = c + 1;
            int q[6] = {a, b, d, a, d, c};
            memcpy(f, q, sizeof q);
        }
    part_grid_t g;
    part_grid_init(&m, 65, &g);
    sgi_hole_mask_stats st;
    assert_int_equal(sgi_hole_mask(g.p, g.xyz, g.face, g.n, 1.0, g.hole, &st), 0);
    assert_int_equal(st.holes, 1);
    long in_patch = 0, deep = 0, deep_masked = 0, rim = 0, rim_masked = 0;
    for (int i = 0; i < g.n * g.n; i++) {
        int patch = g.face[i] >= g.p->nf_own;
        in_patch += patch;
        if (g.hole[i])
            assert_true(patch || i == 0); /* (or the centre's sample) */
        /* more than a spacing inside the square's rim */
        double e = fmin(fmin(g.xyz[3 * i], 1 - g.xyz[3 * i]), fmin(g.xyz[3 * i + 1], 1 - g.xyz[3 * i + 1]));
        if (patch && e > 2.0 / (g.n - 1)) {
            deep++;
            deep_masked += g.hole[i];
        }
        /* at the rim, within a sixth of the spacing (0.022) the mask
         * leaves a patch sample, so that the decoded boundary reaches it */
        if (patch && e < 0.004) {
            rim++;
            rim_masked += g.hole[i];
        }
    }
    assert_true(rim > 8);
    assert_true(rim_masked < rim / 4);
    assert_true(in_patch > g.n * g.n / 4 && in_patch < 3 * g.n * g.n / 4);
    assert_true(deep > g.n * g.n / 8);
    assert_int_equal(deep_masked, deep);
    part_grid_free(&g);
    sgi_trimesh_free(&m);
}

/* A sphere cut open at its north pole, remeshed 65 x 65 into g; returns
 * a sample of its southern half (z nearest -0.6), away from the image's
 * edges: far from the hole. */
static int cut_sphere_grid(sgi_trimesh *m, part_grid_t *g)
{
    sphere(m, 16, 24, origin, 1, 3, 0);
    part_grid_init(m, 65, g);
    int at = (g->n / 2) * g->n + g->n / 2;
    for (int y = 8; y < g->n - 8; y++)
        for (int x = 8; x < g->n - 8; x++)
            if (fabs(g->xyz[3 * (y * g->n + x) + 2] + 0.6) < fabs(g->xyz[3 * at + 2] + 0.6))
                at = y * g->n + x;
    return at;
}

/* Holes that meet at a corner would leave a vertex where two fans of
 * triangles meet: the mask grows until the decoded grid is a surface. */
static void mask_leaves_no_pinch(void **state)
{
    (void)state;
    sgi_trimesh m;
    part_grid_t g;
    /* pairs of patch samples two apart on a row, far from the hole: the
     * triangles around each touch only at the sample between them, which
     * two fans of kept triangles then meet at (wherever the grid's
     * diagonals run); around a sample of the southern half */
    int at = cut_sphere_grid(&m, &g);
    int cx = at % g.n, cy = at / g.n, marked = 0;
    for (int k = -1; k <= 1; k++)
        for (int d = 0; d <= 2; d += 2) {
            int x = cx + 6 * k + d, y = cy;
            if (x > 0 && x < g.n - 1) {
                g.face[y * g.n + x] = g.p->nf_own;
                marked++;
            }
        }
    assert_true(marked >= 4);
    sgi_hole_mask_stats st;
    assert_int_equal(sgi_hole_mask(g.p, g.xyz, g.face, g.n, 1.0, g.hole, &st), 0);
    assert_true(most_boundary_edges(g.xyz, g.hole, g.n) <= 2);
    part_grid_free(&g);
    sgi_trimesh_free(&m);
}

/* Samples of a patch face apart from their patch (a wall thinner than a
 * spacing puts some of the far side there: blade) would open a hole the
 * mesh lacks: the mask leaves out a piece that holds no patch centre, and
 * the decode has the mesh's one hole. */
static void mask_opens_no_extra_hole(void **state)
{
    (void)state;
    sgi_trimesh m;
    part_grid_t g;
    /* a 3 x 3 block of samples in the southern half, far from the hole */
    int at = cut_sphere_grid(&m, &g);
    int cx = at % g.n, cy = at / g.n;
    for (int y = cy - 1; y <= cy + 1; y++)
        for (int x = cx - 1; x <= cx + 1; x++)
            g.face[y * g.n + x] = g.p->nf_own;
    sgi_hole_mask_stats st;
    assert_int_equal(sgi_hole_mask(g.p, g.xyz, g.face, g.n, 1.0, g.hole, &st), 0);
    assert_int_equal(st.holes, 1);
    assert_int_equal(g.hole[at], 0);
    int loops, pieces;
    assert_int_equal(sgi_grid_surface_counts(g.hole, g.n, &loops, &pieces), 0);
    assert_int_equal(loops, 1);
    assert_int_equal(pieces, 1);
    assert_true(st.masked >= 10); /* the real hole is still there */
    part_grid_free(&g);
    sgi_trimesh_free(&m);
}

/* Off the origin, with half of it a hole, a shape's volume has the wrong
 * sign for its orientation: a decode with holes is turned as every closed
 * one is, whatever its volume says. */
static void holed_decode_outward_off_centre(void **state)
{
    (void)state;
    gim g = th_shape(GIM_SPHERE, 33);
    for (int i = 0; i < 33 * 33; i++) {
        float *q = g.xyz + 3 * i;
        if (q[0] > 0.1f)
            q[0] = q[1] = q[2] = NAN;
        else
            q[0] += 10;
    }
    gim_mesh d;
    assert_int_equal(gim_to_mesh(&g, &d), 0);
    assert_true(d.nf > 100);
    for (int f = 0; f < d.nf; f++) {
        const float *a = d.v + 3 * d.f[3 * f], *b = d.v + 3 * d.f[3 * f + 1], *c = d.v + 3 * d.f[3 * f + 2];
        double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
        double nrm[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
        double o[3] = {(a[0] + b[0] + c[0]) / 3 - 10, (a[1] + b[1] + c[1]) / 3, (a[2] + b[2] + c[2]) / 3};
        assert_true(nrm[0] * o[0] + nrm[1] * o[1] + nrm[2] * o[2] > 0);
    }
    gim_mesh_free(&d);
    gim_free(&g);
}

/* A decoded image with holes keeps the mesh's orientation: a sphere's
 * faces, a few samples in a hole, all face outward, and the hole's
 * triangles and samples are gone. */
static void holed_decode_outward(void **state)
{
    (void)state;
    gim g = th_shape(GIM_SPHERE, 33);
    const int holes[3] = {5 * 33 + 7, 20 * 33 + 11, 16 * 33 + 16};
    for (int i = 0; i < 3; i++)
        g.xyz[3 * holes[i]] = g.xyz[3 * holes[i] + 1] = g.xyz[3 * holes[i] + 2] = NAN;
    gim_mesh whole, holed;
    gim g2 = th_shape(GIM_SPHERE, 33);
    assert_int_equal(gim_to_mesh(&g2, &whole), 0);
    assert_int_equal(gim_to_mesh(&g, &holed), 0);
    assert_int_equal(holed.nv, whole.nv - 3);
    /* two samples of six triangles, the pole at the centre of four */
    assert_int_equal(holed.nf, whole.nf - 6 - 6 - 4);
    for (int f = 0; f < holed.nf; f++) {
        const float *a = holed.v + 3 * holed.f[3 * f], *b = holed.v + 3 * holed.f[3 * f + 1],
                    *c = holed.v + 3 * holed.f[3 * f + 2];
        double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
        double n[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
        assert_true(n[0] * (a[0] + b[0] + c[0]) + n[1] * (a[1] + b[1] + c[1]) + n[2] * (a[2] + b[2] + c[2]) > 0);
        for (int k = 0; k < 9; k++)
            assert_false(isnan(holed.v[3 * holed.f[3 * f + k / 3] + k % 3]));
    }
    gim_mesh_free(&whole);
    gim_mesh_free(&holed);
    gim_free(&g);
    gim_free(&g2);
}

/* ---- part streams ------------------------------------------------------ */

static uint8_t *v3;
static size_t v3_len;

static int setup(void **state)
{
    (void)state;
    v3 = th_encode_shape(GIM_BLOB, 65, 2500, 0, &v3_len);
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    free(v3);
    return 0;
}

/* a disk of hole samples on an m-grid, and another at its edge */
static uint8_t *disk_mask(unsigned m)
{
    uint32_t w = (1u << m) + 1u;
    uint8_t *h = calloc((size_t)w * w, 1);
    for (uint32_t y = 0; y < w; y++)
        for (uint32_t x = 0; x < w; x++) {
            double dx = x - 0.3 * w, dy = y - 0.6 * w, ex = x - 0.9 * w, ey = y - 0.1 * w;
            h[y * w + x] = dx * dx + dy * dy < 0.02 * w * w || ex * ex + ey * ey < 0.01 * w * w;
        }
    return h;
}

static uint8_t *part_with(unsigned part, unsigned parts, const uint8_t *hole, unsigned m,
                          size_t *len)
{
    size_t mlen = 0;
    uint8_t *mask = hole ? sgi_mask_encode(hole, m, &mlen) : NULL;
    uint8_t *s = sgi_write_part(v3, v3_len, part, parts, hole ? m : 0, mask, mlen, len);
    assert_non_null(s);
    free(mask);
    return s;
}

static void plain_part_decodes_as_v3(void **state)
{
    (void)state;
    size_t len;
    uint8_t *s = part_with(0, 1, NULL, 0, &len);
    assert_int_equal(len, v3_len + sgi_part_overhead(0));
    sgi_info in;
    assert_int_equal(sgi_read_header(s, len, &in), SGI_OK);
    assert_int_equal(in.version, SGI_VERSION_PARTS);
    assert_int_equal(in.parts, 1);
    th_decode_result a = th_decode(v3, v3_len, SGI_LEVEL_FINEST, 0, 0),
                     b = th_decode(s, len, SGI_LEVEL_FINEST, 0, 37);
    assert_int_equal(b.status, SGI_OK);
    assert_true(b.guards_intact);
    assert_memory_equal(a.image.xyz, b.image.xyz, sizeof(float) * 3 * 65 * 65);
    th_result_free(&a);
    th_result_free(&b);
    free(s);
}

/* the decoder's rule, written out: sample (x, y) of a 2^G+1 grid is in a
 * hole when a hole of the 2^m+1 mask lies within half the coarser spacing */
static int expect_hole(const uint8_t *hole, unsigned m, unsigned G, int x, int y)
{
    int w = (1 << m) + 1, F = m > G ? (int)m : (int)G;
    double s = 1.0 / (1 << (m < G ? m : G)) / 2 + 1e-12, px = (double)x / (1 << G),
           py = (double)y / (1 << G);
    for (int j = 0; j < w; j++)
        for (int i = 0; i < w; i++)
            if (hole[j * w + i] && fabs((double)i / (1 << m) - px) <= s &&
                fabs((double)j / (1 << m) - py) <= s)
                return 1;
    (void)F;
    return 0;
}

static void mask_applied_at_every_level(void **state)
{
    (void)state;
    for (unsigned m = 4; m <= 6; m++) {
        uint8_t *hole = disk_mask(m);
        size_t len;
        uint8_t *s = part_with(0, 1, hole, m, &len);
        sgi_info in;
        assert_int_equal(sgi_read_header(s, len, &in), SGI_OK);
        assert_int_equal(in.mask_log2, m);
        for (unsigned level = in.levels; level + 2 >= in.levels; level--) {
            th_decode_result r = th_decode(s, len, level, 0, -1);
            assert_int_equal(r.status, SGI_OK);
            assert_true(r.guards_intact);
            unsigned G = in.grid_log2 - in.levels + level;
            int n = (int)r.grid, holes = 0;
            for (int y = 0; y < n; y++)
                for (int x = 0; x < n; x++) {
                    int h = isnan(r.image.xyz[3 * (y * n + x)]);
                    assert_int_equal(h, expect_hole(hole, m, G, x, y));
                    holes += h;
                }
            assert_true(holes > 0 && holes < n * n / 2);
            th_result_free(&r);
        }
        free(s);
        free(hole);
    }
}


/* a 12 x 24 sphere coded on a 65 x 65 grid at `bytes`, with the two
 * default parametrizations' settings */
static void sphere_coding(sgi_trimesh *m, sgi_gim_options *go, sgi_encode_params *cp,
                          sgi_param_options params[2], size_t bytes)
{
    sphere(m, 12, 24, origin, 1, 0, 0);
    sgi_gim_defaults(go);
    go->size = 65;
    sgi_encode_defaults(cp);
    cp->max_bytes = bytes;
    sgi_default_params(&go->param, bytes, params);
}

/* The parallel parametrizations wait for each other's first coding: one
 * that fails before it (here its options are refused) must not hold the
 * other back, which codes its passes alone (before the fix the encode
 * waited for ever: the alarm fails it) */
static void failed_parametrization_holds_none_back(void **state)
{
    (void)state;
    sgi_trimesh m;
    sgi_gim_options go;
    sgi_encode_params cp;
    sgi_param_options params[2];
    sphere_coding(&m, &go, &cp, params, 1500);
    params[1].barrier = -1; /* refused at once */
    sgi_mesh_stream out;
    char err[256] = "";
    alarm(60);
    int rc = sgi_encode_mesh(&m, &go, &cp, params, 2, NULL, 1, 1, NULL, &out, err, sizeof err);
    alarm(0);
    assert_int_equal(rc, 0);
    assert_int_equal(out.count, 2);
    assert_true(out.cand[0].ok && !out.cand[1].ok);
    assert_non_null(strstr(out.cand[1].err, "barrier -1"));
    assert_int_equal(out.kept, 0);
    assert_true(out.cand[0].rp.passes[SGI_START_WHOLE] > 0 && !out.cand[0].rp.dropped);
    sgi_mesh_stream_free(&out);
    sgi_trimesh_free(&m);
}

/* The half start runs only when half the stream holds its header and
 * coarsest level: below that its cut decodes to about a point, and
 * measuring such a decode tested every triangle for every sample (a small
 * part of bones took 4.5 s for 0.5) */
static void half_start_needs_the_coarsest_level(void **state)
{
    (void)state;
    const size_t budgets[2] = {90, 1500};
    for (int b = 0; b < 2; b++) {
        sgi_trimesh m;
        sgi_gim_options go;
        sgi_encode_params cp;
        sgi_param_options params[2];
        sphere_coding(&m, &go, &cp, params, budgets[b]);
        sgi_mesh_stream out;
        char err[256] = "";
        assert_int_equal(sgi_encode_mesh(&m, &go, &cp, params, 1, NULL, 1, 1, NULL, &out, err, sizeof err), 0);
        const sgi_candidate *k = &out.cand[out.kept];
        size_t whole = k->code.header_bytes + k->code.packet_bytes[0];
        assert_true(k->rp.passes[SGI_START_WHOLE] > 0);
        if (b == 0) {
            assert_true(out.len / 2 < whole);
            assert_int_equal(k->rp.passes[SGI_START_HALF], 0);
        } else {
            assert_true(out.len / 2 >= whole);
            assert_true(k->rp.passes[SGI_START_HALF] > 0);
        }
        sgi_mesh_stream_free(&out);
        sgi_trimesh_free(&m);
    }
}

/* a side hook that adds nothing: the stream alone, no sample in a hole */
static long nothing_beside(void *ctx, const float *xyz, const int *face, int n, uint8_t *hole)
{
    (void)ctx, (void)xyz, (void)face;
    memset(hole, 0, (size_t)n * (size_t)n);
    return 0;
}

/* mesh m coded with params (2), go and cp, the remeshings kept in cache
 * (or not: NULL); the stream into *s, *len, and whether the first job
 * took its remesher from the cache (no seconds spent parametrizing) */
static int code_with_cache(const sgi_trimesh *m, const sgi_gim_options *go, const sgi_encode_params *cp,
                           const sgi_param_options *params, sgi_remesh_cache *cache, uint8_t **s,
                           size_t *len)
{
    sgi_side_data side = {nothing_beside, NULL, NULL, cache};
    sgi_mesh_stream out;
    char err[256] = "";
    assert_int_equal(sgi_encode_mesh(m, go, cp, params, 2, NULL, 1, 1, &side, &out, err, sizeof err), 0);
    *s = malloc(out.len);
    memcpy(*s, out.stream, out.len);
    *len = out.len;
    int taken = out.cand[0].gim.param.seconds_embed == 0;
    sgi_mesh_stream_free(&out);
    return taken;
}

/* A coding of the same mesh with the same grid and options takes the
 * remeshing the coding before kept, and codes the same bytes; one with
 * other options or another grid remeshes again, as it would with no cache */
static void remeshings_kept_between_codings(void **state)
{
    (void)state;
    sgi_trimesh m;
    sgi_gim_options go;
    sgi_encode_params cp;
    sgi_param_options params[2];
    sphere_coding(&m, &go, &cp, params, 600);
    sgi_remesh_cache cache;
    memset(&cache, 0, sizeof cache);
    uint8_t *a, *b, *c, *d;
    size_t la, lb, lc, ld;
    assert_false(code_with_cache(&m, &go, &cp, params, &cache, &a, &la));
    assert_true(cache.slot[0].sphere && cache.slot[1].sphere);
    assert_true(code_with_cache(&m, &go, &cp, params, &cache, &b, &lb));
    assert_int_equal(la, lb);
    assert_memory_equal(a, b, la);
    /* other normals, then another grid: each as coded without the cache */
    for (int k = 0; k < 2; k++) {
        if (k == 0)
            params[0].normals *= 2, params[1].normals *= 2;
        else
            go.size = 33;
        assert_false(code_with_cache(&m, &go, &cp, params, &cache, &c, &lc));
        assert_false(code_with_cache(&m, &go, &cp, params, NULL, &d, &ld));
        assert_int_equal(lc, ld);
        assert_memory_equal(c, d, lc);
        free(c), free(d);
    }
    sgi_remesh_cache_free(&cache);
    free(a), free(b);
    sgi_trimesh_free(&m);
}

static void two_parts_fed_as_one(void **state)
{
    (void)state;
    uint8_t *hole = disk_mask(6);
    size_t l0, l1;
    uint8_t *p0 = part_with(0, 2, hole, 6, &l0), *p1 = part_with(1, 2, NULL, 0, &l1);
    uint8_t *file = malloc(l0 + l1);
    memcpy(file, p0, l0);
    memcpy(file + l0, p1, l1);
    static int32_t buf[65 * 65 * 3];
    sgi_decoder d;
    sgi_image img;
    size_t used;
    assert_int_equal(sgi_decoder_init(&d, buf, sizeof buf, SGI_LEVEL_FINEST), SGI_OK);
    assert_int_equal(sgi_decoder_feed_part(&d, file, l0 + l1, &used), SGI_OK);
    assert_int_equal(used, l0);
    /* the part is complete: more bytes are not taken */
    assert_int_equal(sgi_decoder_feed_part(&d, file + used, l1, &used), SGI_OK);
    assert_int_equal(used, 0);
    assert_int_equal(sgi_decoder_finish(&d, &img), SGI_OK);
    assert_int_equal(img.info->part, 0);
    assert_int_equal(img.info->parts, 2);
    int holes = 0;
    for (int i = 0; i < 65 * 65 * 3; i++)
        holes += buf[i] == SGI_HOLE;
    assert_true(holes > 0);
    assert_int_equal(sgi_decoder_init(&d, buf, sizeof buf, SGI_LEVEL_FINEST), SGI_OK);
    assert_int_equal(sgi_decoder_feed_part(&d, file + l0, l1, &used), SGI_OK);
    assert_int_equal(used, l1);
    assert_int_equal(sgi_decoder_finish(&d, &img), SGI_OK);
    assert_int_equal(img.info->part, 1);
    for (int i = 0; i < 65 * 65 * 3; i++)
        assert_true(buf[i] != SGI_HOLE);
    /* the plain feed takes one part, and calls the rest trailing */
    assert_int_equal(sgi_decoder_init(&d, buf, sizeof buf, SGI_LEVEL_FINEST), SGI_OK);
    assert_int_equal(sgi_decoder_feed(&d, file, l0 + l1), SGI_ERR_TRAILING);
    free(file);
    free(p0);
    free(p1);
    free(hole);
}

/* every prefix decodes, cut in the header, the mask or the layers, in
 * exactly the memory it was given */
static void cut_anywhere(void **state)
{
    (void)state;
    uint8_t *hole = disk_mask(6);
    size_t len;
    uint8_t *s = part_with(0, 1, hole, 6, &len);
    sgi_info in;
    assert_int_equal(sgi_read_header(s, len, &in), SGI_OK);
    long holes_at_cut = -1;
    for (size_t cut = 1; cut < len; cut += cut < in.header_bytes + in.mask_bytes + 8 ? 1 : 29) {
        th_decode_result r = th_decode(s, cut, SGI_LEVEL_FINEST, 65, 0);
        assert_true(r.guards_intact);
        if (cut < in.header_bytes) {
            assert_true(r.status == SGI_ERR_TRUNCATED);
        } else {
            assert_int_equal(r.status, SGI_PARTIAL);
            long holes = 0;
            for (int i = 0; i < 65 * 65; i++)
                holes += isnan(r.image.xyz[3 * i]);
            /* a mask cut short marks a part of its holes, never more */
            assert_true(holes >= holes_at_cut);
            holes_at_cut = holes;
        }
        th_result_free(&r);
    }
    assert_true(holes_at_cut > 0);
    free(s);
    free(hole);
}

/* recompute the header check and the CRC of a version 4 part */
static void reseal4(uint8_t *s, size_t len)
{
    memset(s + SGI_HDR_CRC, 0, 4);
    size_t h = SGI_HDR_PARTS_FIXED_SIZE + s[SGI_HDR_LEVELS] + 1u;
    for (int k = 0; k < 2; k++) {
        while (s[h] & 0x80)
            h++;
        h++;
    }
    uint32_t hc = sgi_crc32(0, s, h) & 0xFFFFu;
    s[h] = (uint8_t)hc;
    s[h + 1] = (uint8_t)(hc >> 8);
    uint32_t c = sgi_crc32(0, s, len);
    for (int i = 0; i < 4; i++)
        s[SGI_HDR_CRC + i] = (uint8_t)(c >> (8 * i));
}

static sgi_status with_field(const uint8_t *s, size_t len, size_t at, int width, uint32_t v)
{
    uint8_t *t = malloc(len);
    memcpy(t, s, len);
    for (int i = 0; i < width; i++)
        t[at + i] = (uint8_t)(v >> (8 * i));
    reseal4(t, len);
    sgi_info in;
    sgi_status st = sgi_read_header(t, len, &in);
    if (st == SGI_OK) {
        th_decode_result r = th_decode(t, len, SGI_LEVEL_FINEST, 65, 0);
        assert_true(r.guards_intact);
        th_result_free(&r);
    }
    free(t);
    return st;
}

static void part_fields_bounds(void **state)
{
    (void)state;
    uint8_t *hole = disk_mask(6);
    size_t len;
    uint8_t *s = part_with(3, 7, hole, 6, &len);
    assert_int_equal(with_field(s, len, SGI_HDR_PART, 2, 6), SGI_OK);
    assert_int_equal(with_field(s, len, SGI_HDR_PART, 2, 7), SGI_ERR_HEADER);
    assert_int_equal(with_field(s, len, SGI_HDR_PARTS, 2, 4), SGI_OK);
    assert_int_equal(with_field(s, len, SGI_HDR_PARTS, 2, 3), SGI_ERR_HEADER);
    assert_int_equal(with_field(s, len, SGI_HDR_PARTS, 2, 0), SGI_ERR_HEADER);
    assert_int_equal(with_field(s, len, SGI_HDR_PARTS, 2, SGI_MAX_PARTS), SGI_OK);
    assert_int_equal(with_field(s, len, SGI_HDR_PARTS, 2, SGI_MAX_PARTS + 1), SGI_ERR_HEADER);
    /* the mask: no coarser than 5 x 5, no finer than the image (65 x 65) */
    assert_int_equal(with_field(s, len, SGI_HDR_MASK_LOG2, 1, SGI_MIN_MASK_LOG2), SGI_OK);
    assert_int_equal(with_field(s, len, SGI_HDR_MASK_LOG2, 1, SGI_MIN_MASK_LOG2 - 1), SGI_ERR_HEADER);
    assert_int_equal(with_field(s, len, SGI_HDR_MASK_LOG2, 1, 7), SGI_ERR_HEADER);
    assert_int_equal(with_field(s, len, SGI_HDR_MASK_LOG2, 1, 0), SGI_ERR_HEADER); /* bytes, no mask */
    assert_int_equal(with_field(s, len, SGI_HDR_RESERVED, 1, 1), SGI_ERR_HEADER);
    /* a version 3 decoder's fields keep their bounds */
    assert_int_equal(with_field(s, len, SGI_HDR_VERSION, 1, 5), SGI_ERR_VERSION);
    /* the mask's length, past what a decoder keeps */
    sgi_info in;
    assert_int_equal(sgi_read_header(s, len, &in), SGI_OK);
    uint8_t big[SGI_HDR_MAX_SIZE + 8];
    memcpy(big, s, SGI_HDR_PARTS_FIXED_SIZE + in.levels + 1u);
    uint8_t *w = big + SGI_HDR_PARTS_FIXED_SIZE + in.levels + 1u;
    const uint8_t *p = s + SGI_HDR_PARTS_FIXED_SIZE + in.levels + 1u;
    while (*p & 0x80)
        *w++ = *p++;
    *w++ = *p++;
    uint32_t over = SGI_MAX_MASK_BYTES + 1;
    *w++ = (uint8_t)(0x80 | (over & 0x7F));
    *w++ = (uint8_t)(over >> 7);
    size_t hl = (size_t)(w - big);
    uint32_t hc = sgi_crc32(0, big, hl) & 0xFFFFu;
    w[0] = (uint8_t)hc;
    w[1] = (uint8_t)(hc >> 8);
    assert_int_equal(sgi_read_header(big, hl + 2, &in), SGI_ERR_HEADER);
    free(s);
    free(hole);
}

int main(void)
{
    const struct CMUnitTest mesh[] = {
        cmocka_unit_test(one_hole_closed),
        cmocka_unit_test(parts_largest_first),
        cmocka_unit_test(refused_precisely),
        cmocka_unit_test(grid_counts),
        cmocka_unit_test(mask_finds_the_hole),
        cmocka_unit_test(holed_decode_outward),
        cmocka_unit_test(holed_decode_outward_off_centre),
        cmocka_unit_test(rim_keep_by_budget),
        cmocka_unit_test(mask_keeps_a_tiny_hole),
        cmocka_unit_test(mask_of_a_flat_sheet),
        cmocka_unit_test(reprojection_leaves_holes),
        cmocka_unit_test(half_start_needs_the_coarsest_level),
        cmocka_unit_test(part_grid_by_faces),
        cmocka_unit_test(quad_part_on_a_small_grid),
        cmocka_unit_test(measure_ignores_patches),
        cmocka_unit_test(mask_leaves_no_pinch),
        cmocka_unit_test(mask_opens_no_extra_hole),
        cmocka_unit_test(choice_samples_by_grid),
    };
    const struct CMUnitTest streams[] = {
        cmocka_unit_test(plain_part_decodes_as_v3),
        cmocka_unit_test(mask_applied_at_every_level),
        cmocka_unit_test(failed_parametrization_holds_none_back),
        cmocka_unit_test(remeshings_kept_between_codings),
        cmocka_unit_test(two_parts_fed_as_one),
        cmocka_unit_test(cut_anywhere),
        cmocka_unit_test(part_fields_bounds),
    };
    return cmocka_run_group_tests_name("parts and holes", mesh, NULL, NULL) +
           cmocka_run_group_tests_name("part streams", streams, setup, teardown);
}
