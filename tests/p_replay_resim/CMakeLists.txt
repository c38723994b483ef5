# hilkit replay resim and diff (tools/hilkit/replay_resim.c) on real recorded servo runs: the
# fixture `record` makes two lockstep runs of `hilkit run servo --lcm on` with the C controller
# (tools/controllers/hk_pid_servo) in a network namespace of its own (tests/support/hk_netns.sh)
# on a udpm port of its own, one with a parameter change sent during the run, one with load.J
# changed; the other cases check resim and diff against the logs as liblcm's reader reads them.
# Host double builds (sanitize included) only: the processes run natively.
if(NOT TARGET hk_pid_servo OR NOT TARGET hk_lcm_run OR NOT TARGET hilkit OR CMAKE_CROSSCOMPILING
   OR NOT HK_SCALAR STREQUAL "double")
  return()
endif()

add_executable(test_p_replay_resim test_p_replay_resim.c)
target_link_libraries(test_p_replay_resim PRIVATE hk_lcm_types hk_testutil hk_options ${CMOCKA_LIBRARIES} m)
target_include_directories(test_p_replay_resim PRIVATE ${CMOCKA_INCLUDE_DIRS})
add_dependencies(test_p_replay_resim hilkit hk_pid_servo)

set(env CMOCKA_MESSAGE_OUTPUT=stdout HK_HILKIT=$<TARGET_FILE:hilkit> HK_CTL_C=$<TARGET_FILE:hk_pid_servo>
  HK_WORK=${CMAKE_CURRENT_BINARY_DIR})
add_test(NAME p_replay_resim_record COMMAND ${PROJECT_SOURCE_DIR}/tests/support/hk_netns.sh
  $<TARGET_FILE:test_p_replay_resim> record 7731)
set_tests_properties(p_replay_resim_record PROPERTIES ENVIRONMENT "${env}" TIMEOUT 120
  FIXTURES_SETUP p_replay_resim_logs)
foreach(c exact set diff bad)
  add_test(NAME p_replay_resim_${c} COMMAND $<TARGET_FILE:test_p_replay_resim> ${c})
  set_tests_properties(p_replay_resim_${c} PROPERTIES ENVIRONMENT "${env}" TIMEOUT 120
    FIXTURES_REQUIRED p_replay_resim_logs)
endforeach()
