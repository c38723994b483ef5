/* hk_heapwatch.h - the no-heap tests' allocator hooks.
 *
 * hk_heapwatch.c defines malloc, calloc, realloc and free for the executable it is compiled
 * into (list it in the test's SOURCES; never in a library), so calls from shared libraries are
 * caught too, which a linker --wrap misses. They forward to glibc's __libc_* entry points, or
 * to newlib's _malloc_r family on bare metal, and count every call; the calls made while
 * hk_heap_armed is set are counted apart. Not for the sanitizer builds, whose allocator is
 * ASan's. */
#ifndef HK_HEAPWATCH_H
#define HK_HEAPWATCH_H

/** Set around the code that must not allocate (and nothing else: CMocka and printing may). */
extern volatile int hk_heap_armed;
#ifndef __NEWLIB__
/** Set on one thread around code that must not allocate while other threads may (e.g. the
 *  real-time thread beside liblcm's I/O thread); counted in hk_heap_armed_calls too. */
extern _Thread_local int hk_heap_thread_armed;
#endif
/** Allocator calls while armed. */
extern volatile unsigned long hk_heap_armed_calls;
/** Allocator calls in all. */
extern volatile unsigned long hk_heap_total_calls;

#endif
