/* grid_twins.c - boundary twins made copies of their canonical samples. */
#include "grid_twins.h"

#include <string.h>

#include "sgi_grid.h"

void sgi_grid_copy_twins(void *data, int n, size_t size)
{
    unsigned char *d = data;
    for (int y = 0; y < n; y++)
        for (int x = 0; x < n; x++)
            if (sgi_grid_is_copy(n, x, y)) {
                int cx = x, cy = y;
                sgi_grid_canonical(n, &cx, &cy);
                memcpy(d + size * ((size_t)y * n + x), d + size * ((size_t)cy * n + cx), size);
            }
}
