# The main job's runner (hk_lcm_run.h): executive + LCM port + event log on one real-time thread.
if(TARGET hk_lcm_port AND TARGET hk_lcm_log)
  add_library(hk_lcm_run STATIC ${CMAKE_CURRENT_LIST_DIR}/hk_lcm_run.c)
  target_include_directories(hk_lcm_run PUBLIC ${CMAKE_CURRENT_LIST_DIR})
  target_link_libraries(hk_lcm_run PUBLIC hk_lcm_port hk_lcm_log hk_posix hk_kernel hk_options m)
endif()
