# The CAN side of a live run (ports/socketcan/hk_can_glue.h): the servo run by the runner
# (hk_lcm_run, LCM off or memq://) with the glue as its second port, in the test's process, and
# the controller tools/controllers/hk_pid_servo_can in a process of its own (test_p_canrun.c).
# On real vcan sockets (label can: inside the QEMU guest, one boot for every `can` test of the
# build tree through can_vm_suite, tests/p_can): loop (the closed loop, its record, cantools),
# faults (the fault plan), canplayer (can-utils playing a log onto vcan1), bad (wrong lengths,
# unknown ids, error frames), lcm (LCM and CAN at once, one source per input). On the host (no
# socket): play (a candump log into the inputs by simulated time, the record replayed) and
# refuse. Host double builds (sanitize included): the processes run natively; the guest has
# the host root read-only, so the venv (HK_PYENV, tools/pyenv.sh) and can-utils come from there.
if(NOT TARGET hk_can_glue OR NOT TARGET hk_lcm_run OR NOT TARGET hk_pid_servo_can OR NOT TARGET hilkit
   OR CMAKE_CROSSCOMPILING OR NOT HK_SCALAR STREQUAL "double")
  return()
endif()
set(HK_PYENV ${PROJECT_SOURCE_DIR}/build/pyenv CACHE PATH "Python venv with LCM's bindings and cantools (tools/pyenv.sh)")

add_executable(test_p_canrun test_p_canrun.c)
target_link_libraries(test_p_canrun PRIVATE hk_can_glue hk_lcm_run hk_models hk_kernel hk_testutil hk_options
  ${CMOCKA_LIBRARIES} m)
target_include_directories(test_p_canrun PRIVATE ${CMOCKA_INCLUDE_DIRS} ${PROJECT_SOURCE_DIR}/tests/p_can)
add_dependencies(test_p_canrun hk_pid_servo_can hilkit)

set(env CMOCKA_MESSAGE_OUTPUT=stdout HK_WORK=${CMAKE_CURRENT_BINARY_DIR} HK_CTL_CAN=$<TARGET_FILE:hk_pid_servo_can>
  HK_HILKIT=$<TARGET_FILE:hilkit> HK_SPEED=0.25)
# the cantools check of the loop's record: the venv must exist before the guest boots (it
# cannot reach PyPI); tools/test-all.sh makes it first
if(EXISTS ${HK_PYENV}/bin/python OR "$ENV{CI}" STREQUAL "true")
  list(APPEND env HK_PYTHON=${HK_PYENV}/bin/python HK_CD_CANTOOLS=${PROJECT_SOURCE_DIR}/tests/p_candump/cd_cantools.py)
else()
  message(STATUS "p_canrun: no venv at ${HK_PYENV} (bash tools/pyenv.sh): the loop's cantools check is skipped")
endif()

foreach(c play refuse)
  add_test(NAME test_p_canrun_${c} COMMAND test_p_canrun ${c})
  set_tests_properties(test_p_canrun_${c} PROPERTIES ENVIRONMENT "${env}" TIMEOUT 120)
endforeach()
foreach(c loop faults canplayer bad lcm)
  add_test(NAME test_p_canrun_${c} COMMAND test_p_canrun ${c})
  set_tests_properties(test_p_canrun_${c} PROPERTIES ENVIRONMENT "${env}" LABELS can RESOURCE_LOCK hk_vcan
    SKIP_RETURN_CODE 77 TIMEOUT 300)
endforeach()

# no allocation on the real-time thread (the glue's rx and tx, the runner, the recorder, the
# player, the socket, the fault plan): the allocator hooked (tests/support/hk_heapwatch.c), not
# under the sanitizers, whose allocator is ASan's
if(NOT HK_SANITIZE)
  add_executable(test_p_canrun_nh test_p_canrun.c ../support/hk_heapwatch.c)
  target_link_libraries(test_p_canrun_nh PRIVATE hk_can_glue hk_lcm_run hk_models hk_kernel hk_testutil hk_options
    ${CMOCKA_LIBRARIES} m)
  target_include_directories(test_p_canrun_nh PRIVATE ${CMOCKA_INCLUDE_DIRS} ${PROJECT_SOURCE_DIR}/tests/p_can)
  target_compile_definitions(test_p_canrun_nh PRIVATE HK_HEAPWATCH)
  add_dependencies(test_p_canrun_nh hk_pid_servo_can hilkit)
  add_test(NAME test_p_canrun_noheap_play COMMAND test_p_canrun_nh play)
  set_tests_properties(test_p_canrun_noheap_play PROPERTIES ENVIRONMENT "${env}" TIMEOUT 120)
  add_test(NAME test_p_canrun_noheap_faults COMMAND test_p_canrun_nh faults)
  set_tests_properties(test_p_canrun_noheap_faults PROPERTIES ENVIRONMENT "${env}" LABELS can
    RESOURCE_LOCK hk_vcan SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()

# the main program itself on vcan0: hilkit run servo --can vcan0 --lcm off with the CAN controller
add_test(NAME test_p_canrun_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_loop.sh)
set_tests_properties(test_p_canrun_cli PROPERTIES ENVIRONMENT "${env}" LABELS can RESOURCE_LOCK hk_vcan
  TIMEOUT 300)
