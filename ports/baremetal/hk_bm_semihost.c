/* hk_bm_semihost.c - the two semihosting calls the port makes itself (ARM semihosting v2:
 * bkpt 0xAB with the operation in r0 and its argument in r1). newlib's rdimon makes the others. */
#include <stdint.h>

#include "hk_baremetal.h"

#define SYS_WRITE0 0x04u
#define SYS_EXIT 0x18u
#define SYS_EXIT_EXTENDED 0x20u
#define ADP_STOPPED_APPLICATION_EXIT 0x20026u

static uint32_t semihost(uint32_t op, const void *arg) {
  register uint32_t r0 __asm__("r0") = op;
  register const void *r1 __asm__("r1") = arg;
  __asm__ volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

void hk_bm_exit(int status) {
  /* the extended call carries the status; a debugger without it sees a plain exit */
  const uint32_t block[2] = {ADP_STOPPED_APPLICATION_EXIT, (uint32_t)status};
  semihost(SYS_EXIT_EXTENDED, block);
  semihost(SYS_EXIT, (const void *)(uintptr_t)(status == 0 ? ADP_STOPPED_APPLICATION_EXIT : 0x20023u));
  for (;;) __asm__ volatile("bkpt 0"); /* no debugger answered */
}

void hk_bm_puts(const char *s) { semihost(SYS_WRITE0, s); }
