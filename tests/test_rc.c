/* test_rc - the range coder: round trips, and exact truncation. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

#include <cmocka.h>

#include "encoder/range_coder.h"
#include "decoder/range_coder.h"

#define NSYM 20000
#define NCTX 8

typedef struct {
    uint8_t bits[NSYM];
    uint8_t ctx[NSYM];
    uint32_t need[NSYM]; /* bytes a decoder needs before symbol i */
    sgi_rc_enc rc;
} coded;

/* skewed, context-dependent random bits */
static void make(coded *c, uint32_t seed)
{
    sgi_ctx ctx[NCTX];
    for (int i = 0; i < NCTX; i++)
        sgi_ctx_init(&ctx[i]);
    sgi_rc_enc_init(&c->rc);
    for (int i = 0; i < NSYM; i++) {
        seed = seed * 1664525u + 1013904223u;
        c->ctx[i] = (uint8_t)((seed >> 28) % NCTX);
        c->bits[i] = ((seed >> 8) & 0xFFFF) < (uint32_t)(4000 + 7000 * c->ctx[i]);
        c->need[i] = (uint32_t)sgi_rc_enc_bytes_needed(&c->rc);
        sgi_rc_enc_bit(&c->rc, &ctx[c->ctx[i]], c->bits[i]);
    }
    sgi_rc_enc_finish(&c->rc);
}

/* each test decodes with both decoders: the branching one, and the one
 * without a branch on the bit that the scan asks its near-random bits of */
static int even; /* which one */

static int dec_bit(sgi_rc_dec *rc, sgi_ctx *c, const uint8_t **in, const uint8_t *end)
{
    return even ? sgi_rc_dec_bit_even(rc, c, in, end) : sgi_rc_dec_bit(rc, c, in, end);
}

/* decode with only the first `avail` bytes: returns symbols decoded */
static int decode(const coded *c, size_t avail, int *mismatch)
{
    sgi_ctx ctx[NCTX];
    for (int i = 0; i < NCTX; i++)
        sgi_ctx_init(&ctx[i]);
    sgi_rc_dec rc;
    sgi_rc_dec_init(&rc);
    const uint8_t *in = c->rc.buf, *end = c->rc.buf + avail;
    *mismatch = 0;
    for (int i = 0; i < NSYM; i++) {
        int b = dec_bit(&rc, &ctx[c->ctx[i]], &in, end);
        if (b < 0)
            return i;
        if (b != c->bits[i])
            (*mismatch)++;
    }
    return NSYM;
}

static void round_trip(void **state)
{
    (void)state;
    static coded c;
    make(&c, 1);
    int mism;
    assert_int_equal(decode(&c, c.rc.len, &mism), NSYM);
    assert_int_equal(mism, 0);
    /* skewed bits compress */
    assert_true(c.rc.len < NSYM / 8);
    sgi_rc_enc_free(&c.rc);
}

/* A decoder holding T bytes decodes exactly the symbols the encoder said it
 * could, and every one of them correctly. */
static void truncation_is_exact(void **state)
{
    (void)state;
    static coded c;
    make(&c, 7);
    for (size_t t = 0; t <= c.rc.len; t += 1 + t / 16) {
        int mism, got = decode(&c, t, &mism);
        int expect = 0;
        while (expect < NSYM && c.need[expect] <= t)
            expect++;
        assert_int_equal(got, expect);
        assert_int_equal(mism, 0);
    }
    sgi_rc_enc_free(&c.rc);
}

/* Decoding resumes where the input ran out, byte by byte. */
static void resumes_between_symbols(void **state)
{
    (void)state;
    static coded c;
    make(&c, 3);
    sgi_ctx ctx[NCTX];
    for (int i = 0; i < NCTX; i++)
        sgi_ctx_init(&ctx[i]);
    sgi_rc_dec rc;
    sgi_rc_dec_init(&rc);
    const uint8_t *in = c.rc.buf;
    size_t given = 0;
    for (int i = 0; i < NSYM; i++) {
        int b;
        while ((b = dec_bit(&rc, &ctx[c.ctx[i]], &in, c.rc.buf + given)) < 0) {
            assert_true(given < c.rc.len);
            given++;
        }
        assert_int_equal(b, c.bits[i]);
    }
    sgi_rc_enc_free(&c.rc);
}

/* The update without a branch is the update, for every state and bit. */
static void even_update_is_the_update(void **state)
{
    (void)state;
    for (uint32_t p = 1; p < (1u << SGI_PROB_BITS); p++)
        for (uint8_t n = 0; n <= 30; n++)
            for (int bit = 0; bit <= 1; bit++) {
                sgi_ctx a = {(uint16_t)p, n}, b = a;
                sgi_ctx_update(&a, bit);
                sgi_ctx_update_even(&b, bit);
                if (a.p != b.p || a.n != b.n)
                    fail_msg("p %u n %u bit %d: %u/%u against %u/%u", p, n, bit, b.p, b.n, a.p, a.n);
            }
}

static void model_stays_in_range(void **state)
{
    (void)state;
    sgi_ctx c;
    sgi_ctx_init(&c);
    for (int i = 0; i < 10000; i++) {
        sgi_ctx_update(&c, 0);
        assert_true(c.p > 0 && c.p < (1u << SGI_PROB_BITS));
    }
    for (int i = 0; i < 10000; i++) {
        sgi_ctx_update(&c, 1);
        assert_true(c.p > 0 && c.p < (1u << SGI_PROB_BITS));
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(round_trip),
        cmocka_unit_test(truncation_is_exact),
        cmocka_unit_test(resumes_between_symbols),
        cmocka_unit_test(model_stays_in_range),
        cmocka_unit_test(even_update_is_the_update),
    };
    int failed = cmocka_run_group_tests_name("range coder", tests, NULL, NULL);
    even = 1;
    return failed + cmocka_run_group_tests_name("range coder, no branch on the bit", tests, NULL, NULL);
}
