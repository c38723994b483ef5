# candump log recording and replay (ports/socketcan/hk_candump.h). test_p_candump: format and
# parse (exact candump -l lines, 20000-frame round trip, one malformed line per cause, 200000
# garbage lines), the streaming reader, the player, the recorder (drops exactly when the ring
# is full, SIGKILL leaves whole lines, write errors, a partial write cut back). Host builds and
# ARM Linux under the emulator; nothing is scalar-dependent, so the double build alone.
if(NOT TARGET hk_candump)
  return()
endif()
hk_add_test(test_p_candump SOURCES test_p_candump.c BUILDS double LIBS hk_candump)
set_tests_properties(test_p_candump PROPERTIES ENVIRONMENT
  "CMOCKA_MESSAGE_OUTPUT=stdout;HK_WORK=${CMAKE_CURRENT_BINARY_DIR}")
