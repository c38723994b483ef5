# LCM round-trip benchmarks (printed, never asserted; tools/bench/run_rt_bench.sh runs them):
# hk_lcm_pingpong, the minimal liblcm ping-pong between two processes (the baseline);
# hk_lcm_rtt_probe, the servo in lockstep through the real runner and port with the executive's
# poll period and the threads' priorities and CPUs as knobs; hk_lcm_hops, the port's two
# in-process hops (eventfd kick to a thread asleep in poll, mailbox seen by the lockstep poll)
# timed alone with the real executive.
find_package(Threads REQUIRED)
add_executable(hk_lcm_pingpong hk_lcm_pingpong.c)
target_link_libraries(hk_lcm_pingpong PRIVATE hk_lcm_types hk_options m)
if(TARGET hk_lcm_run)
  add_executable(hk_lcm_rtt_probe hk_lcm_rtt_probe.c)
  target_link_libraries(hk_lcm_rtt_probe PRIVATE hk_lcm_run hk_models hk_kernel hk_options
    Threads::Threads m)
endif()
add_executable(hk_lcm_hops hk_lcm_hops.c)
target_link_libraries(hk_lcm_hops PRIVATE hk_posix hk_models hk_kernel hk_options Threads::Threads m)
