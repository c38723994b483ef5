# The main job's runner (ports/lcm/hk_lcm_run.h) on real liblcm over UDP multicast in a network
# namespace of its own: the servo in lockstep beside a controller thread that also sends bad
# messages and parameter requests; counters, acknowledgements, the log read back with liblcm's
# reader, and no allocation on the real-time thread (not under the sanitizers, whose allocator
# is ASan's).
if(NOT TARGET hk_lcm_run)
  return()
endif()
if(HK_SANITIZE)
  hk_add_test(test_p_lcmrun SOURCES test_p_lcmrun.c BUILDS double float fixed LIBS hk_lcm_run NETNS)
else()
  hk_add_test(test_p_lcmrun SOURCES test_p_lcmrun.c ../support/hk_heapwatch.c
    BUILDS double float fixed LIBS hk_lcm_run NETNS)
  if(TARGET test_p_lcmrun)
    target_compile_definitions(test_p_lcmrun PRIVATE HK_HEAPWATCH)
  endif()
endif()
