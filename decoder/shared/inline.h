/*
 * inline.h - SGI_ALWAYS_INLINE: a small function the hot loops depend on
 * being inlined (GCC at -O2 weighs size and may not); a plain `static
 * inline` for other compilers.
 */
#ifndef SGI_INLINE_H
#define SGI_INLINE_H

#if defined(__GNUC__)
#define SGI_ALWAYS_INLINE static inline __attribute__((always_inline))
#else
#define SGI_ALWAYS_INLINE static inline
#endif

/* SGI_SPEED_INLINE: the same, except in a build for size (-Os), where the
 * compiler may keep one copy of a function the hot loop calls twice */
#if defined(__OPTIMIZE_SIZE__)
#define SGI_SPEED_INLINE static inline
#else
#define SGI_SPEED_INLINE SGI_ALWAYS_INLINE
#endif

/* SGI_UNLIKELY(c): c is rarely true, so the compiler lays out (and keeps
 * registers for) the other path first */
#if defined(__GNUC__)
#define SGI_UNLIKELY(c) __builtin_expect(!!(c), 0)
#else
#define SGI_UNLIKELY(c) (c)
#endif

#endif
