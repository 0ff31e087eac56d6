/*
 * progress.h - progress of a long task on stderr: a bar on a terminal, a
 * plain line every 25% otherwise (logs, CI); for bytes, with the rate.
 * The one progress printer of the tools (a transfer in sgi-flash, the
 * parametrization in sgi-encode).
 */
#ifndef SGI_PROGRESS_H
#define SGI_PROGRESS_H

#include <stdint.h>

typedef struct {
    const char *what;
    const char *unit; /* "bytes" (then with the rate), "vertices", ... */
    double t0;
    uint64_t base;    /* done before this run (a resumed transfer) */
    int tty, last;
    int quiet;
} progress;

void progress_start(progress *p, const char *what, const char *unit, int quiet);
void progress_show(progress *p, uint64_t done, uint64_t total);
/* end the bar's line, so that a message can follow */
void progress_break(progress *p);

#endif
