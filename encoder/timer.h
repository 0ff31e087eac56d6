/* timer.h - wall-clock seconds for the per-stage timing of the encoder and its tools (host only). */
#ifndef SGI_TIMER_H
#define SGI_TIMER_H

#include <time.h>

static inline double sgi_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + ts.tv_nsec * 1e-9;
}

#endif
