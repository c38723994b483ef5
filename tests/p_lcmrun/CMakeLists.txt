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

# the live options of hilkit run: every bad option or value refused with exit code 2 and a
# message naming it; a provider liblcm cannot create refused with exit code 1 and the reason.
# A case: "name|exit code|regular expression|arguments separated by ^"
if(TARGET hilkit)
  set(hk_sh ${PROJECT_SOURCE_DIR}/tests/p_lcmrun/expect_exit.sh)
  set(hk_live_cases
      "pace|2|--pace bogus: expected realtime, afap or lockstep|--pace^bogus"
      "iorate|2|not a whole number of steps h|--io-rate^3000"
      "iorate_range|2|--io-rate 0: expected a number in|--io-rate^0"
      "safe_name|2|servo has no external input nope|--safe^nope=1"
      "safe_range|2|safe value 1e[+]06 of input u_a is outside its range|--safe^u_a=1e6"
      "prefix|2|only letters, digits and '_'|--prefix^bad-prefix"
      "url|1|lcm_create[(].bogus://x.[)] failed|--url^bogus://x^--start-timeout^0"
      "csv|2|a live run .* writes its log with --log|--lcm^--out^x.csv"
      "log|2|cannot open ./nonexistent-dir/x.lcmlog.: No such file|--url^memq://^--log^/nonexistent-dir/x.lcmlog")
  if(TARGET hk_can_glue)
    list(APPEND hk_live_cases
      "can_fault|2|--can-fault bogus@1: expected KIND@T|--can^vcan0^--can-fault^bogus@1"
      "can_fault_t|2|--can-fault busoff@x: expected KIND@T|--can^vcan0^--can-fault^busoff@x"
      "can_needs|2|--can-table, --can-record and --can-fault need --can IFACE|--can-record^x.log"
      "can_id|2|--can-base-id 0x20000000: expected an identifier|--can^vcan0^--can-base-id^0x20000000"
      "can_table|2|--can-table /nonexistent.table: |--can^vcan0^--can-table^/nonexistent.table")
    # a kernel without AF_CAN (this host: the CAN tests run in the QEMU guest), or one without
    # the interface: the refusal says which
    list(APPEND hk_live_cases
      "can_nokernel|2|hilkit run: CAN: .*vcan0: |--can^vcan0^--lcm^off")
  endif()
  foreach(case ${hk_live_cases})
    string(REPLACE "|" ";" f "${case}")
    list(GET f 0 nm)
    list(GET f 1 rc)
    list(GET f 2 re)
    list(SUBLIST f 3 -1 args)
    string(REPLACE "^" ";" args "${args}")
    add_test(NAME hilkit_live_${nm} COMMAND ${hk_sh} ${rc} "${re}"
      ${CMAKE_CROSSCOMPILING_EMULATOR} $<TARGET_FILE:hilkit> run servo
      --t 0.01 ${args})
  endforeach()
  # a live run alone (memq://, no controller): the inputs sit on their safe values, it ends
  add_test(NAME hilkit_live_alone COMMAND ${hk_sh} 0 "50 periods of 0.001 s"
    ${CMAKE_CROSSCOMPILING_EMULATOR} $<TARGET_FILE:hilkit>
    run servo --t 0.05 --url memq:// --pace afap --start-timeout 0)
endif()

# the logs of real hilkit processes read by LCM's own tools: lcm-logplayer into the plant's
# decoder, SIGKILL and SIGTERM, LCM's Python EventLog (host double builds, natively)
find_program(HK_LCM_LOGPLAYER lcm-logplayer DOC "lcm-logplayer (Debian: liblcm-bin)")
if(TARGET hilkit AND HK_LCM_LOGPLAYER AND NOT CMAKE_CROSSCOMPILING AND HK_SCALAR STREQUAL "double")
  set(HK_PYENV ${PROJECT_SOURCE_DIR}/build/pyenv CACHE PATH "Python venv with LCM's bindings (tools/pyenv.sh)")
  add_executable(test_p_lcmrun_logs test_p_lcmrun_logs.c)
  target_link_libraries(test_p_lcmrun_logs PRIVATE hk_lcm_types hk_testutil hk_options
    ${CMOCKA_LIBRARIES} m)
  target_include_directories(test_p_lcmrun_logs PRIVATE ${CMOCKA_INCLUDE_DIRS})
  add_dependencies(test_p_lcmrun_logs hilkit hk_lcm_py)
  set(env CMOCKA_MESSAGE_OUTPUT=stdout HK_HILKIT=$<TARGET_FILE:hilkit>
    HK_LOGPLAYER=${HK_LCM_LOGPLAYER} HK_PYTHONPATH=${HK_LCM_PYTHONPATH}
    HK_READ_LOG=${CMAKE_CURRENT_SOURCE_DIR}/read_log.py HK_WORK=${CMAKE_CURRENT_BINARY_DIR})
  set(netns ${PROJECT_SOURCE_DIR}/tests/support/hk_netns.sh)
  foreach(c replay sigkill sigterm)
    add_test(NAME test_p_lcmrun_logs_${c} COMMAND ${netns} $<TARGET_FILE:test_p_lcmrun_logs> ${c})
    set_tests_properties(test_p_lcmrun_logs_${c} PROPERTIES ENVIRONMENT "${env}" TIMEOUT 120)
  endforeach()
  if(EXISTS ${HK_PYENV}/bin/python OR "$ENV{CI}" STREQUAL "true")
    add_test(NAME test_p_lcmrun_logs_python COMMAND bash
      ${PROJECT_SOURCE_DIR}/tests/p_ctl/with_pyenv.sh ${HK_PYENV} $<TARGET_FILE:test_p_lcmrun_logs> python)
    set_tests_properties(test_p_lcmrun_logs_python PROPERTIES ENVIRONMENT "${env}" TIMEOUT 120)
  endif()
endif()
