# The LCM event-log writer (hk_lcm_log.h): a lock-free SPSC ring from the real-time thread to a
# writer thread that writes a standard LCM event log with write(2). Included by CMakeLists.txt
# after the host-only check; needs no liblcm itself (the tests read the logs with liblcm).
find_package(Threads REQUIRED)
add_library(hk_lcm_log STATIC ${CMAKE_CURRENT_SOURCE_DIR}/hk_lcm_log.c)
target_include_directories(hk_lcm_log PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hk_lcm_log PUBLIC hk_kernel hk_options Threads::Threads)
