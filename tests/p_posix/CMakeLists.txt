# The POSIX executive (ports/posix): bit-exact as-fast-as-possible runs, lockstep through the
# SPSC mailbox with a dropped command, overrun policies on a synthetic clock and on the real
# one (counts, never speed), the mailbox under two threads, TET quantiles, no heap after start.
if(NOT TARGET hk_posix)
  return()
endif()
hk_add_test(test_p_posix SOURCES test_p_posix.c BUILDS double float fixed LIBS hk_posix)
if(NOT HK_SANITIZE)
  hk_add_test(test_p_posix_noheap SOURCES test_p_posix_noheap.c ../support/hk_heapwatch.c
    BUILDS double float fixed LIBS hk_posix)
endif()
