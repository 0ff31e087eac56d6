/*
 * fuzz_decoder - libFuzzer harness for the decoder.
 *
 * Each input is decoded twice into a guarded fixed buffer (room for 65x65;
 * larger streams decode their finest level that fits): once in one piece,
 * once in chunks whose sizes come from the input.  Both runs must agree,
 * and the guard zones must be untouched.  ASan and UBSan catch the rest.
 */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "sgi_decoder.h"

#define GRID 65
#define GUARD 64

static int32_t mem[2][GUARD + GRID * GRID * 3 + GUARD];

static sgi_status run(const uint8_t *data, size_t size, int32_t *m, int chunked)
{
    for (int i = 0; i < GUARD; i++)
        m[i] = m[GUARD + GRID * GRID * 3 + i] = 0x5A5A5A5A;
    sgi_decoder d;
    sgi_image img;
    sgi_status st = sgi_decoder_init(&d, m + GUARD, SGI_DECODER_BUFFER_SIZE(GRID), SGI_LEVEL_FIT);
    size_t off = 0, step = size ? 1 + data[0] % 61 : 1;
    while (st >= 0 && off < size) {
        size_t c = chunked ? step : size - off;
        if (c > size - off)
            c = size - off;
        st = sgi_decoder_feed(&d, data + off, c);
        off += c;
    }
    if (st >= 0)
        st = sgi_decoder_finish(&d, &img);
    for (int i = 0; i < GUARD; i++)
        if (m[i] != 0x5A5A5A5A || m[GUARD + GRID * GRID * 3 + i] != 0x5A5A5A5A)
            abort(); /* wrote outside its buffer */
    return st;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    sgi_status a = run(data, size, mem[0], 0);
    sgi_status b = run(data, size, mem[1], 1);
    if (a != b)
        abort(); /* chunking changed the outcome */
    if (a >= 0 && memcmp(mem[0], mem[1], sizeof mem[0]) != 0)
        abort(); /* chunking changed the image */
    return 0;
}
