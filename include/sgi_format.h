/*
 * sgi_format.h - constants of the .sgi bitstream (see docs/FORMAT.md).
 *
 * Everything a second implementer needs that is a number lives here: the
 * header layout, the limits a decoder enforces, the fixed-point scales and
 * the quantiser step table.  Shared by the encoder and the decoder.
 */
#ifndef SGI_FORMAT_H
#define SGI_FORMAT_H

#include <stdint.h>

/* ---- byte order -------------------------------------------------------- */
/* Every multi-byte field of the format (and of the device protocol) is
 * little-endian. */
static inline uint32_t sgi_get16(const uint8_t *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8;
}

static inline uint32_t sgi_get32(const uint8_t *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

static inline void sgi_put16(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)v;
    p[1] = (uint8_t)(v >> 8);
}

static inline void sgi_put32(uint8_t *p, uint32_t v)
{
    for (int i = 0; i < 4; i++)
        p[i] = (uint8_t)(v >> (8 * i));
}

/* ---- file header ------------------------------------------------------ */
#define SGI_MAGIC0 'S'
#define SGI_MAGIC1 'G'
#define SGI_MAGIC2 'I'
#define SGI_VERSION 3 /* format version of one closed genus-0 shape */
#define SGI_VERSION_PARTS 4 /* version of a part of a shape of several parts or
                             * with holes: a file is its parts' streams, one
                             * after another (docs/FORMAT.md, 6) */

#define SGI_WAVELET_CDF97_FLAT 1 /* 9/7 image wavelet on the flat octahedron */
#define SGI_WAVELET_BUTTERFLY 2  /* lifted Butterfly spherical wavelets (octahedron) */

/* byte offsets of the fixed part of the header (little-endian fields) */
#define SGI_HDR_MAGIC 0         /* 3 bytes "SGI" */
#define SGI_HDR_VERSION 3       /* u8 */
#define SGI_HDR_WAVELET 4       /* u8  SGI_WAVELET_* */
#define SGI_HDR_GRID_LOG2 5     /* u8  k: the image is (2^k+1)^2 */
#define SGI_HDR_LEVELS 6        /* u8  L: wavelet levels, 1 .. k-1 */
#define SGI_HDR_LAYERS 7        /* u8  Q: quality layers, 1 .. SGI_MAX_LAYERS */
#define SGI_HDR_NORMAL_WEIGHT 8 /* u16 normal weight, Q8 (768 = 3.0) */
#define SGI_HDR_QUANT_SHIFT 10  /* i8  base step = 2^q coordinate units */
#define SGI_HDR_RECON 11        /* u8  reconstruction point in an interval, Q4 */
#define SGI_HDR_OFFSET 12       /* 3 x IEEE-754 binary32: world offset */
#define SGI_HDR_SCALE 24        /* IEEE-754 binary32: world units per unit */
#define SGI_HDR_CRC 28          /* u32 CRC-32 of the file, this field zeroed */
#define SGI_HDR_FIXED_SIZE 32   /* then L+1 plane counts, the payload length, the check */
/* version 4 only: the part fields after the fixed part */
#define SGI_HDR_PART 32         /* u16 this part's index, 0 .. count - 1 */
#define SGI_HDR_PARTS 34        /* u16 parts in the file, 1 .. SGI_MAX_PARTS */
#define SGI_HDR_MASK_LOG2 36    /* u8  hole mask: (2^m+1)^2 samples, 0 = no mask */
#define SGI_HDR_RESERVED 37     /* u8  0 */
#define SGI_HDR_PARTS_FIXED_SIZE 38
/* plane counts: u8 per level; payload length: LEB128 (at most 4 bytes), the
 * bytes after the header.  Header check: u16, the low half of the CRC-32 of
 * the header before it (CRC field zeroed), so that a damaged header is
 * caught even in a prefix. */
#define SGI_HDR_CHECK_SIZE 2
#define SGI_LEB_MAX_BYTES 4
/* version 4: after the payload length, the mask's length (LEB128, at most
 * SGI_MAX_MASK_BYTES); the mask's bytes follow the header, the payload
 * follows them. */
#define SGI_HDR_MAX_SIZE                                                                         \
    (SGI_HDR_PARTS_FIXED_SIZE + SGI_MAX_LEVELS + 1 + 2 * SGI_LEB_MAX_BYTES + SGI_HDR_CHECK_SIZE)

/* The payload is Q layers.  Each starts with its table: one byte
 * (first level << 4 | last level), then the length of that layer's piece of
 * every level first .. last as LEB128; the pieces follow in level order.
 * The pieces of one level, layer after layer, are that level's packet: one
 * embedded range-coded stream. */
#define SGI_LAYER_MAX_TABLE (1 + (SGI_MAX_LEVELS + 1) * SGI_LEB_MAX_BYTES)

/* ---- limits ------------------------------------------------------------ */
#define SGI_MIN_GRID_LOG2 2   /* 5 x 5 */
#define SGI_MAX_GRID_LOG2 10  /* 1025 x 1025 */
#define SGI_MAX_LEVELS 9      /* at most k-1 levels, down to 3 x 3 */
#define SGI_MAX_PLANES 30     /* coefficient magnitudes stay below 2^30 */
#define SGI_MAX_PACKET_BYTES ((1u << 28) - 1) /* what 4 LEB128 bytes hold */
#define SGI_MAX_PAYLOAD_BYTES SGI_MAX_PACKET_BYTES
#define SGI_MAX_LAYERS 32
#define SGI_MIN_RECON 1  /* the reconstruction point lies inside the interval */
#define SGI_MAX_RECON 15
#define SGI_MIN_QUANT_SHIFT (-8)
#define SGI_MAX_QUANT_SHIFT 8
#define SGI_MAX_PARTS 4096
#define SGI_MIN_MASK_LOG2 2
#define SGI_MAX_MASK_BYTES 3072 /* the decoder keeps the mask in its state */
#define SGI_MIN_NORMAL_WEIGHT 64    /* 0.25 */
#define SGI_MAX_NORMAL_WEIGHT 4096  /* 16.0 */
/* The world floats, checked on their bits (the decoder has no floating
 * point): the scale positive and normal, below 2^95, each offset finite and
 * below 2^126 in magnitude, so that offset + v * scale stays finite for
 * every int32 sample v. */
#define SGI_SCALE_MAX_EXPONENT 221  /* biased binary32 exponent: scale < 2^95 */
#define SGI_OFFSET_MAX_EXPONENT 252 /* |offset| < 2^126 */

static inline int sgi_world_floats_valid(const uint32_t offset_bits[3], uint32_t scale_bits)
{
    unsigned e = (scale_bits >> 23) & 0xFFu;
    if ((scale_bits >> 31) != 0 || e < 1 || e > SGI_SCALE_MAX_EXPONENT)
        return 0;
    for (int k = 0; k < 3; k++)
        if (((offset_bits[k] >> 23) & 0xFFu) > SGI_OFFSET_MAX_EXPONENT)
            return 0;
    return 1;
}

/* ---- levels ------------------------------------------------------------- */
/* Samples per side of level l (0 = the coarsest) of a (2^k + 1)^2 image
 * coded with L wavelet levels. */
static inline uint32_t sgi_format_level_grid(unsigned k, unsigned L, unsigned l)
{
    return (1u << (k - L + l)) + 1u;
}

/* The depth of level l's bands in the step table: level 0's low band sits
 * at depth L, level l's detail bands at L - l + 1 (depth 1 the finest). */
static inline int sgi_format_band_depth(unsigned L, unsigned l)
{
    return l == 0 ? (int)L : (int)(L - l + 1);
}

/* ---- fixed-point scales ------------------------------------------------ */
/* Decoded samples are int32 "coordinate units": world = offset + v * scale.
 * The encoder maps the bounding box into |v| <= 2^SGI_COORD_BITS. */
#define SGI_COORD_BITS 20

/* Every value the reconstruction stores saturates to [SGI_SAMPLE_MIN,
 * SGI_SAMPLE_MAX] (2^28: 256 times the coordinates' range, so that no
 * stream an encoder makes reaches it): twice a sample, times 4, is still
 * a 32-bit integer, which lets the 9/7 lifting run in 32-bit arithmetic
 * (one SMMULR and one SSAT a step on a Cortex-M4). */
#define SGI_SAMPLE_MAX ((int32_t)((1 << 28) - 1))
#define SGI_SAMPLE_MIN ((int32_t)-(1 << 28))

/* A decoded sample in a hole of the surface (version 4 streams with a
 * mask): all three coordinates hold SGI_HOLE, a value no sample takes
 * otherwise; the triangles that touch it are not part of the surface. */
#define SGI_HOLE INT32_MIN

/* v saturated to the sample range */
static inline int32_t sgi_sample_sat(int64_t v)
{
    return v > SGI_SAMPLE_MAX ? SGI_SAMPLE_MAX : v < SGI_SAMPLE_MIN ? SGI_SAMPLE_MIN : (int32_t)v;
}

/* Quantiser: a coefficient of subband b is coded as an integer q with
 * value = q * step, step = 2^quant_shift * sgi_step_q16(depth, band) / 2^16
 * (divided by the normal weight for the normal component).  The tables (one
 * per wavelet) hold the reciprocal synthesis L2 norm of each subband's basis
 * function (computed by tools/gen_step_table.c), so that one bit plane costs
 * the same squared error in every subband. depth 1 is the finest detail
 * level.  For the Butterfly, HL, LH and HH are the odd samples on row,
 * column and diagonal edges. */
enum { SGI_BAND_LL = 0, SGI_BAND_HL = 1, SGI_BAND_LH = 2, SGI_BAND_HH = 3 };

static inline uint32_t sgi_step_q16(unsigned wavelet, int depth, int band)
{
    /* [depth-1][band]; HL and LH share a norm (separable filters) */
    static const uint32_t cdf97[SGI_MAX_LEVELS + 1][4] = {
#include "sgi_step_table.inc"
    };
    /* the Butterfly's bands (row, column and diagonal edges) differ a little */
    static const uint32_t butterfly[SGI_MAX_LEVELS + 1][4] = {
#include "sgi_step_table_bfly.inc"
    };
    return wavelet == SGI_WAVELET_BUTTERFLY ? butterfly[depth - 1][band] : cdf97[depth - 1][band];
}

/* Step of the normal component: the normal is weighted over the tangential
 * components, so its step is finer by the weight (Q8). */
static inline uint32_t sgi_step_normal_q16(uint32_t step_q16, unsigned weight_q8)
{
    return (step_q16 * 256u + weight_q8 / 2u) / weight_q8; /* < 2^32: steps < 2^16 */
}

#endif
