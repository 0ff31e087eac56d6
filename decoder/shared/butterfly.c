/* butterfly.c - lifted Butterfly wavelets on the octahedron grid, both
 * directions, integers only. */
#include "butterfly.h"

#include "frame_stencil.h"
#include "sgi_format.h"
#include "sgi_grid.h"

typedef struct {
    int x, y;
} pt;

/* x + sign * floor((v + 8) / 16), saturated: for samples in range the
 * rounded term is under 1.5 * 2^28 (the prediction's weights sum to 24/16
 * of a sample at most, the update's to 18/16), so the sum is 32-bit */
static inline int32_t add_rounded(int32_t x, int64_t v, int sign)
{
    int32_t r = (int32_t)((v + 8) >> 4); /* an arithmetic shift, as everywhere in the decoder */
    return sgi_sample_sat(sign > 0 ? x + r : x - r);
}

/* Non-zero when the cell centred on level point (x, y) (odd coordinates,
 * at most a few samples outside the grid) is split by "/": the quadrants
 * of the image, continued outside it as a checkerboard. */
static int slash(uint32_t m, int x, int y)
{
    unsigned h = (m - 1) / 2, off = 4 * h; /* the stencils stay within 4h of the grid */
    return !((((unsigned)(x + (int)off)) / h + ((unsigned)(y + (int)off)) / h) & 1u);
}

/* slash() for a cell centre inside the grid: its quadrant, no division */
static inline int slash_inside(int h, int x, int y)
{
    return (x < h) == (y < h);
}

/* The vertex across the coarse edge (p, q) from r: for a cell's diagonal,
 * the cell's other corner; for a row or column edge, the far end of the
 * diagonal of the cell beyond it. */
static pt opposite(uint32_t m, pt p, pt q, pt r)
{
    pt o;
    if (p.x != q.x && p.y != q.y) {
        o.x = p.x;
        o.y = q.y;
        if (o.x == r.x && o.y == r.y) {
            o.x = q.x;
            o.y = p.y;
        }
        return o;
    }
    if (p.y == q.y) { /* "/" ends top right and bottom left */
        int x0 = p.x < q.x ? p.x : q.x, up = r.y > p.y;
        o.y = up ? p.y - 2 : p.y + 2;
        o.x = slash(m, x0 + 1, (p.y + o.y) / 2) == up ? x0 + 2 : x0;
        return o;
    }
    int y0 = p.y < q.y ? p.y : q.y, left = r.x > p.x;
    o.x = left ? p.x - 2 : p.x + 2;
    o.y = slash(m, (p.x + o.x) / 2, y0 + 1) == left ? y0 + 2 : y0;
    return o;
}

/* The Butterfly stencil of odd sample (x, y): the edge a, b, the opposite
 * vertices c, d, the wings e, f (beside c) and g, h (beside d). */
static void stencil(uint32_t m, int x, int y, pt s[8])
{
    pt a, b, c, d;
    if (!(y & 1)) { /* on a row edge */
        a.x = x - 1, a.y = y, b.x = x + 1, b.y = y;
        pt below = {x, y + 1}, above = {x, y - 1};
        c = opposite(m, a, b, below);
        d = opposite(m, a, b, above);
    } else if (!(x & 1)) { /* on a column edge */
        a.x = x, a.y = y - 1, b.x = x, b.y = y + 1;
        pt right = {x + 1, y}, left = {x - 1, y};
        c = opposite(m, a, b, right);
        d = opposite(m, a, b, left);
    } else if (slash(m, x, y)) { /* on a "/" diagonal */
        a.x = x + 1, a.y = y - 1, b.x = x - 1, b.y = y + 1;
        c.x = x - 1, c.y = y - 1, d.x = x + 1, d.y = y + 1;
    } else {
        a.x = x - 1, a.y = y - 1, b.x = x + 1, b.y = y + 1;
        c.x = x + 1, c.y = y - 1, d.x = x - 1, d.y = y + 1;
    }
    s[0] = a, s[1] = b, s[2] = c, s[3] = d;
    s[4] = opposite(m, a, c, b);
    s[5] = opposite(m, b, c, a);
    s[6] = opposite(m, a, d, b);
    s[7] = opposite(m, b, d, a);
}

/* A level's regular stencils: away from the border and the quadrant
 * lines every stencil of a kind (row, column or diagonal edge, "/" or "\")
 * is the same set of offsets, so the inner samples skip the lattice walk. */
typedef struct {
    uint32_t n, stride, m;
    int h;                 /* the quadrant lines: x = h, y = h */
    int fast;              /* quadrants wide enough to hold a stencil */
    int32_t off[2][3][8];  /* [slash][kind][point]: int32 offsets in the image */
} level;

/* Inside a quadrant every stencil of a kind is the same set of offsets:
 * [slash][kind][point] = {dx, dy}, as stencil() walks them ("\" for slash
 * 0, "/" for 1; tools: print stencil()'s points of a sample well inside
 * each quadrant; the pinned decodes of make test change if they differ). */
static const int8_t inner_stencil[2][3][8][2] = {
    {{{-1, 0}, {1, 0}, {-1, -2}, {1, 2}, {-3, -2}, {1, -2}, {-1, 2}, {3, 2}},
     {{0, -1}, {0, 1}, {-2, -1}, {2, 1}, {-2, -3}, {-2, 1}, {2, -1}, {2, 3}},
     {{-1, -1}, {1, 1}, {1, -1}, {-1, 1}, {-1, -3}, {3, 1}, {-3, -1}, {1, 3}}},
    {{{-1, 0}, {1, 0}, {1, -2}, {-1, 2}, {-1, -2}, {3, -2}, {-3, 2}, {1, 2}},
     {{0, -1}, {0, 1}, {-2, 1}, {2, -1}, {-2, -1}, {-2, 3}, {2, -3}, {2, 1}},
     {{1, -1}, {-1, 1}, {-1, -1}, {1, 1}, {1, -3}, {-3, 1}, {3, -1}, {-1, 3}}},
};

/* a point {dx, dy} of an inner stencil as an offset in the image, in ints */
static inline int32_t inner_offset(uint32_t n, uint32_t stride, const int8_t d[2])
{
    return (d[1] * (int32_t)n + d[0]) * (int32_t)stride * 3;
}

static void level_init(level *L, uint32_t n, uint32_t stride, uint32_t m)
{
    L->n = n, L->stride = stride, L->m = m, L->h = (int)(m - 1) / 2;
    L->fast = L->h >= 8;
    for (int sl = 0; sl < 2; sl++)
        for (int k = 0; k < 3; k++)
            for (int i = 0; i < 8; i++)
                L->off[sl][k][i] = inner_offset(n, stride, inner_stencil[sl][k][i]);
}

/* Non-zero when the points within r of (x, y) lie inside the m x m grid and
 * on one side of each quadrant line h (a point on a line is on both sides). */
static int inside_grid(int m, int h, int x, int y, int r)
{
    int e = m - 1;
    return x >= r && y >= r && x + r <= e && y + r <= e && (x + r <= h || x - r >= h) &&
           (y + r <= h || y - r >= h);
}

static int inside(const level *L, int x, int y, int r)
{
    return inside_grid((int)L->m, L->h, x, y, r);
}

/* the weighted sum of component k over the stencil's points: 8 (a + b)
 * + 2 (c + d) - (e + f + g + h), written out (a compiler at -O2 need not) */
static inline int64_t predict_sum(const int32_t *const q[8], int k)
{
    return 8 * ((int64_t)q[0][k] + q[1][k]) + 2 * ((int64_t)q[2][k] + q[3][k]) -
           ((int64_t)q[4][k] + q[5][k] + q[6][k] + q[7][k]);
}

/* the Butterfly prediction of odd sample (x, y), added with sign +1 or -1 */
static void predict(int32_t *img, const level *L, int x, int y, int sign)
{
    int32_t *p = img + ((uint32_t)y * L->stride * L->n + (uint32_t)x * L->stride) * 3u;
    const int32_t *q[8];
    if (L->fast && inside(L, x, y, 3)) {
        const int32_t *o = L->off[slash_inside(L->h, x | 1, y | 1)][sgi_frame_kind(x, y)];
        for (int i = 0; i < 8; i++)
            q[i] = p + o[i];
    } else {
        pt s[8];
        stencil(L->m, x, y, s);
        for (int i = 0; i < 8; i++)
            q[i] = img + sgi_grid_index(L->n, L->stride, L->m, s[i].x, s[i].y);
    }
    p[0] = add_rounded(p[0], predict_sum(q, 0), sign);
    p[1] = add_rounded(p[1], predict_sum(q, 1), sign);
    p[2] = add_rounded(p[2], predict_sum(q, 2), sign);
}

/* the update of even sample (x, y) from its odd neighbours, with sign */
static void update(int32_t *img, const level *L, int x, int y, int sign)
{
    static const int8_t nb[8][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1},
                                    {1, 1}, {-1, -1}, {1, -1}, {-1, 1}};
    int64_t acc[3] = {0, 0, 0};
    int count = 0;
    for (int i = 0; i < 8; i++) {
        int dx = nb[i][0], dy = nb[i][1];
        /* a diagonal neighbour only along its cell's diagonal */
        if (dx && dy && slash(L->m, x + dx, y + dy) != (dx != dy))
            continue;
        const int32_t *q = img + sgi_grid_index(L->n, L->stride, L->m, x + dx, y + dy);
        for (int k = 0; k < 3; k++)
            acc[k] += q[k];
        count++;
    }
    int64_t w = count == 6 ? 2 : 3; /* the octahedron's vertices: valence 4 */
    int32_t *p = img + sgi_grid_index(L->n, L->stride, L->m, x, y);
    for (int k = 0; k < 3; k++)
        p[k] = add_rounded(p[k], w * acc[k], sign);
}

static inline int32_t update_one(const int32_t *p, int32_t col, int32_t row, int32_t diag, int sign)
{
    int64_t acc = (int64_t)p[col] + p[-col] + p[row] + p[-row] + p[diag] + p[-diag];
    return add_rounded(*p, 2 * acc, sign);
}

/* the update of a row's inner even samples, all of valence 6 in one
 * quadrant: the four edge neighbours and the quadrant's diagonal pair */
static void update_inner(int32_t *img, const level *L, int x, int y, int sign)
{
    int32_t col = (int32_t)(L->stride * 3), row = col * (int32_t)L->n;
    int32_t diag = slash_inside(L->h, x + 1, y + 1) ? row - col : row + col;
    int32_t *p = img + (uint32_t)y * (uint32_t)row + (uint32_t)x * (uint32_t)col;
    p[0] = update_one(p, col, row, diag, sign);
    p[1] = update_one(p + 1, col, row, diag, sign);
    p[2] = update_one(p + 2, col, row, diag, sign);
}

static void predict_pass(int32_t *img, const level *L, int sign)
{
    for (int y = 0; y < (int)L->m; y++)
        for (int x = (y & 1) ? 0 : 1; x < (int)L->m; x += (y & 1) ? 1 : 2)
            predict(img, L, x, y, sign);
}

static void update_pass(int32_t *img, const level *L, int sign)
{
    for (int y = 0; y < (int)L->m; y += 2)
        for (int x = 0; x < (int)L->m; x += 2) {
            if (inside(L, x, y, 1) && x != L->h && y != L->h)
                update_inner(img, L, x, y, sign);
            else
                update(img, L, x, y, sign);
        }
}

void sgi_bfly_forward(int32_t *img, uint32_t n, uint32_t stride, uint32_t m)
{
    level L;
    level_init(&L, n, stride, m);
    predict_pass(img, &L, -1);
    update_pass(img, &L, +1);
}

void sgi_bfly_inverse(int32_t *img, uint32_t n, uint32_t stride, uint32_t m)
{
    level L;
    level_init(&L, n, stride, m);
    update_pass(img, &L, -1);
    predict_pass(img, &L, +1);
}

static inline uint32_t diff_bits(const int32_t *p, const int32_t *o)
{
    return sgi_abs32(p[0] - o[0]) | sgi_abs32(p[1] - o[1]) | sgi_abs32(p[2] - o[2]);
}

/* the face (o, p, q)'s normal, its edges shifted down by sh, times w */
static inline void add_face(const int32_t *o, const int32_t *p, const int32_t *q, unsigned sh,
                            int32_t w, int64_t sum[3])
{
    int32_t a0 = sgi_ivec_shift32(p[0] - o[0], sh), a1 = sgi_ivec_shift32(p[1] - o[1], sh),
            a2 = sgi_ivec_shift32(p[2] - o[2], sh);
    int32_t b0 = sgi_ivec_shift32(q[0] - o[0], sh), b1 = sgi_ivec_shift32(q[1] - o[1], sh),
            b2 = sgi_ivec_shift32(q[2] - o[2], sh);
    sum[0] += (int64_t)w * (a1 * b2 - a2 * b1); /* each cross product is under 2^31 */
    sum[1] += (int64_t)w * (a2 * b0 - a0 * b2);
    sum[2] += (int64_t)w * (a0 * b1 - a1 * b0);
}

/* the weighted normal of the stencil's six faces, wound alike (the two
 * beside the edge weigh 4), their edges scaled alike so that the weights
 * hold, brought under 2^15 (scalars: this runs deep in the decoder's stack) */
static void stencil_normal(const int32_t *img, const uint32_t at[8], sgi_ivec *nrm)
{
    const int32_t *a = img + at[0], *b = img + at[1], *c = img + at[2], *d = img + at[3];
    const int32_t *e = img + at[4], *f = img + at[5], *g = img + at[6], *h = img + at[7];
    /* faces (a b c) (b a d) (a c e) (c b f) (d a g) (b d h) */
    uint32_t bits = diff_bits(b, a) | diff_bits(c, a) | diff_bits(a, b) | diff_bits(d, b) |
                    diff_bits(c, a) | diff_bits(e, a) | diff_bits(b, c) | diff_bits(f, c) |
                    diff_bits(a, d) | diff_bits(g, d) | diff_bits(d, b) | diff_bits(h, b);
    unsigned sh = sgi_ivec_fit(bits);
    int64_t sum[3] = {0, 0, 0};
    add_face(a, b, c, sh, 4, sum);
    add_face(b, a, d, sh, 4, sum);
    add_face(a, c, e, sh, 1, sum);
    add_face(c, b, f, sh, 1, sum);
    add_face(d, a, g, sh, 1, sum);
    add_face(b, d, h, sh, 1, sum);
    unsigned fit = sgi_ivec_fit(sgi_bits_of(sum, 3));
    nrm->v[0] = (int32_t)sgi_ivec_shift(sum[0], fit);
    nrm->v[1] = (int32_t)sgi_ivec_shift(sum[1], fit);
    nrm->v[2] = (int32_t)sgi_ivec_shift(sum[2], fit);
}

/* where the stencil's points lie: plain offsets well inside a quadrant (then
 * *inner is set), the lattice walk and the boundary rules elsewhere */
static void frame_points(uint32_t n, uint32_t stride, uint32_t m, int x, int y, uint32_t at[8],
                         int *inner)
{
    int h = (int)(m - 1) / 2;
    *inner = h >= 8 && inside_grid((int)m, h, x, y, 3);
    if (*inner) {
        int32_t base = (int32_t)sgi_grid_index(n, stride, m, x, y);
        const int8_t(*d)[2] = inner_stencil[slash_inside(h, x | 1, y | 1)][sgi_frame_kind(x, y)];
        for (int i = 0; i < 8; i++)
            at[i] = (uint32_t)(base + inner_offset(n, stride, d[i]));
        return;
    }
    pt s[8];
    stencil(m, x, y, s);
    for (int i = 0; i < 8; i++)
        at[i] = sgi_grid_index(n, stride, m, s[i].x, s[i].y);
}

void sgi_bfly_frame(const int32_t *img, uint32_t n, uint32_t stride, uint32_t m, int x, int y,
                    sgi_ivec f[3])
{
    uint32_t at[8];
    int inner;
    frame_points(n, stride, m, x, y, at, &inner);
    sgi_ivec nrm;
    stencil_normal(img, at, &nrm);
    sgi_ivec row = sgi_frame_direction(img, n, stride, m, x, y, inner,
                                       sgi_frame_stencils[sgi_frame_kind(x, y)].row);
    /* sgi_ivec_frame gives X' = unit(row x N), Y' = N x X'; the paper's
     * Y = unit(N x row) is -X' and its X = Y x N is Y' */
    sgi_ivec_frame(nrm, row, f);
    sgi_ivec x2 = f[0];
    f[0] = f[1];
    f[1].v[0] = -x2.v[0];
    f[1].v[1] = -x2.v[1];
    f[1].v[2] = -x2.v[2];
}
