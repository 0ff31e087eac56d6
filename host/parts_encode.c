/* parts_encode.c - parts one after another, each with its mask. */
#include "parts_encode.h"

#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bitstream.h"
#include "hole_mask.h"
#include "mask_coder.h"
#include "remesh.h"
#include "reproject.h"
#include "surface_distance.h"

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

/* A part of a few faces measured closer on a grid under 65 x 65 (13 of
 * boeing's quads at 112 bytes each: 57.95 dB on 17 x 17 against 50.09 on
 * 65 x 65, in a twentieth of the time), but its parts of 12 faces and up
 * lost on 17 x 17, hence four times the triangles a face there: at most
 * SGI_FEW_FACES faces fit 33 x 33. */
#define FEW_FACES_TRIANGLES 128.0
#define TRIANGLES_A_FACE 32.0
#define PART_GRID 65 /* the least grid of a part of more faces */

int sgi_part_grid(int faces, size_t share, int largest)
{
    if (share >= SGI_FULL_GRID_BYTES)
        return largest;
    int few = faces <= SGI_FEW_FACES;
    int n = few ? SGI_REMESH_MIN_SIZE : PART_GRID;
    double per_face = few ? FEW_FACES_TRIANGLES : TRIANGLES_A_FACE;
    while (n < largest && 2.0 * (n - 1) * (n - 1) < per_face * faces)
        n = 2 * n - 1;
    int cap = share < 600 ? 129 : 257;
    return n < cap ? n : cap;
}

static int log2_of(int n)
{
    int k = 0;
    while ((1 << k) + 1 < n)
        k++;
    return k;
}

/* At most this share of a part's bytes goes to its mask when a coarser
 * mask keeps the part's surface and holes: each grid coarser about halves
 * what the mask costs, and moves its boundary by a sample of the finer
 * grid (3%: mannequin-devil at 3000 B 69.89 dB with its 513 x 513 mask of
 * 99 bytes, 70.46 with the 257 x 257 one of 50; lion 69.04 -> 69.46) */
#define MASK_SHARE 0.03
/* the bytes a part stream needs beside its mask: part fields, header,
 * layer table and the coarsest levels */
#define MASK_STARVED 80

/* the n x n hole samples a decoder stamps from the (2^m+1)^2 mask hole:
 * within half a mask spacing of a hole (docs/FORMAT.md, 6.2) */
static void stamp(const uint8_t *hole, int m, uint8_t *full, int n)
{
    int w = (1 << m) + 1, s = (n - 1) / (w - 1), h = s / 2;
    memset(full, 0, (size_t)n * n);
    for (int j = 0; j < w; j++)
        for (int i = 0; i < w; i++)
            if (hole[(size_t)j * w + i])
                for (int y = j * s - h; y <= j * s + h; y++)
                    for (int x = i * s - h; x <= i * s + h; x++)
                        if (x >= 0 && y >= 0 && x < n && y < n)
                            full[(size_t)y * n + x] = 1;
}

/* The (2^m+1)^2 mask whose stamp comes nearest the n x n hole samples
 * `full`: a mask sample is a hole when most of the samples it stamps are,
 * so that the stamp's boundary errs by half a mask spacing either way. */
static void coarsen(const uint8_t *full, int n, int m, uint8_t *hole)
{
    int w = (1 << m) + 1, s = (n - 1) / (w - 1), h = s / 2;
    for (int j = 0; j < w; j++)
        for (int i = 0; i < w; i++) {
            int in = 0, all = 0;
            for (int y = j * s - h; y <= j * s + h; y++)
                for (int x = i * s - h; x <= i * s + h; x++)
                    if (x >= 0 && y >= 0 && x < n && y < n)
                        all++, in += full[(size_t)y * n + x];
            hole[(size_t)j * w + i] = 2 * in > all;
        }
}

/* A part's mask for its image xyz (n x n, its samples in the mesh faces
 * face) and a share of `share` bytes,
 * coded (NULL when out of memory): on the image's grid, or on the finest
 * coarser one (down to a quarter of it) whose mask takes at most
 * MASK_SHARE of the share and, stamped, leaves the surface in one piece
 * with the same holes.  *m its grid, *len its bytes, *loops the boundary
 * loops left; dropped (n x n, or NULL) the samples a decoder drops by it. */
static uint8_t *part_mask(const sgi_mesh_part *p, const float *xyz, const int *face, int n,
                          size_t share, int *m, size_t *len, int *loops, uint8_t *dropped)
{
    int k = log2_of(n);
    size_t nn = (size_t)n * n;
    uint8_t *full = malloc(nn), *stamped = malloc(nn), *hole = malloc(nn), *best = NULL;
    sgi_hole_mask_stats hs = {0, 0};
    if (full && stamped && hole && sgi_hole_mask(p, xyz, face, n, sgi_rim_keep(share), full, &hs) == 0)
        best = sgi_mask_encode(full, (unsigned)k, len);
    if (best && dropped)
        memcpy(dropped, full, nn);
    *m = k;
    *loops = hs.holes;
    /* coarser while the mask takes more than its share of the bytes, down
     * to a quarter of the grid, or further while it leaves too few for the
     * coarsest levels (a small part's) */
    for (int c = k - 1; best && c >= SGI_MIN_MASK_LOG2; c--) {
        int starved = *len + MASK_STARVED > share;
        if (!starved && (c < k - 2 || *len <= MASK_SHARE * share))
            break;
        int lp, pieces;
        size_t l;
        coarsen(full, n, c, hole);
        stamp(hole, c, stamped, n);
        if (sgi_grid_surface_counts(stamped, n, &lp, &pieces) < 0 || pieces != 1 || lp != hs.holes)
            continue;
        uint8_t *t = sgi_mask_encode(hole, (unsigned)c, &l);
        if (!t)
            break;
        if (l >= *len) {
            free(t);
            continue;
        }
        free(best);
        best = t, *m = c, *len = l, *loops = lp;
        if (dropped)
            memcpy(dropped, stamped, nn);
    }
    free(full);
    free(stamped);
    free(hole);
    return best;
}

typedef struct {
    const sgi_mesh_part *p;
    size_t share;
} side_ctx;

/* what a candidate's part stream holds beside its version 3 stream: the
 * part fields and, with holes, the mask its image asks for (its samples
 * in hole) */
static long side_bytes(void *ctx, const float *xyz, const int *face, int n, uint8_t *hole)
{
    const side_ctx *sc = ctx;
    size_t len = 0;
    int loops, m;
    memset(hole, 0, (size_t)n * n);
    if (sc->p->holes) {
        uint8_t *mask = part_mask(sc->p, xyz, face, n, sc->share, &m, &len, &loops, hole);
        if (!mask)
            return -1;
        free(mask);
        if (len > SGI_MAX_MASK_BYTES)
            return LONG_MAX / 2; /* past what a decoder keeps: no budget holds it */
    }
    return (long)sgi_part_overhead(len);
}

/* the least a part stream of a candidate needs: its mask and part fields,
 * a header and the coarsest levels (0 when no candidate got so far) */
static size_t least_share(const sgi_mesh_stream *ms)
{
    size_t least = 0;
    for (int c = 0; c < ms->count; c++)
        if (ms->cand[c].side_bytes > 0 &&
            (least == 0 || (size_t)ms->cand[c].side_bytes + MASK_STARVED < least))
            least = (size_t)ms->cand[c].side_bytes + MASK_STARVED;
    return least;
}

/* Part stream s (n x n) decoded, its holes dropped, against the part's
 * own faces, without the patches: its symmetric RMS distance; -1 when out
 * of memory. */
static double own_rms(const sgi_mesh_part *p, const uint8_t *s, size_t len, int n)
{
    gim g = {0, NULL};
    sgi_trimesh dm = {0, 0, NULL, NULL}, own = sgi_part_own(p);
    sgi_surface_error e;
    double rms = -1;
    if (gim_decode(s, len, n, &g) == 0 && gim_to_trimesh(&g, &dm) == 0 &&
        sgi_surface_distance(&own, &dm, sgi_choice_samples(n), SGI_CHOICE_SEED, &e) == 0)
        rms = e.rms;
    gim_free(&g);
    sgi_trimesh_free(&dm);
    return rms;
}

/* Part i of np as a version 4 part stream within its share: each
 * candidate coded to the share less its own mask (sgi_side_data).  When
 * the share cannot hold a candidate's mask and coarsest levels, *need says
 * how much would. */
static uint8_t *encode_part(const sgi_mesh_part *p, int i, int np, const sgi_mesh_settings *s,
                            sgi_remesh_cache *cache, sgi_part_report *r, size_t *len, size_t *need,
                            char *err, size_t errlen)
{
    *need = 0;
    sgi_gim_options go = s->gim;
    sgi_encode_params cp = s->code;
    go.size = r->grid;
    /* a prefix of a file of several parts holds its first parts whole:
     * no cut of a part's own stream is what a viewer shows */
    go.serve_cuts = go.serve_cuts && np == 1;
    cp.max_bytes = r->share;
    /* a part of several may flatten (a thin plate of a CAD assembly), not
     * shrink to a point: what it loses is small against the shape */
    if (np > 1)
        cp.min_axes = 1;
    side_ctx sc = {p, r->share};
    sgi_trimesh own = sgi_part_own(p);
    sgi_side_data side = {side_bytes, &sc, &own, cache};
    sgi_mesh_stream ms;
    char why[256];
    if (sgi_encode_mesh(&p->mesh, &go, &cp, s->params, s->nparams, s->limb, s->rotations,
                        s->passes, &side, &ms, why, sizeof why) < 0) {
        size_t least = least_share(&ms);
        if (least > r->share) {
            *need = least;
            snprintf(err, errlen, "part %d of %d (%d faces, %d hole(s)): its mask and coarsest levels "
                     "need %zu bytes, past what the budget leaves it; more --bytes", i + 1, np,
                     p->nf_own, p->holes, least);
        } else {
            snprintf(err, errlen, "part %d of %d: %s", i + 1, np, why);
        }
        sgi_mesh_stream_free(&ms);
        return NULL;
    }
    r->psnr = sgi_reprojection_psnr(&ms.cand[ms.kept].rp);
    size_t mask_len = 0;
    int m = 0;
    uint8_t *mask = p->holes ? part_mask(p, ms.xyz, ms.face, go.size, r->share, &m, &mask_len, &r->loops, NULL)
                             : NULL;
    uint8_t *out = NULL;
    r->mask_grid = mask ? (1 << m) + 1 : 0;
    if (!p->holes || mask)
        out = sgi_write_part(ms.stream, ms.len, (unsigned)i, (unsigned)np, mask ? (unsigned)m : 0,
                             mask, mask_len, len);
    if (!out)
        snprintf(err, errlen, "part %d of %d: out of memory", i + 1, np);
    r->mask_bytes = mask_len;
    r->bytes = out ? *len : 0;
    r->rms = out && np > 1 ? own_rms(p, out, *len, go.size) : -1; /* for the split across parts */
    free(mask);
    sgi_mesh_stream_free(&ms);
    return out;
}

/* the least share of a part of `faces` faces with `holes` holes: less for
 * one of a few faces, whose grid's header and coarsest levels are smaller */
static size_t floor_of(int faces, int holes)
{
    if (faces <= SGI_FEW_FACES)
        return SGI_SMALL_PART_MIN_BYTES + (holes ? SGI_SMALL_PART_MASK_MIN_BYTES : 0);
    return holes ? SGI_PART_HOLES_MIN_BYTES : SGI_PART_MIN_BYTES;
}

/* the floors of parts[from .. np) */
static size_t floors_from(const sgi_mesh_part *parts, int from, int np)
{
    size_t sum = 0;
    for (int i = from; i < np; i++)
        sum += floor_of(parts[i].nf_own, parts[i].holes);
    return sum;
}

/* The np parts one after another, part i given the floor and the share
 * w[i] / sum(w) of the rest of the budget (with what the parts before it
 * left), its remeshings kept in cache[i] for the next split; *file, *used
 * and rep[] what came out.  0, or -1 with err. */
static int encode_split(const sgi_mesh_part *parts, int np, const sgi_mesh_settings *s, const double *w,
                        sgi_remesh_cache *cache, uint8_t **out, size_t *len, sgi_part_report *rep,
                        char *err, size_t errlen)
{
    size_t budget = s->code.max_bytes;
    double total = 0;
    for (int i = 0; i < np; i++)
        total += w[i];
    uint8_t *file = NULL;
    size_t used = 0, given = 0, spare = budget - floors_from(parts, 0, np);
    int rc = 0;
    for (int i = 0; i < np && rc == 0; i++) {
        sgi_part_report *r = &rep[i];
        memset(r, 0, sizeof *r);
        r->faces = parts[i].nf_own;
        r->holes = parts[i].holes;
        given += floor_of(parts[i].nf_own, parts[i].holes) + (size_t)((double)spare * w[i] / total);
        if (i == np - 1)
            given = budget;
        r->share = given - used; /* with what the parts before left */
        size_t after = floors_from(parts, i + 1, np), room = budget - used - after;
        if (r->share > room)
            r->share = room;
        r->grid = sgi_part_grid(r->faces, r->share, s->gim.size);
        fprintf(stderr, "sgi-encode: part %d of %d: %d faces, %d hole%s; %zu bytes, %dx%d\n",
                i + 1, np, r->faces, r->holes, r->holes == 1 ? "" : "s", r->share, r->grid, r->grid);
        size_t plen, need;
        uint8_t *ps = encode_part(&parts[i], i, np, s, &cache[i], r, &plen, &need, err, errlen);
        /* a part whose mask its share cannot hold takes what it needs from
         * the parts after it, while they keep their floor */
        if (!ps && need && used + need + after <= budget) {
            r->share = need;
            given = used + need;
            ps = encode_part(&parts[i], i, np, s, &cache[i], r, &plen, &need, err, errlen);
        }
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

/* The squared surface error of a part coded as r reports it, over its
 * own area: its decode's RMS distance to its own faces squared; -1 when
 * not measured. */
static double part_error(const sgi_part_report *r, double area)
{
    return r->rms >= 0 ? area * r->rms * r->rms : -1;
}

/* The shares at equal rate-distortion slope, from one coding of every
 * part: each part's error e taken to fall as (coded bytes)^-SLOPE_GAMMA,
 * the total error is least where every part's slope is the same, at coded
 * bytes in proportion to (e c^g)^(1 / (g + 1)).  Into w (the weights of
 * encode_split); 0 when they differ from the first shares by less than
 * SPLIT_CHANGE, or a part's error was not measured. */
#define SLOPE_GAMMA 2.3  /* bunny00 at 1.5 / 3 / 6 / 12 KB: 6.8, 8.7, 6.9 dB a doubling */
#define SPLIT_CHANGE 0.1
static int equal_slope(int np, const sgi_part_report *rep, const double *area, size_t budget, double *w)
{
    double sum = 0, fixed = 0, change = 0, *t = malloc(sizeof(double) * 2 * (size_t)np), *over = t + np;
    if (!t)
        return 0;
    for (int i = 0; i < np; i++) {
        double e = part_error(&rep[i], area[i]);
        over[i] = SGI_HDR_PARTS_FIXED_SIZE + (double)rep[i].mask_bytes; /* what is not the image's */
        double c = (double)rep[i].bytes - over[i];
        if (e < 0 || c <= 0) {
            free(t);
            return 0;
        }
        t[i] = pow(e * pow(c, SLOPE_GAMMA), 1 / (SLOPE_GAMMA + 1));
        sum += t[i], fixed += over[i];
    }
    for (int i = 0; i < np; i++) {
        double want = over[i] + ((double)budget - fixed) * t[i] / sum; /* its bytes at equal slope */
        change = fmax(change, fabs(want - (double)rep[i].share) / (double)rep[i].share);
        w[i] = fmax(want - (double)floor_of(rep[i].faces, rep[i].holes), 1);
    }
    free(t);
    return change >= SPLIT_CHANGE;
}

/* the parts' total error, from their reports; -1 if one was not measured */
static double total_error(int np, const sgi_part_report *rep, const double *area)
{
    double sum = 0;
    for (int i = 0; i < np; i++) {
        double e = part_error(&rep[i], area[i]);
        if (e < 0)
            return -1;
        sum += e;
    }
    return sum;
}

/* The budget split by area first; a shape of several parts is then coded
 * again at equal rate-distortion slope from what the first coding
 * measured, and the file of less total error is kept. */
int sgi_encode_parts(const sgi_mesh_part *parts, int np, const sgi_mesh_settings *s,
                     uint8_t **out, size_t *len, sgi_part_report *rep, char *err, size_t errlen)
{
    if (np < 1) {
        snprintf(err, errlen, "no part to code");
        return -1;
    }
    size_t budget = s->code.max_bytes, floor = floors_from(parts, 0, np);
    if (budget < floor) {
        if (np == 1)
            snprintf(err, errlen, "a shape with holes needs at least %zu bytes (--bytes)", floor);
        else
            snprintf(err, errlen, "%d parts need at least %zu bytes (--bytes): %zu a part (%zu with "
                     "holes), %zu one of %d faces or fewer (%zu with holes)", np, floor,
                     floor_of(SGI_FEW_FACES + 1, 0), floor_of(SGI_FEW_FACES + 1, 1),
                     floor_of(SGI_FEW_FACES, 0), SGI_FEW_FACES, floor_of(SGI_FEW_FACES, 1));
        return -1;
    }
    double *area = malloc(sizeof(double) * (size_t)np), *w = malloc(sizeof(double) * (size_t)np);
    sgi_part_report *again = malloc(sizeof *again * (size_t)np);
    /* the parts' remeshings, kept from the split by area for the one at
     * equal slope: a part's grid changes only where its share crosses 600
     * bytes or SGI_FULL_GRID_BYTES, its parametrization only with a share
     * between SGI_NORMALS_LOW_BYTES and SGI_NORMALS_FULL_BYTES */
    sgi_remesh_cache *cache = calloc((size_t)np, sizeof *cache);
    int rc = -1;
    if (!area || !w || !again || !cache) {
        snprintf(err, errlen, "out of memory");
        goto done;
    }
    for (int i = 0; i < np; i++)
        area[i] = own_area(&parts[i]);
    if ((rc = encode_split(parts, np, s, area, cache, out, len, rep, err, errlen)) < 0)
        goto done;
    if (np > 1 && equal_slope(np, rep, area, budget, w)) {
        uint8_t *file;
        size_t used;
        char why[256];
        fprintf(stderr, "sgi-encode: the parts again, at equal rate-distortion slope\n");
        double before = total_error(np, rep, area);
        if (encode_split(parts, np, s, w, cache, &file, &used, again, why, sizeof why) == 0) {
            double after = total_error(np, again, area);
            int better = after >= 0 && after < before;
            fprintf(stderr, "sgi-encode: the parts' estimated error: by area %.4g, at equal slope %.4g: "
                    "%s kept\n", before, after, better ? "equal slope" : "by area");
            if (better) {
                free(*out);
                *out = file, *len = used;
                memcpy(rep, again, sizeof *again * (size_t)np);
            } else {
                free(file);
            }
        }
    }
done:
    for (int i = 0; cache && i < np; i++)
        sgi_remesh_cache_free(&cache[i]);
    free(cache);
    free(area);
    free(w);
    free(again);
    return rc;
}
