# candump log recording and replay (ports/socketcan/hk_candump.h). test_p_candump: format and
# parse (exact candump -l lines, 20000-frame round trip, one malformed line per cause, 200000
# garbage lines), the streaming reader, the player, the recorder (drops exactly when the ring
# is full, SIGKILL leaves whole lines, write errors, a partial write cut back). Host builds and
# ARM Linux under the emulator; nothing is scalar-dependent, so the double build alone.
if(NOT TARGET hk_candump)
  return()
endif()
hk_add_test(test_p_candump SOURCES test_p_candump.c BUILDS double LIBS hk_candump)
if(TEST test_p_candump)
  set_tests_properties(test_p_candump PROPERTIES ENVIRONMENT
    "CMOCKA_MESSAGE_OUTPUT=stdout;HK_WORK=${CMAKE_CURRENT_BINARY_DIR}")
endif()
# no heap on the record path (tests/support/hk_heapwatch.c defines the allocator)
if(NOT HK_SANITIZE)
  hk_add_test(test_p_candump_noheap SOURCES test_p_candump_noheap.c ../support/hk_heapwatch.c
    BUILDS double LIBS hk_candump)
  if(TEST test_p_candump_noheap)
    set_tests_properties(test_p_candump_noheap PROPERTIES ENVIRONMENT
      "CMOCKA_MESSAGE_OUTPUT=stdout;HK_WORK=${CMAKE_CURRENT_BINARY_DIR}")
  endif()
endif()

# the independent readers: can-utils 2020.11 (log2long, log2asc; Debian package can-utils) and
# cantools 45.1.0 (`cantools decode`, its log reader) in the venv of tools/pyenv.sh. The test's
# command (with_tools.sh) installs what is missing, idempotently: can-utils with apt-get, the
# venv with tools/pyenv.sh (outside any namespace: it needs the network once). Registered when
# both are here already, and always under CI=true. Host double builds (native tools).
if(CMAKE_CROSSCOMPILING OR NOT HK_SCALAR STREQUAL "double")
  return()
endif()
set(HK_PYENV ${PROJECT_SOURCE_DIR}/build/pyenv CACHE PATH "Python venv with LCM's bindings and cantools (tools/pyenv.sh)")
find_program(HK_LOG2LONG log2long DOC "log2long (Debian: can-utils; tools/deps.sh)")
find_program(HK_LOG2ASC log2asc DOC "log2asc (Debian: can-utils; tools/deps.sh)")
if(NOT HK_LOG2LONG OR NOT HK_LOG2ASC)
  message(STATUS "p_candump oracle: no log2long/log2asc: tools/deps.sh must install can-utils "
    "(test_p_candump_oracle installs it under CI=true)")
endif()
if((HK_LOG2LONG AND HK_LOG2ASC AND EXISTS ${HK_PYENV}/bin/python) OR "$ENV{CI}" STREQUAL "true")
  add_executable(test_p_candump_oracle test_p_candump_oracle.c)
  target_link_libraries(test_p_candump_oracle PRIVATE hk_candump hk_testutil hk_options
    ${CMOCKA_LIBRARIES} m)
  target_include_directories(test_p_candump_oracle PRIVATE ${CMOCKA_INCLUDE_DIRS})
  add_test(NAME test_p_candump_oracle COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/with_tools.sh
    ${HK_PYENV} $<TARGET_FILE:test_p_candump_oracle>)
  set_tests_properties(test_p_candump_oracle PROPERTIES TIMEOUT 600 ENVIRONMENT
    "CMOCKA_MESSAGE_OUTPUT=stdout;HK_WORK=${CMAKE_CURRENT_BINARY_DIR};HK_CD_CANTOOLS=${CMAKE_CURRENT_SOURCE_DIR}/cd_cantools.py")
endif()
