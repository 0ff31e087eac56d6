/* test_param - spherical parametrization, remeshing and the whole encoder
 * on real meshes (the CGAL test meshes, `make meshes`). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#include "gim.h"
#include "density.h"
#include "gim_stretch.h"
#include "helpers.h"
#include "mesh_encode.h"
#include "mesh_to_gim.h"
#include "sgi_encoder.h"
#include "sgi_grid.h"
#include "sphere_stretch.h"
#include "spherical.h"
#include "surface_distance.h"

static sgi_trimesh load(const char *name)
{
    const char *d = getenv("SGI_MESHES");
    char p[512];
    snprintf(p, sizeof p, "%s/%s.off", d ? d : "meshes", name);
    sgi_trimesh m;
    char err[1024];
    if (sgi_mesh_load(p, &m, NULL, err, sizeof err) != 0)
        fail_msg("%s", err);
    return m;
}

/* the surface area of m */
static double mesh_area(const sgi_trimesh *m)
{
    double a = 0;
    for (int f = 0; f < m->nf; f++) {
        const int *t = m->f + 3 * f;
        a += sg_tri_area(m->v + 3 * t[0], m->v + 3 * t[1], m->v + 3 * t[2]);
    }
    return a;
}

/* smaller squared singular value of the map from chord triangle (a, b, c)
 * to surface triangle (p, q, r) */
static double squeeze2(const double *a, const double *b, const double *c, const double *p,
                       const double *q, const double *r)
{
    double e1[3], e2[3], f1[3], f2[3], j1[3], j2[3];
    for (int k = 0; k < 3; k++)
        e1[k] = b[k] - a[k], e2[k] = c[k] - a[k], f1[k] = q[k] - p[k], f2[k] = r[k] - p[k];
    /* chord edges in an orthonormal basis of their plane: (l1, 0), (x2, y2) */
    double l1 = sqrt(sg_dot(e1, e1)), x2 = sg_dot(e2, e1) / l1;
    double y2 = sqrt(fmax(sg_dot(e2, e2) - x2 * x2, 0));
    for (int k = 0; k < 3; k++) /* the Jacobian's columns */
        j1[k] = f1[k] / l1, j2[k] = (f2[k] - x2 * j1[k]) / y2;
    double g11 = sg_dot(j1, j1), g22 = sg_dot(j2, j2), g12 = sg_dot(j1, j2);
    double tr = g11 + g22, det = g11 * g22 - g12 * g12;
    return 0.5 * (tr - sqrt(fmax(tr * tr - 4 * det, 0)));
}

/* the share of m's surface that sphere map sp squeezes, in some direction,
 * to under a tenth of the even map's scale: g^2 < 0.01 s^2, g the smaller
 * singular value of the sphere-to-surface map and s^2 = area / 4 pi (the
 * barrier of sphere_stretch.h keeps this share small) */
static double squeezed_share(const sgi_trimesh *m, const double *sp)
{
    double total = mesh_area(m), s2 = total / (4 * M_PI), squeezed = 0;
    for (int f = 0; f < m->nf; f++) {
        const int *t = m->f + 3 * f;
        const double *p = m->v + 3 * t[0], *q = m->v + 3 * t[1], *r = m->v + 3 * t[2];
        if (squeeze2(sp + 3 * t[0], sp + 3 * t[1], sp + 3 * t[2], p, q, r) < 0.01 * s2)
            squeezed += sg_tri_area(p, q, r);
    }
    return squeezed / total;
}

/* The map is a bijection: every spherical triangle positive, areas 4 pi,
 * every vertex on the unit sphere; its efficiency stays above a floor a
 * few percent under what this code reaches; and the barrier keeps it from
 * squeezing any real part of the surface. */
/* Under AddressSanitizer (SANITIZED) the camel and the bunny are left
 * out: they run the code the cow and the fandisk run (the cli suite runs
 * both parametrizations on the cow), at four to five times the plain
 * tree's cost (four of that tree's eleven minutes). */

static void bijective_on_real_meshes(void **state)
{
    (void)state;
    const char *names[] = {"cow", "camel", "fandisk"};
    /* measured 0.404, 0.239, 0.764: below the even-by-area maps' 0.433, 0.278
     * and 0.854, as the curvature-adapted density and the normals (density.h)
     * ask */
    const double floor[] = {0.38, 0.22, 0.73};
    for (size_t i = 0; i < sizeof names / sizeof *names; i++) {
        if (SANITIZED && strcmp(names[i], "camel") == 0)
            continue;
        sgi_trimesh m = load(names[i]);
        double *s = malloc(sizeof(double) * 3 * (size_t)m.nv);
        sgi_param_options o;
        sgi_param_defaults(&o);
        sgi_param_stats st;
        char err[512];
        if (sgi_sphere_parametrize(&m, &o, s, &st, err, sizeof err) != 0)
            fail_msg("%s: %s", names[i], err);
        assert_int_equal(sgi_sphere_check(&m, s, &st), 0);
        assert_true(st.min_orientation > 0);
        for (int v = 0; v < m.nv; v++) {
            double r2 = s[3 * v] * s[3 * v] + s[3 * v + 1] * s[3 * v + 1] + s[3 * v + 2] * s[3 * v + 2];
            assert_true(r2 > 1 - 1e-9 && r2 < 1 + 1e-9);
        }
        double sq = squeezed_share(&m, s);
        print_message("%s: %d vertices, stretch efficiency %.3f, %.4f of the surface squeezed\n",
                      names[i], m.nv, st.stretch_efficiency, sq);
        /* measured 0.0003, 0.0000, 0.0000; without the barrier 0.030 and 0.082
         * on the cow and the camel */
        assert_true(sq < 0.005);
        assert_true(st.stretch_efficiency > floor[i]);
        assert_true(st.stretch_efficiency <= 1);
        /* a folded map is caught */
        int *f = m.f;
        int t = f[1];
        f[1] = f[2];
        f[2] = t;
        assert_int_equal(sgi_sphere_check(&m, s, &st), -1);
        free(s);
        sgi_trimesh_free(&m);
    }
}

/* The stretch measure is right where it matters: on slivers, where the
 * chord triangle stays fat, it agrees with the subdivided reference and
 * grows as the sliver thins, like 1 / height^2. */
static void stretch_sees_slivers(void **state)
{
    (void)state;
    const double q[3][3] = {{0, 0, 0}, {0.01, 0, 0}, {0.005, 0.008, 0}};
    double prev = 0;
    for (double h = 1e-2; h > 1e-5; h /= 10) {
        /* a, b, c near the great circle z = 0, c lifted by h */
        double a[3] = {1, 0, 0}, b[3] = {0, 1, 0}, c[3] = {0.6, 0.6, h};
        double l = sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
        for (int k = 0; k < 3; k++)
            c[k] /= l;
        double e = sgi_tri_stretch(a, b, c, q[0], q[1], q[2]);
        double ref = sgi_tri_stretch_fine(a, b, c, q[0], q[1], q[2], 16);
        assert_true(fabs(e - ref) < 0.05 * ref);
        if (prev > 0)
            assert_true(e > 50 * prev); /* 1 / h^2: x100 per decade */
        prev = e;
    }
    /* a small fat triangle: the chord stretch itself */
    double a[3] = {0, 0, 1}, b[3] = {0.01, 0, 1}, c[3] = {0, 0.01, 1};
    double *p[3] = {a, b, c};
    for (int k = 0; k < 3; k++) {
        double l = sqrt(p[k][0] * p[k][0] + p[k][1] * p[k][1] + p[k][2] * p[k][2]);
        for (int x = 0; x < 3; x++)
            p[k][x] /= l;
    }
    double e = sgi_tri_stretch(a, b, c, a, b, c); /* the identity: L2^2 = 1, times the area */
    double area = 0.5e-4;
    assert_true(fabs(e - area) < 0.01 * area);
}

/* the analytic shape s as a closed mesh (the geometry image's triangles,
 * twins welded) */
static sgi_trimesh shape_mesh(gim_shape s, int n)
{
    gim g;
    sgi_trimesh m;
    assert_int_equal(gim_make_shape(s, n, &g), 0);
    assert_int_equal(gim_to_trimesh(&g, &m), 0);
    gim_free(&g);
    return m;
}

/* the vertex of m nearest direction d */
static int vertex_toward(const sgi_trimesh *m, const double d[3])
{
    int best = 0;
    double bd = -INFINITY;
    for (int i = 0; i < m->nv; i++) {
        const double *p = m->v + 3 * i;
        double c = (p[0] * d[0] + p[1] * d[1] + p[2] * d[2]) / sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
        if (c > bd)
            bd = c, best = i;
    }
    return best;
}

/* The sampling density follows curvature: even on a sphere, high at a
 * rounded cube's corners and 1 on its flat faces, never outside
 * [1, SGI_DENSITY_MAX], and all 1 with exponent 0. */
static void density_follows_curvature(void **state)
{
    (void)state;
    sgi_trimesh sp = shape_mesh(GIM_SPHERE, 65), cube = shape_mesh(GIM_SUPERQUADRIC, 65);
    double *rho = malloc(sizeof(double) * (size_t)(sp.nv > cube.nv ? sp.nv : cube.nv));
    assert_int_equal(sgi_sampling_density(&sp, SGI_DENSITY_EXPONENT, rho), 0);
    double hi = 0;
    for (int i = 0; i < sp.nv; i++)
        hi = fmax(hi, rho[i]);
    print_message("sphere: density at most %.3f\n", hi);
    assert_true(hi < 1.2);
    assert_int_equal(sgi_sampling_density(&cube, SGI_DENSITY_EXPONENT, rho), 0);
    const double corner[3] = {1, 1, 1}, face[3] = {1, 0, 0};
    double rc = rho[vertex_toward(&cube, corner)], rf = rho[vertex_toward(&cube, face)];
    print_message("rounded cube: density %.3f at a corner, %.3f at a face's centre\n", rc, rf);
    assert_true(rc > 3);
    assert_true(rf == 1);
    for (int i = 0; i < cube.nv; i++)
        assert_true(rho[i] >= 1 && rho[i] <= SGI_DENSITY_MAX);
    assert_int_equal(sgi_sampling_density(&cube, 0, rho), 0);
    for (int i = 0; i < cube.nv; i++)
        assert_true(rho[i] == 1);
    free(rho);
    sgi_trimesh_free(&sp);
    sgi_trimesh_free(&cube);
}

/* The normal signal: on a sphere each vertex's normal is radial and
 * scale x R long (R the radius of a sphere of the mesh's area); in the
 * energy, normals that do not turn add nothing, normals that turn add a
 * term quadratic in their length, and the barrier does not change with
 * them. */
/* The image efficiency is the product of its two parts, and each part sees
 * only its own defect: a uniform scale is perfect, a uniform stretch of 2
 * along one axis loses 0.8 to anisotropy alone, and the conformal map
 * (x, y) -> e^(ax) (cos ay, sin ay) loses to the uneven share of area alone. */
static void image_efficiency_parts(void **state)
{
    (void)state;
    enum { N = 17 };
    static float img[N * N * 3];
    for (int map = 0; map < 3; map++) {
        for (int y = 0; y < N; y++)
            for (int x = 0; x < N; x++) {
                float *p = img + 3 * (y * N + x);
                double a = 0.05, e = exp(a * x);
                p[0] = (float)(map == 0 ? 3 * x : map == 1 ? 2 * x : e * cos(a * y));
                p[1] = (float)(map == 0 ? 3 * y : map == 1 ? y : e * sin(a * y));
                p[2] = 0;
            }
        double area, shape, eff = sgi_gim_stretch_parts(img, N, &area, &shape);
        print_message("map %d: efficiency %.4f = %.4f (area) x %.4f (shape)\n", map, eff, area, shape);
        assert_true(fabs(eff - sgi_gim_stretch_efficiency(img, N)) < 1e-12);
        assert_true(fabs(eff - area * shape) < 1e-12);
        if (map == 0)
            assert_true(fabs(area - 1) < 1e-6 && fabs(shape - 1) < 1e-6);
        if (map == 1)
            assert_true(fabs(area - 1) < 1e-6 && fabs(shape - 0.8) < 1e-6);
        if (map == 2)
            assert_true(shape > 0.999 && area < 0.97);
    }
}

static void normals_enter_the_stretch(void **state)
{
    (void)state;
    sgi_trimesh sp = shape_mesh(GIM_SPHERE, 65);
    double *n = malloc(sizeof(double) * 3 * (size_t)sp.nv);
    double len = 0.1 * sqrt(mesh_area(&sp) / (4 * M_PI)), worst = 1;
    assert_int_equal(sgi_normal_field(&sp, 0.1, n), 0);
    for (int i = 0; i < sp.nv; i++) {
        const double *p = sp.v + 3 * i, *q = n + 3 * i;
        double lp = sqrt(sg_dot(p, p)), lq = sqrt(sg_dot(q, q));
        assert_true(fabs(lq - len) < 1e-9 * len);
        worst = fmin(worst, sg_dot(p, q) / (lp * lq));
    }
    print_message("sphere: normals %.4f long, radial to within cos %.6f\n", len, worst);
    assert_true(worst > 0.999);
    free(n);
    sgi_trimesh_free(&sp);

    /* one small spherical triangle onto a flat one, with a barrier */
    double a[3] = {0, 0, 1}, b[3] = {0.01, 0, 1}, c[3] = {0, 0.01, 1};
    sg_normalize(a), sg_normalize(b), sg_normalize(c);
    const double q[3][3] = {{0, 0, 0}, {0.01, 0, 0}, {0, 0.02, 0}};
    const sgi_barrier B = {1e-3, 1e-4};
    const double up[3] = {0, 0, 1}, tb[3] = {0.3, 0, 1}; /* b's normal turns towards x */
    double plain = sgi_tri_energy(&B, a, b, c, q[0], q[1], q[2], NULL, NULL, NULL);
    double still = sgi_tri_energy(&B, a, b, c, q[0], q[1], q[2], up, up, up);
    double e1 = sgi_tri_energy(&B, a, b, c, q[0], q[1], q[2], up, tb, up);
    const double up2[3] = {0, 0, 2}, tb2[3] = {0.6, 0, 2};
    double e2 = sgi_tri_energy(&B, a, b, c, q[0], q[1], q[2], up2, tb2, up2);
    print_message("energy %.6g, with still normals %.6g, turning %.6g, twice as long %.6g\n",
                  plain, still, e1, e2);
    assert_true(still == plain);
    assert_true(e1 > 1.5 * plain);
    assert_true(fabs((e2 - plain) - 4 * (e1 - plain)) < 1e-9 * (e1 - plain));
}

/* The grid-to-sphere map, optimised coarse to fine, is converged at the
 * default sweeps: its efficiency is what 300 sweeps from the octahedron
 * point reach (measured 0.89563 flat, 0.96774 regular; 60 sweeps from the
 * point reached 0.89492, 6 reach 0.835), above the plain octahedron
 * point's; its directions are unit vectors, equal at twins. */
static void octahedron_map_converged(void **state)
{
    (void)state;
    const double converged[2] = {0.89563, 0.96774};
    int n = 129;
    double *dir = malloc(sizeof(double) * 3 * (size_t)n * n);
    for (int d = 0; d < 2; d++) {
        sgi_octa_options o;
        sgi_octa_defaults(&o);
        o.domain = d ? SGI_DOMAIN_OCTA : SGI_DOMAIN_FLAT;
        double plain, eff;
        o.optimize = 0;
        assert_int_equal(sgi_octa_map(n, &o, dir, &plain), 0);
        o.optimize = 1;
        assert_int_equal(sgi_octa_map(n, &o, dir, &eff), 0);
        print_message("%s octahedron: efficiency %.5f, %.5f unoptimised\n", d ? "regular" : "flat", eff,
                      plain);
        assert_true(eff > converged[d] - 2e-4 && eff < converged[d] + 1e-3);
        assert_true(eff > plain + 1e-3);
        for (int y = 0; y < n; y++)
            for (int x = 0; x < n; x++) {
                const double *p = dir + 3 * ((size_t)y * n + x);
                assert_true(fabs(sg_dot(p, p) - 1) < 1e-12);
                int cx = x, cy = y;
                sgi_grid_canonical(n, &cx, &cy);
                assert_memory_equal(p, dir + 3 * ((size_t)cy * n + cx), 3 * sizeof(double));
            }
    }
    free(dir);
}

/* On a grid finer than the optimised one the map interpolates the coarse
 * map inside each cell (bilinear on the flat octahedron, over the cell's
 * two triangles on the regular one), so a sample halfway between two
 * along a row, in the same triangle, is the midpoint of theirs, on the
 * sphere: up to second order in the spacing. */
static void octahedron_map_interpolates(void **state)
{
    (void)state;
    int n = 257;
    double *dir = malloc(sizeof(double) * 3 * (size_t)n * n);
    for (int d = 0; d < 2; d++) {
        sgi_octa_options o;
        sgi_octa_defaults(&o);
        o.domain = d ? SGI_DOMAIN_OCTA : SGI_DOMAIN_FLAT;
        assert_int_equal(sgi_octa_map(n, &o, dir, NULL), 0);
        double worst = 0;
        for (int y = 2; y < n - 2; y += 2)
            for (int x = 1; x < n - 1; x += 2) {
                const double *l = dir + 3 * ((size_t)y * n + x - 1), *r = l + 6, *p = l + 3;
                double m[3] = {l[0] + r[0], l[1] + r[1], l[2] + r[2]}, lr[3], mp[3];
                double ml = sqrt(sg_dot(m, m));
                for (int k = 0; k < 3; k++)
                    m[k] /= ml;
                for (int k = 0; k < 3; k++)
                    lr[k] = l[k] - r[k], mp[k] = m[k] - p[k];
                double off = sqrt(sg_dot(mp, mp) / sg_dot(lr, lr));
                worst = off > worst ? off : worst;
            }
        print_message("%s octahedron at %d: a row's midpoints within %.2g of its spacing\n",
                      d ? "regular" : "flat", n, worst);
        assert_true(worst < 0.02);
    }
    free(dir);
}

/* rotation by angle a about the z axis */
static void about_z(double a, double R[9])
{
    const double M[9] = {cos(a), -sin(a), 0, sin(a), cos(a), 0, 0, 0, 1};
    memcpy(R, M, sizeof M);
}

/* The list of rotations keeps them distinct and best first: a rotation
 * near a listed one replaces it only when better, and the list holds at
 * most k. */
static void rotation_list_distinct(void **state)
{
    (void)state;
    double R[3][9], eff[3], C[9];
    int n = 0;
    about_z(0, C);
    sgi_rotation_list_add(R, eff, &n, 3, C, 0.5);
    about_z(SGI_ORIENT_SAME / 4, C); /* the same rotation, worse: ignored */
    sgi_rotation_list_add(R, eff, &n, 3, C, 0.4);
    assert_int_equal(n, 1);
    assert_true(eff[0] == 0.5 && R[0][1] == 0);
    about_z(SGI_ORIENT_SAME / 2, C); /* the same rotation, better: replaces it */
    sgi_rotation_list_add(R, eff, &n, 3, C, 0.6);
    assert_int_equal(n, 1);
    assert_true(eff[0] == 0.6 && R[0][1] != 0);
    about_z(1, C); /* distinct ones, ranked */
    sgi_rotation_list_add(R, eff, &n, 3, C, 0.55);
    about_z(2, C);
    sgi_rotation_list_add(R, eff, &n, 3, C, 0.7);
    assert_int_equal(n, 3);
    assert_true(eff[0] == 0.7 && eff[1] == 0.6 && eff[2] == 0.55);
    about_z(3, C); /* full: a worse one falls off, a better one pushes the last off */
    sgi_rotation_list_add(R, eff, &n, 3, C, 0.1);
    sgi_rotation_list_add(R, eff, &n, 3, C, 0.65);
    assert_int_equal(n, 3);
    assert_true(eff[0] == 0.7 && eff[1] == 0.65 && eff[2] == 0.6);
}

/* The rotations a remesher offers are proper rotations, distinct, ranked
 * by the efficiency they report; its first image is the one the one-call
 * front end (sgi_mesh_to_gim) makes, and the others are different images
 * of the same surface. */
static void rotations_ranked_and_distinct(void **state)
{
    (void)state;
    sgi_trimesh m = load("cow");
    double *s = malloc(sizeof(double) * 3 * (size_t)m.nv);
    sgi_gim_options o;
    sgi_gim_defaults(&o);
    o.size = 129;
    sgi_gim_stats st;
    sgi_remesher r;
    char err[512];
    if (sgi_mesh_to_remesher(&m, &o, SGI_ORIENT_MAX, s, &r, &st, err, sizeof err) != 0)
        fail_msg("%s", err);
    assert_true(r.rotations >= 2 && r.rotations <= SGI_ORIENT_MAX);
    size_t bytes = sizeof(float) * 3 * 129 * 129;
    float *one = malloc(bytes), *img[SGI_ORIENT_MAX];
    /* the one-call front end (parametrization and remesh again) */
    if (sgi_mesh_to_gim(&m, &o, one, NULL, NULL, err, sizeof err) != 0)
        fail_msg("%s", err);
    for (int i = 0; i < r.rotations; i++) {
        const double *R = r.R[i];
        for (int a = 0; a < 3; a++)
            for (int b = 0; b < 3; b++) {
                double d = R[a] * R[b] + R[3 + a] * R[3 + b] + R[6 + a] * R[6 + b];
                assert_true(fabs(d - (a == b)) < 1e-9);
            }
        double det = R[0] * (R[4] * R[8] - R[5] * R[7]) - R[1] * (R[3] * R[8] - R[5] * R[6]) +
                     R[2] * (R[3] * R[7] - R[4] * R[6]);
        assert_true(fabs(det - 1) < 1e-9);
        if (i > 0)
            assert_true(r.efficiency[i] <= r.efficiency[i - 1]);
        for (int j = 0; j < i; j++) { /* trace(Ri^T Rj) = 1 + 2 cos(angle) */
            double t = 0;
            for (int k = 0; k < 9; k++)
                t += r.R[i][k] * r.R[j][k];
            assert_true(acos(fmax(-1, fmin(1, (t - 1) / 2))) >= SGI_ORIENT_SAME);
        }
        img[i] = malloc(bytes);
        assert_int_equal(sgi_gim_image(&r, i, img[i], NULL, &st, err, sizeof err), 0);
        assert_memory_equal(st.remesh.rotation, R, sizeof st.remesh.rotation);
        /* the efficiency reported is the image's own, on its 129 x 129 grid */
        assert_true(fabs(sgi_gim_stretch_efficiency(img[i], 129) - r.efficiency[i]) < 1e-6);
        if (i == 0)
            assert_memory_equal(img[0], one, bytes);
        else
            assert_true(memcmp(img[i], img[0], bytes) != 0);
        print_message("cow: rotation %d, efficiency %.4f\n", i + 1, r.efficiency[i]);
    }
    assert_int_equal(sgi_gim_image(&r, r.rotations, one, NULL, &st, err, sizeof err), -1);
    for (int i = 0; i < r.rotations; i++)
        free(img[i]);
    free(one);
    sgi_remesher_free(&r);
    free(s);
    sgi_trimesh_free(&m);
}

typedef struct {
    double efficiency;   /* of the geometry image */
    double psnr, ab, ba; /* the remesh against the mesh */
    double coded;        /* decoded at `bytes` */
} result;

/* The defaults' normals as the budget asks: as set from SGI_NORMALS_FULL_BYTES
 * up, 2.83 times from SGI_NORMALS_LOW_BYTES down, growing in between; the
 * barriers and densities untouched. */
/* A reprojection pass codes the mesh's nearest points, moved on past them
 * by SGI_REPROJECT_OVERSHOOT of the way from the decoded samples: a sphere
 * decoded a tenth too small comes back that share of a tenth too large. */
static void reprojection_overshoots(void **state)
{
    (void)state;
    sgi_trimesh m = shape_mesh(GIM_SPHERE, 129);
    double r = 0;
    for (int i = 0; i < m.nv; i++) {
        const double *v = m.v + 3 * i;
        r = fmax(r, sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]));
    }
    gim g;
    assert_int_equal(gim_make_shape(GIM_SPHERE, 33, &g), 0);
    size_t count = (size_t)g.n * (size_t)g.n;
    for (size_t i = 0; i < 3 * count; i++)
        g.xyz[i] *= 0.9f;
    float *xyz = malloc(sizeof(float) * 3 * count);
    assert_non_null(xyz);
    assert_int_equal(sgi_reproject(&(sgi_target){.surface = &m}, &g, xyz), 0);
    double want = r * (1 + SGI_REPROJECT_OVERSHOOT * 0.1), lo = INFINITY, hi = 0;
    for (size_t i = 0; i < count; i++) {
        const float *p = xyz + 3 * i;
        double len = sqrt((double)p[0] * p[0] + (double)p[1] * p[1] + (double)p[2] * p[2]);
        lo = fmin(lo, len), hi = fmax(hi, len);
    }
    print_message("sphere of radius %.4f decoded at 0.9: reprojected to %.4f .. %.4f\n", r, lo, hi);
    assert_true(lo > r * 1.01); /* past the surface, not onto it */
    assert_true(fabs(lo - want) < 2e-3 * r && fabs(hi - want) < 2e-3 * r);
    free(xyz);
    gim_free(&g);
    sgi_trimesh_free(&m);
}

static void normals_follow_the_budget(void **state)
{
    (void)state;
    const double s = 0.1, gain = pow((double)SGI_NORMALS_FULL_BYTES / SGI_NORMALS_LOW_BYTES, SGI_NORMALS_POWER);
    assert_true(fabs(gain - 2.83) < 0.01);
    assert_true(sgi_normals_for_budget(s, 12000) == s);
    assert_true(sgi_normals_for_budget(s, SGI_NORMALS_FULL_BYTES) == s);
    assert_true(sgi_normals_for_budget(0.0123, 5000) == 0.0123); /* not rounded */
    assert_true(fabs(sgi_normals_for_budget(s, SGI_NORMALS_LOW_BYTES) - gain * s) < 5e-4);
    assert_true(fabs(sgi_normals_for_budget(s, 200) - gain * s) < 5e-4);
    /* halfway in log budget, halfway in log scale */
    double mid = sqrt((double)SGI_NORMALS_FULL_BYTES * SGI_NORMALS_LOW_BYTES);
    assert_true(fabs(sgi_normals_for_budget(s, (size_t)(mid + 0.5)) - sqrt(gain) * s) < 5e-4);
    double last = s;
    for (size_t b = SGI_NORMALS_FULL_BYTES; b >= SGI_NORMALS_LOW_BYTES; b -= 100) {
        double x = sgi_normals_for_budget(s, b);
        assert_true(x >= last);
        /* to three decimals: what -v prints asks for the same map */
        char text[32];
        snprintf(text, sizeof text, "%g", x);
        assert_true(strtod(text, NULL) == x);
        last = x;
    }
    sgi_param_options base, lo[SGI_MAX_PARAMS], hi[SGI_MAX_PARAMS];
    sgi_param_defaults(&base);
    assert_int_equal(sgi_default_params(&base, 1500, lo), 2);
    assert_int_equal(sgi_default_params(&base, 12000, hi), 2);
    assert_true(hi[0].normals == base.normals && hi[1].normals == SGI_STRONG_NORMALS);
    for (int i = 0; i < 2; i++) {
        assert_true(fabs(lo[i].normals - gain * hi[i].normals) < 5e-4);
        assert_true(lo[i].barrier == hi[i].barrier && lo[i].density == hi[i].density);
    }
    assert_true(hi[0].barrier == base.barrier && hi[1].barrier == SGI_STRONG_BARRIER);
    assert_true(hi[1].density == 0 && hi[0].density == base.density);
    /* the limb parametrization: its own barrier and normals, grown alike */
    sgi_param_options lh = sgi_limb_params(&base, 12000), ll = sgi_limb_params(&base, 1500);
    assert_true(lh.barrier == SGI_LIMB_BARRIER && lh.density == 0 && lh.normals == SGI_LIMB_NORMALS);
    assert_true(fabs(ll.normals - gain * lh.normals) < 5e-4 && ll.barrier == lh.barrier);
    assert_true(SGI_LIMB_BARRIER > SGI_STRONG_BARRIER && SGI_LIMB_NORMALS > SGI_STRONG_NORMALS);
}

/* remesh with parametrization `which` of sgi_default_params, measure the
 * image, encode, decode, and measure the surface error (as Metro) */
static result end_to_end(const char *name, int which, size_t bytes, int n)
{
    result r;
    sgi_trimesh m = load(name);
    sgi_gim_options o;
    sgi_param_options ps[SGI_MAX_PARAMS];
    sgi_gim_defaults(&o);
    assert_true(which < sgi_default_params(&o.param, bytes, ps));
    o.param = ps[which];
    o.size = n;
    gim g = {n, malloc(sizeof(float) * 3 * (size_t)n * n)};
    char err[512];
    if (sgi_mesh_to_gim(&m, &o, g.xyz, NULL, NULL, err, sizeof err) != 0)
        fail_msg("%s: %s", name, err);
    /* the boundary symmetry holds exactly */
    for (int y = 0; y < n; y++)
        for (int x = 0; x < n; x++) {
            int cx = x, cy = y;
            sgi_grid_canonical(n, &cx, &cy);
            assert_memory_equal(g.xyz + 3 * ((size_t)y * n + x), g.xyz + 3 * ((size_t)cy * n + cx),
                                3 * sizeof(float));
        }
    r.efficiency = sgi_gim_stretch_efficiency(g.xyz, n);
    gim_mesh gm;
    assert_int_equal(gim_to_mesh(&g, &gm), 0);
    sgi_trimesh rm = {gm.nv, gm.nf, malloc(sizeof(double) * 3 * (size_t)gm.nv), gm.f};
    for (int i = 0; i < 3 * gm.nv; i++)
        rm.v[i] = gm.v[i];
    sgi_surface_error e;
    assert_int_equal(sgi_surface_distance(&m, &rm, 300000, 1, &e), 0);
    r.psnr = e.psnr, r.ab = e.rms_ab, r.ba = e.rms_ba;
    free(rm.v);
    gim_mesh_free(&gm);

    sgi_encode_params p;
    sgi_encode_defaults(&p);
    p.max_bytes = bytes;
    uint8_t *s;
    size_t len;
    assert_int_equal(sgi_encode_image(g.xyz, n, &p, &s, &len, NULL, err, sizeof err), 0);
    assert_true(len <= bytes);
    th_decode_result dr = th_decode(s, len, SGI_LEVEL_FINEST, 0, 0);
    assert_int_equal(dr.status, SGI_OK);
    gim_mesh dm;
    assert_int_equal(gim_to_mesh(&dr.image, &dm), 0);
    sgi_trimesh d = {dm.nv, dm.nf, malloc(sizeof(double) * 3 * (size_t)dm.nv), dm.f};
    for (int i = 0; i < 3 * dm.nv; i++)
        d.v[i] = dm.v[i];
    /* the decoded mesh is a closed, connected, manifold genus-0 surface */
    if (sgi_mesh_validate(&d, err, sizeof err) != 0)
        fail_msg("decoded %s: %s", name, err);
    assert_int_equal(sgi_surface_distance(&m, &d, 200000, 1, &e), 0);
    r.coded = e.psnr;
    free(d.v);
    gim_mesh_free(&dm);
    th_result_free(&dr);
    free(s);
    sgi_trimesh_free(&m);
    gim_free(&g);
    print_message("%s %dx%d, barrier %g, density %g, normals %g: stretch efficiency %.3f, remesh "
                  "%.2f dB (RMS %.3g to the mesh, %.3g back), %.2f dB at %zu bytes (Metro-style "
                  "surface PSNR)\n",
                  name, n, n, o.param.barrier, o.param.density, o.param.normals, r.efficiency,
                  r.psnr, r.ab, r.ba, r.coded, len);
    return r;
}

/* Floors this code reaches, a few percent (0.5 dB when coded) under the
 * measured figures, to catch regressions (BENCHMARKS.md has the full
 * figures), and ceilings a few dB above, to catch a measure that flatters;
 * the remesh error stays nearly symmetric, the signature of a surface
 * sampled everywhere. */
typedef struct {
    const char *name;
    int which;                  /* of sgi_default_params: the one the encoder keeps */
    double eff_lo, eff_hi;      /* image efficiency */
    double psnr_lo, psnr_hi;    /* remesh, dB */
    double coded_lo, coded_hi;  /* at 3000 bytes, dB */
} expected;

static void check_end_to_end(const expected *x)
{
    result r = end_to_end(x->name, x->which, 3000, 513);
    assert_true(r.efficiency > x->eff_lo && r.efficiency < x->eff_hi);
    assert_true(r.psnr > x->psnr_lo && r.psnr < x->psnr_hi);
    assert_true(r.ba < 1.3 * r.ab);
    assert_true(r.coded > x->coded_lo && r.coded < x->coded_hi);
}

#if !SANITIZED
static void bunny_end_to_end(void **state)
{
    (void)state;
    /* the normals; measured 0.684, 94.92 dB, 68.29 dB */
    static const expected x = {"bunny00", 1, 0.66, 0.75, 94.5, 97, 67.4, 70.1};
    check_end_to_end(&x);
}

static void camel_end_to_end(void **state)
{
    (void)state;
    /* the normals; measured 0.291, 87.29 dB, 62.39 dB */
    static const expected x = {"camel", 1, 0.27, 0.34, 86.8, 90, 61.6, 65};
    check_end_to_end(&x);
}
#endif

static void fandisk_end_to_end(void **state)
{
    (void)state;
    /* the CAD meshes' one, the density and the normals; measured 0.774,
     * 93.89 dB, 71.72 dB (0.76: issue 8's floor) */
    static const expected x = {"fandisk", 0, 0.76, 0.9, 93.4, 98, 71.2, 75};
    check_end_to_end(&x);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(stretch_sees_slivers),
        cmocka_unit_test(density_follows_curvature),
        cmocka_unit_test(normals_enter_the_stretch),
        cmocka_unit_test(image_efficiency_parts),
        cmocka_unit_test(octahedron_map_converged),
        cmocka_unit_test(octahedron_map_interpolates),
        cmocka_unit_test(bijective_on_real_meshes),
        cmocka_unit_test(rotation_list_distinct),
        cmocka_unit_test(rotations_ranked_and_distinct),
        cmocka_unit_test(normals_follow_the_budget),
        cmocka_unit_test(reprojection_overshoots),
#if !SANITIZED
        cmocka_unit_test(bunny_end_to_end),
        cmocka_unit_test(camel_end_to_end),
#endif
        cmocka_unit_test(fandisk_end_to_end),
    };
    return cmocka_run_group_tests_name("parametrization and remeshing", tests, NULL, NULL);
}
