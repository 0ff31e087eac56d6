/* startup.c - vector table, reset, SysTick cycle counter, and the few
 * C library functions the compiler may call (no libc is linked). */
#include <stddef.h>
#include <stdint.h>

#include "board_qemu.h"

extern uint32_t _etext, _sdata, _edata, _sbss, _ebss, _estack;
int main(void);
void reset_handler(void);
void systick_handler(void);
static void default_handler(void)
{
    for (;;)
        ;
}

__attribute__((section(".vectors"), used)) static void (*const vectors[16])(void) = {
    (void (*)(void))(&_estack), reset_handler, default_handler, default_handler,
    default_handler, default_handler, default_handler, 0, 0, 0, 0, default_handler,
    default_handler, 0, default_handler, systick_handler,
};

void semihost_exit(int code);

void reset_handler(void)
{
    uint32_t *src = &_etext, *dst = &_sdata;
    while (dst < &_edata)
        *dst++ = *src++;
    for (dst = &_sbss; dst < &_ebss;)
        *dst++ = 0;
    semihost_exit(main());
}

/* SysTick counts down from 2^24 at the core clock; each wrap adds 2^24 */
#define SYST_CSR (*(volatile uint32_t *)0xE000E010)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018)
#define SCB_ICSR (*(volatile uint32_t *)0xE000ED04)
#define ICSR_PENDSTSET (1u << 26) /* a SysTick interrupt is pending */
static volatile uint32_t wraps;

void systick_handler(void)
{
    wraps++;
}

void cycles_start(void)
{
    SYST_RVR = 0xFFFFFF;
    SYST_CVR = 0;
    SYST_CSR = 7; /* processor clock, interrupt, enable */
}

/* A wrap whose interrupt is still pending has reloaded the counter but
 * not yet been counted: the pending bit, read on both sides of the
 * counter, says which wraps the value read belongs to (if the two reads
 * disagree, or the handler ran meanwhile, read again). */
uint32_t cycles_now(void)
{
    for (;;) {
        uint32_t w = wraps, p1 = SCB_ICSR & ICSR_PENDSTSET, v = SYST_CVR;
        uint32_t p2 = SCB_ICSR & ICSR_PENDSTSET;
        if (w == wraps && p1 == p2)
            return ((w + (p1 ? 1u : 0u)) << 24) + (0xFFFFFF - v);
    }
}

void *memset(void *d, int c, size_t n)
{
    unsigned char *p = d;
    while (n--)
        *p++ = (unsigned char)c;
    return d;
}

void *memcpy(void *d, const void *s, size_t n)
{
    unsigned char *p = d;
    const unsigned char *q = s;
    while (n--)
        *p++ = *q++;
    return d;
}

int memcmp(const void *a, const void *b, size_t n)
{
    const unsigned char *p = a, *q = b;
    for (; n; n--, p++, q++)
        if (*p != *q)
            return *p - *q;
    return 0;
}
