# The SocketCAN port (ports/socketcan/hk_can_port.h). The host kernel of our CI has no AF_CAN, so
# the tests on real vcan sockets carry the CTest label `can` and run inside a QEMU guest with
# vcan (tests/support/hk_canvm.sh): the host test `can_vm_suite` boots the guest once and runs
# `ctest -L '^can$'` there on this same build tree; the host presets exclude the label
# (CMakePresets.json). Run directly on a host without CAN, a `can` test says so and is skipped
# (exit 77); inside the guest that is a failure. The `can` tests share the guest's vcan
# interfaces, hence RESOURCE_LOCK hk_vcan (other CAN tests on the guest's bus: use it too).
# Linux builds only (hk_can_port exists there).
if(NOT TARGET hk_can_port)
  return()
endif()

# on the host: the schedule, the FD lengths, the no-AF_CAN refusal
hk_add_test(test_p_can_sched SOURCES test_p_can_sched.c BUILDS double float fixed LIBS hk_can_port)

# one guest boot for every `can` test of this build tree (none: returns at once)
add_test(NAME can_vm_suite COMMAND ${PROJECT_SOURCE_DIR}/tests/support/hk_canvm.sh
  --ctest ${CMAKE_BINARY_DIR})
set_tests_properties(can_vm_suite PROPERTIES LABELS vm SKIP_RETURN_CODE 77 TIMEOUT 1500
  ENVIRONMENT "HK_CANVM_CTEST=${CMAKE_CTEST_COMMAND};CMOCKA_MESSAGE_OUTPUT=stdout")

# in the guest, on vcan0..vcan3; the frame layer has no scalar code: double builds only. Not in
# cross builds: qemu-user (7.2, which runs them) translates no SOL_CAN_RAW socket option
# (CAN_RAW_FILTER, _ERR_FILTER, _FD_FRAMES, _RECV_OWN_MSGS all give ENOPROTOOPT), so under
# emulation they would test the emulator; the ARM builds compile the port and run the host test
if(CMAKE_CROSSCOMPILING)
  return()
endif()
foreach(t test_p_can_frames test_p_can_faults test_p_can_flood)
  hk_add_test(${t} SOURCES ${t}.c BUILDS double LIBS hk_can_port)
  if(TEST ${t})
    set_tests_properties(${t} PROPERTIES LABELS can RESOURCE_LOCK hk_vcan SKIP_RETURN_CODE 77
      TIMEOUT 300)
  endif()
endforeach()
