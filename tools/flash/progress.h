/*
 * progress.h - progress of a long transfer on stderr: a bar on a
 * terminal, a plain line every 25% otherwise (logs, CI), with the rate.
 */
#ifndef SGI_PROGRESS_H
#define SGI_PROGRESS_H

#include <stdint.h>

typedef struct {
    const char *what;
    double t0;
    uint64_t base; /* bytes done before this run (a resumed transfer) */
    int tty, last;
    int quiet;
} progress;

void progress_start(progress *p, const char *what, int quiet);
void progress_show(progress *p, uint64_t done, uint64_t total);
/* end the bar's line, so that a message can follow */
void progress_break(progress *p);
/* a monotonic clock, in seconds */
double progress_seconds(void);

#endif
