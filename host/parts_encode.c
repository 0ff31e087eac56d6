/* parts_encode.c - parts one after another, each with its mask. */
#include "parts_encode.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bitstream.h"
#include "hole_mask.h"
#include "mask_coder.h"

static double own_area(const sgi_mesh_part *p)
{
    double area = 0;
    const sgi_trimesh *m = &p->mesh;
    for (int f = 0; f < p->nf_own; f++) {
        const double *a = m->v + 3 * m->f[3 * f], *b = m->v + 3 * m->f[3 * f + 1],
                     *c = m->v + 3 * m->f[3 * f + 2];
        double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]},
               w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
        double x = u[1] * w[2] - u[2] * w[1], y = u[2] * w[0] - u[0] * w[2],
               z = u[0] * w[1] - u[1] * w[0];
        area += 0.5 * sqrt(x * x + y * y + z * z);
    }
    return area;
}

/* the grid of a part: some 32 of the image's triangles a face, fewer for
 * a small share, at most the largest */
static int part_grid(int faces, size_t share, int largest)
{
    int n = 65;
    while (n < largest && 2.0 * (n - 1) * (n - 1) < 32.0 * faces)
        n = 2 * n - 1;
    int cap = share < 600 ? 129 : share < 2000 ? 257 : largest;
    return n < cap ? n : cap;
}

static int log2_of(int n)
{
    int k = 0;
    while ((1 << k) + 1 < n)
        k++;
    return k;
}

/* bytes kept for a part's mask before its parametrization is known */
static size_t mask_reserve(int holes, size_t share)
{
    size_t r = holes ? 24 + 40 * (size_t)holes : 0, cap = share / 5;
    return r < cap ? r : cap;
}

/* One part, coded into *stream as a version 3 stream under `budget`, its
 * mask into *mask (NULL without holes). */
static int code_part(const sgi_mesh_part *p, const sgi_mesh_settings *s, size_t budget,
                     sgi_part_report *r, uint8_t **stream, size_t *len, uint8_t **mask,
                     size_t *mask_len, char *err, size_t errlen)
{
    sgi_gim_options go = s->gim;
    sgi_encode_params cp = s->code;
    go.size = r->grid;
    cp.max_bytes = budget;
    sgi_mesh_stream ms;
    if (sgi_encode_mesh(&p->mesh, &go, &cp, s->params, s->nparams, s->limb, s->rotations,
                        s->passes, &ms, err, errlen) < 0)
        return -1;
    const sgi_candidate *c = &ms.cand[ms.kept];
    r->psnr = sgi_reprojection_psnr(&c->rp);
    *mask = NULL;
    *mask_len = 0;
    r->loops = 0;
    int rc = 0;
    if (p->holes) {
        size_t nn = (size_t)go.size * go.size;
        uint8_t *hole = malloc(nn);
        sgi_hole_mask_stats hs;
        rc = hole && sgi_hole_mask(p, ms.xyz, go.size, hole, &hs) == 0 ? 0 : -1;
        if (rc == 0 && !(*mask = sgi_mask_encode(hole, (unsigned)log2_of(go.size), mask_len)))
            rc = -1;
        r->loops = hs.holes;
        free(hole);
        if (rc < 0)
            snprintf(err, errlen, "out of memory");
    }
    *stream = ms.stream;
    *len = ms.len;
    ms.stream = NULL;
    sgi_mesh_stream_free(&ms);
    return rc;
}

/* Part i as a version 4 part stream within `share`: coded once with room
 * kept for the mask, again if the mask needs more. */
static uint8_t *encode_part(const sgi_mesh_part *p, int i, int np, const sgi_mesh_settings *s,
                            sgi_part_report *r, size_t *len, char *err, size_t errlen)
{
    size_t reserve = mask_reserve(p->holes, r->share);
    for (int attempt = 0; attempt < 2; attempt++) {
        uint8_t *v3, *mask;
        size_t v3_len, mask_len;
        size_t fixed = sgi_part_overhead(0) + reserve;
        if (r->share < fixed + SGI_PART_MIN_BYTES / 2) {
            snprintf(err, errlen, "part %d of %d: its share, %zu bytes, cannot hold its mask", i + 1,
                     np, r->share);
            return NULL;
        }
        if (code_part(p, s, r->share - fixed, r, &v3, &v3_len, &mask, &mask_len, err, errlen) < 0)
            return NULL;
        uint8_t *out = NULL;
        if (mask_len > SGI_MAX_MASK_BYTES)
            snprintf(err, errlen, "part %d of %d: its hole mask takes %zu bytes, past the %d a "
                     "decoder keeps", i + 1, np, mask_len, SGI_MAX_MASK_BYTES);
        else if (v3_len + sgi_part_overhead(mask_len) <= r->share || attempt == 1)
            out = sgi_write_part(v3, v3_len, (unsigned)i, (unsigned)np,
                                 mask ? (unsigned)log2_of(r->grid) : 0, mask, mask_len, len);
        free(v3);
        free(mask);
        if (out) {
            r->mask_bytes = mask_len;
            r->bytes = *len;
            return out;
        }
        if (mask_len > SGI_MAX_MASK_BYTES)
            return NULL;
        reserve = mask_len + 8; /* the mask measured: code the part again with room for it */
    }
    snprintf(err, errlen, "part %d of %d: out of memory", i + 1, np);
    return NULL;
}

int sgi_encode_parts(const sgi_mesh_part *parts, int np, const sgi_mesh_settings *s,
                     uint8_t **out, size_t *len, sgi_part_report *rep, char *err, size_t errlen)
{
    size_t budget = s->code.max_bytes, floor = SGI_PART_MIN_BYTES;
    if (budget < (size_t)np * floor) {
        snprintf(err, errlen, "%d parts need at least %zu bytes (--bytes), %zu a part", np,
                 (size_t)np * floor, floor);
        return -1;
    }
    double total = 0, *area = malloc(sizeof(double) * (size_t)np);
    if (!area) {
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    for (int i = 0; i < np; i++)
        total += area[i] = own_area(&parts[i]);
    uint8_t *file = NULL;
    size_t used = 0, given = 0, spare = budget - (size_t)np * floor;
    int rc = 0;
    for (int i = 0; i < np && rc == 0; i++) {
        sgi_part_report *r = &rep[i];
        memset(r, 0, sizeof *r);
        r->faces = parts[i].nf_own;
        r->holes = parts[i].holes;
        given += floor + (size_t)((double)spare * area[i] / total);
        if (i == np - 1)
            given = budget;
        r->share = given - used; /* with what the parts before left */
        r->grid = part_grid(r->faces, r->share, s->gim.size);
        fprintf(stderr, "sgi-encode: part %d of %d: %d faces, %d hole%s; %zu bytes, %dx%d\n",
                i + 1, np, r->faces, r->holes, r->holes == 1 ? "" : "s", r->share, r->grid, r->grid);
        size_t plen;
        uint8_t *ps = encode_part(&parts[i], i, np, s, r, &plen, err, errlen);
        uint8_t *grown = ps ? realloc(file, used + plen) : NULL;
        if (!grown) {
            if (ps)
                snprintf(err, errlen, "out of memory");
            free(ps);
            rc = -1;
            break;
        }
        file = grown;
        memcpy(file + used, ps, plen);
        used += plen;
        free(ps);
    }
    free(area);
    if (rc == 0 && used > budget) {
        snprintf(err, errlen, "the parts came to %zu bytes, past the budget of %zu", used, budget);
        rc = -1;
    }
    if (rc < 0) {
        free(file);
        return -1;
    }
    *out = file;
    *len = used;
    return 0;
}
