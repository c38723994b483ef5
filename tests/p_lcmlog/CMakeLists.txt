# The LCM event-log writer (ports/lcm/hk_lcm_log.h), every log read back by liblcm's own reader
# or replayed by lcm-logplayer: round trip, drops counted exactly, a SIGKILLed writer, a torn
# tail, close during puts, refusals; lcm-logplayer onto a bus in a network namespace of its
# own (tests/support/hk_netns.sh); no heap in put. Host builds only; the writer has no scalar
# code, so the double build alone.
if(NOT TARGET hk_lcm_log)
  return()
endif()
hk_add_test(test_p_lcmlog SOURCES test_p_lcmlog.c BUILDS double LIBS hk_lcm_log hk_lcm_types)
