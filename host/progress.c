/* progress.c - see progress.h. */
#include "progress.h"

#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "timer.h"

void progress_start(progress *p, const char *what, const char *unit, int quiet)
{
    p->what = what;
    p->unit = unit;
    p->t0 = sgi_seconds();
    p->tty = isatty(2);
    p->last = -1;
    p->quiet = quiet;
    p->base = (uint64_t)-1;
}

/* a bar on a terminal, a line every 25% otherwise */
void progress_show(progress *p, uint64_t done, uint64_t total)
{
    if (p->quiet || total == 0)
        return;
    if (p->base == (uint64_t)-1)
        p->base = done;
    int pct = (int)(done * 100 / total);
    char rate[48] = "";
    if (!strcmp(p->unit, "bytes"))
        snprintf(rate, sizeof rate, ", %.1f KiB/s",
                 (done - p->base) / 1024.0 / (sgi_seconds() - p->t0 + 1e-9));
    if (p->tty) {
        if (pct == p->last && done != total)
            return;
        char bar[31];
        int fill = pct * 30 / 100;
        for (int i = 0; i < 30; i++)
            bar[i] = i < fill ? '#' : '.';
        bar[30] = 0;
        fprintf(stderr, "\r%s [%s] %3d%% %llu/%llu %s%s", p->what, bar, pct, (unsigned long long)done,
                (unsigned long long)total, p->unit, rate + (rate[0] ? 1 : 0));
        if (done == total)
            fputc('\n', stderr);
    } else if (p->last < 0 || pct / 25 != p->last / 25 || (done == total && p->last != 100)) {
        fprintf(stderr, "%s: %d%% (%llu of %llu %s%s)\n", p->what, pct, (unsigned long long)done,
                (unsigned long long)total, p->unit, rate);
    }
    p->last = pct;
}

void progress_break(progress *p)
{
    if (!p->quiet && p->tty && p->last >= 0)
        fputc('\n', stderr);
}
