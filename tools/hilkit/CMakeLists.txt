add_executable(hilkit main.c compose.c live.c)
target_link_libraries(hilkit PRIVATE hk_models hk_kernel hk_options)
# the live run (paced by the executive, with the LCM port and the log) where LCM is built
if(TARGET hk_lcm_run)
  target_compile_definitions(hilkit PRIVATE HK_HAVE_LCM_RUN)
  target_link_libraries(hilkit PRIVATE hk_lcm_run)
endif()
