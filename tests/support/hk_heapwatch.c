/* hk_heapwatch.c - allocator hooks that count calls (see hk_heapwatch.h). */
#include "hk_heapwatch.h"

#include <stddef.h>
#include <stdlib.h>

#ifdef __NEWLIB__
/* newlib (bare metal): malloc, calloc, realloc and free are wrappers around the reentrant
 * _malloc_r family (stdlib.h), so defining them here replaces newlib's */
#define libc_malloc(n) _malloc_r(_REENT, (n))
#define libc_calloc(n, m) _calloc_r(_REENT, (n), (m))
#define libc_realloc(p, n) _realloc_r(_REENT, (p), (n))
#define libc_free(p) _free_r(_REENT, (p))
#else
extern void *__libc_malloc(size_t);
extern void *__libc_calloc(size_t, size_t);
extern void *__libc_realloc(void *, size_t);
extern void __libc_free(void *);
#define libc_malloc __libc_malloc
#define libc_calloc __libc_calloc
#define libc_realloc __libc_realloc
#define libc_free __libc_free
#endif

volatile int hk_heap_armed;
volatile unsigned long hk_heap_armed_calls, hk_heap_total_calls;
#ifndef __NEWLIB__
_Thread_local int hk_heap_thread_armed;
#define THREAD_ARMED hk_heap_thread_armed
#else
#define THREAD_ARMED 0
#endif

static void count(void) {
  /* not atomic: exact while one thread allocates at a time, a lower bound otherwise; the
   * verdict (zero armed calls) holds either way */
  hk_heap_total_calls++;
  if (hk_heap_armed || THREAD_ARMED) hk_heap_armed_calls++;
}

void *malloc(size_t n) {
  count();
  return libc_malloc(n);
}
void *calloc(size_t n, size_t m) {
  count();
  return libc_calloc(n, m);
}
void *realloc(void *p, size_t n) {
  count();
  return libc_realloc(p, n);
}
void free(void *p) {
  count();
  libc_free(p);
}
