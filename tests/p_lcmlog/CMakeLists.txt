# The LCM event-log writer (ports/lcm/hk_lcm_log.h), every log read back by liblcm's own reader
# or replayed by lcm-logplayer: round trip, drops counted exactly, a SIGKILLed writer, a torn
# tail, close during puts, write errors and a partial write cut back, refusals; lcm-logplayer
# onto a bus in a network namespace of its own (tests/support/hk_netns.sh); no heap in put or
# in the writer. Host builds only; the writer has no scalar code, so the double build alone.
if(NOT TARGET hk_lcm_log)
  return()
endif()
hk_add_test(test_p_lcmlog SOURCES test_p_lcmlog.c BUILDS double LIBS hk_lcm_log hk_lcm_types)
if(NOT HK_SANITIZE)
  hk_add_test(test_p_lcmlog_noheap SOURCES test_p_lcmlog_noheap.c ../support/hk_heapwatch.c
    BUILDS double LIBS hk_lcm_log hk_lcm_types)
endif()

# lcm-logplayer (liblcm-bin, the package of lcm-gen) onto a udpm bus: multicast needs a network
# namespace of its own (hk_netns.sh), so registered here rather than by hk_add_test
if(HK_SCALAR STREQUAL "double")
  find_program(HK_LCM_LOGPLAYER lcm-logplayer REQUIRED DOC "lcm-logplayer (Debian: liblcm-bin)")
  add_executable(test_p_lcmlog_play test_p_lcmlog_play.c)
  target_link_libraries(test_p_lcmlog_play PRIVATE hk_kernel hk_options hk_testutil
    ${CMOCKA_LIBRARIES} hk_lcm_log hk_lcm_types m)
  target_include_directories(test_p_lcmlog_play PRIVATE ${CMOCKA_INCLUDE_DIRS})
  target_compile_definitions(test_p_lcmlog_play PRIVATE HK_LCM_LOGPLAYER="${HK_LCM_LOGPLAYER}")
  add_test(NAME test_p_lcmlog_play
    COMMAND ${PROJECT_SOURCE_DIR}/tests/support/hk_netns.sh ${CMAKE_CROSSCOMPILING_EMULATOR}
      $<TARGET_FILE:test_p_lcmlog_play>)
  set_tests_properties(test_p_lcmlog_play PROPERTIES ENVIRONMENT "CMOCKA_MESSAGE_OUTPUT=stdout"
    TIMEOUT 600)
endif()
