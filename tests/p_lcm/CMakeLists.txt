# The LCM port's message types (ports/lcm): generated C round trips, fingerprints, refusals of
# short / wrong-fingerprint / bad-count messages, static encode buffers, no heap on the fixed
# types. Host builds only (hk_lcm_types does not exist when cross-compiling). No network.
if(NOT TARGET hk_lcm_types)
  return()
endif()
hk_add_test(test_p_lcm SOURCES test_p_lcm.c BUILDS double float fixed LIBS hk_lcm_types)
if(NOT HK_SANITIZE)
  hk_add_test(test_p_lcm_noheap SOURCES test_p_lcm_noheap.c ../support/hk_heapwatch.c
    BUILDS double float fixed LIBS hk_lcm_types)
endif()
