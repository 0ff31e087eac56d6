/* butterfly.c - lifted Butterfly wavelets on the octahedron grid, both
 * directions, integers only. */
#include "butterfly.h"

#include "frame_stencil.h"
#include "sgi_format.h"
#include "sgi_grid.h"

typedef struct {
    int x, y;
} pt;

/* floor((v + 8) / 16), the same on every compiler */
static int64_t round16(int64_t v)
{
    v += 8;
    return v >= 0 ? v / 16 : -((15 - v) / 16);
}

/* Non-zero when the cell centred on level point (x, y) (odd coordinates,
 * at most a few samples outside the grid) is split by "/": the quadrants
 * of the image, continued outside it as a checkerboard. */
static int slash(uint32_t m, int x, int y)
{
    unsigned h = (m - 1) / 2, off = 4 * h; /* the stencils stay within 4h of the grid */
    return !((((unsigned)(x + (int)off)) / h + ((unsigned)(y + (int)off)) / h) & 1u);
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

static const int8_t predict_w[8] = {8, 8, 2, 2, -1, -1, -1, -1};

/* A level's regular stencils: away from the border and the quadrant
 * lines every stencil of a kind (row, column or diagonal edge, "/" or "\")
 * is the same set of offsets, so the inner samples skip the lattice walk. */
typedef struct {
    uint32_t n, stride, m;
    int h;                 /* the quadrant lines: x = h, y = h */
    int fast;              /* quadrants wide enough to hold a stencil */
    int32_t off[2][3][8];  /* [slash][kind][point]: int32 offsets in the image */
} level;

/* 0: on a row edge, 1: a column edge, 2: a diagonal */
static int kind_of(int x, int y)
{
    return (x & 1) ? ((y & 1) ? 2 : 0) : 1;
}

static void level_init(level *L, uint32_t n, uint32_t stride, uint32_t m)
{
    L->n = n, L->stride = stride, L->m = m, L->h = (int)(m - 1) / 2;
    L->fast = L->h >= 8;
    if (!L->fast)
        return;
    for (int sl = 0; sl < 2; sl++)
        for (int k = 0; k < 3; k++) {
            /* a sample of that kind well inside the upper-left ("/") or the
             * upper-right ("\") quadrant */
            int x = (sl ? 3 : L->h + 3) + (k == 1), y = 3 + (k == 0);
            pt s[8];
            stencil(m, x, y, s);
            for (int i = 0; i < 8; i++)
                L->off[sl][k][i] = ((s[i].y - y) * (int32_t)n + (s[i].x - x)) * (int32_t)stride * 3;
        }
}

/* Non-zero when the points within r of (x, y) lie inside the grid and on
 * one side of each quadrant line (a point on a line is on both sides). */
static int inside(const level *L, int x, int y, int r)
{
    int e = (int)L->m - 1;
    return x >= r && y >= r && x + r <= e && y + r <= e && (x + r <= L->h || x - r >= L->h) &&
           (y + r <= L->h || y - r >= L->h);
}

/* the Butterfly prediction of odd sample (x, y), added with sign +1 or -1 */
static void predict(int32_t *img, const level *L, int x, int y, int sign)
{
    int64_t acc[3] = {0, 0, 0};
    int32_t *p = img + ((uint32_t)y * L->stride * L->n + (uint32_t)x * L->stride) * 3u;
    if (L->fast && inside(L, x, y, 3)) {
        const int32_t *o = L->off[slash(L->m, x | 1, y | 1)][kind_of(x, y)];
        for (int i = 0; i < 8; i++)
            for (int k = 0; k < 3; k++)
                acc[k] += (int64_t)predict_w[i] * p[o[i] + k];
    } else {
        pt s[8];
        stencil(L->m, x, y, s);
        for (int i = 0; i < 8; i++) {
            const int32_t *q = img + sgi_grid_index(L->n, L->stride, L->m, s[i].x, s[i].y);
            for (int k = 0; k < 3; k++)
                acc[k] += (int64_t)predict_w[i] * q[k];
        }
    }
    for (int k = 0; k < 3; k++)
        p[k] = sgi_sample_sat((int64_t)p[k] + sign * round16(acc[k]));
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
        p[k] = sgi_sample_sat((int64_t)p[k] + sign * round16(w * acc[k]));
}

/* the update of a row's inner even samples, all of valence 6 in one
 * quadrant: the four edge neighbours and the quadrant's diagonal pair */
static void update_inner(int32_t *img, const level *L, int x, int y, int sign)
{
    int32_t col = (int32_t)(L->stride * 3), row = col * (int32_t)L->n;
    int32_t diag = slash(L->m, x + 1, y + 1) ? row - col : row + col;
    int32_t *p = img + (uint32_t)y * (uint32_t)row + (uint32_t)x * (uint32_t)col;
    for (int k = 0; k < 3; k++) {
        int64_t acc = (int64_t)p[k + col] + p[k - col] + p[k + row] + p[k - row] + p[k + diag] +
                      p[k - diag];
        p[k] = sgi_sample_sat((int64_t)p[k] + sign * round16(2 * acc));
    }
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

/* the six faces of a stencil, wound alike: the two beside the edge weigh 4 */
static const uint8_t face[6][3] = {{0, 1, 2}, {1, 0, 3}, {0, 2, 4}, {2, 1, 5}, {3, 0, 6}, {1, 3, 7}};

/* the weighted normal of the stencil's faces, its edges scaled alike so
 * that the weights hold, brought under 2^15 (scalars: this runs deep in the
 * decoder's stack) */
static void stencil_normal(const int32_t *img, const uint32_t at[8], sgi_ivec *nrm)
{
    uint32_t bits = 0;
    for (int i = 0; i < 6; i++)
        for (int j = 1; j <= 2; j++)
            for (int k = 0; k < 3; k++) {
                int32_t d = img[at[face[i][j]] + k] - img[at[face[i][0]] + k];
                bits |= d < 0 ? 0u - (uint32_t)d : (uint32_t)d;
            }
    unsigned sh = sgi_ivec_fit(bits);
    int64_t sum[3] = {0, 0, 0};
    for (int i = 0; i < 6; i++) {
        const int32_t *o = img + at[face[i][0]], *p = img + at[face[i][1]], *q = img + at[face[i][2]];
        int32_t a[3], b[3];
        for (int k = 0; k < 3; k++) {
            a[k] = sgi_ivec_shift32(p[k] - o[k], sh);
            b[k] = sgi_ivec_shift32(q[k] - o[k], sh);
        }
        int32_t w = i < 2 ? 4 : 1;
        for (int k = 0; k < 3; k++) /* each cross product is under 2^31 */
            sum[k] += (int64_t)w * (a[(k + 1) % 3] * b[(k + 2) % 3] - a[(k + 2) % 3] * b[(k + 1) % 3]);
    }
    unsigned fit = sgi_ivec_fit(sgi_bits_of(sum, 3));
    for (int k = 0; k < 3; k++)
        nrm->v[k] = (int32_t)sgi_ivec_shift(sum[k], fit);
}

void sgi_bfly_frame(const int32_t *img, uint32_t n, uint32_t stride, uint32_t m, int x, int y,
                    sgi_ivec f[3])
{
    uint32_t at[8];
    {
        pt s[8];
        stencil(m, x, y, s);
        for (int i = 0; i < 8; i++)
            at[i] = sgi_grid_index(n, stride, m, s[i].x, s[i].y);
    }
    sgi_ivec nrm;
    stencil_normal(img, at, &nrm);
    const sgi_frame_stencil *st = &sgi_frame_stencils[(x & 1) ? ((y & 1) ? 2 : 0) : 1];
    sgi_ivec row = {{0, 0, 0}};
    for (int p = 0; p < 2; p++) {
        const int32_t *a = img + sgi_grid_index(n, stride, m, x + st->row[p][0], y + st->row[p][1]);
        const int32_t *b = img + sgi_grid_index(n, stride, m, x + st->row[p][2], y + st->row[p][3]);
        for (int k = 0; k < 3; k++)
            row.v[k] += a[k] - b[k];
    }
    /* sgi_ivec_frame gives X' = unit(row x N), Y' = N x X'; the paper's
     * Y = unit(N x row) is -X' and its X = Y x N is Y' */
    sgi_ivec_frame(nrm, row, f);
    sgi_ivec x2 = f[0];
    f[0] = f[1];
    for (int k = 0; k < 3; k++)
        f[1].v[k] = -x2.v[k];
}
