# The SocketCAN port (ports/socketcan): raw CAN sockets on a named interface (classic 11/29-bit
# and CAN FD frames, kernel receive filters, error frames by class, non-blocking transmit with
# drops counted per cause), periodic transmit schedule, receive timeouts and fault injection
# (hk_can_port.h). Host and ARM Linux builds (linux/can.h is in the cross toolchains); never on
# the bare-metal targets. The host kernel may have no AF_CAN: the tests then run in a QEMU guest
# (tests/support/hk_canvm.sh, tests/p_can).
if(HK_TARGET MATCHES "^cortex-")
  return()
endif()
include(CheckIncludeFile)
check_include_file(linux/can/raw.h HK_HAVE_LINUX_CAN_RAW_H)
if(NOT HK_HAVE_LINUX_CAN_RAW_H)
  message(STATUS "SocketCAN port skipped: no linux/can/raw.h for this target")
  return()
endif()

add_library(hk_can_port STATIC hk_can_port.c)
target_include_directories(hk_can_port PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hk_can_port PUBLIC hk_kernel hk_options)

# signal packing and DBC mapping (hk_can_sig, hk_can_map), candump recording and replay
# (hk_candump), each in its own file
include(${CMAKE_CURRENT_SOURCE_DIR}/sig.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/candump.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/table.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/glue.cmake OPTIONAL)
