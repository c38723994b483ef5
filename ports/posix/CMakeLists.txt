# The POSIX real-time executive (hk_posix): absolute deadlines on CLOCK_MONOTONIC, SCHED_FIFO /
# mlockall / affinity when permitted, overrun policies, lockstep through an SPSC mailbox, TET.
# Host and ARM Linux builds only; the bare-metal targets have ports/baremetal instead.
if(HK_TARGET MATCHES "^cortex-")
  return()
endif()
find_package(Threads REQUIRED)
add_library(hk_posix STATIC hk_px_exec.c hk_px_mbox.c)
target_include_directories(hk_posix PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hk_posix PUBLIC hk_kernel hk_options Threads::Threads m)

# the wake-up latency benchmark (printed, never asserted): compare with cyclictest
if(HK_BUILD_TOOLS)
  add_executable(hk_px_bench bench/hk_px_bench.c)
  target_link_libraries(hk_px_bench PRIVATE hk_posix hk_models hk_kernel hk_options)
endif()
