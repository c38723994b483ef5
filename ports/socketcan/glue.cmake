# The CAN side of a live run (hk_can_glue.h): a plant's CAN mapping on a SocketCAN interface or a
# played candump log, recorded, with a fault plan, as the hk_px_port that the runner
# (ports/lcm/hk_lcm_run.h) drives beside its LCM port. Where the frame layer, the mapping and the
# candump module all build (host and ARM Linux).
if(NOT TARGET hk_can_port OR NOT TARGET hk_can_map OR NOT TARGET hk_candump OR NOT TARGET hk_posix)
  return()
endif()
add_library(hk_can_glue STATIC ${CMAKE_CURRENT_LIST_DIR}/hk_can_glue.c)
target_include_directories(hk_can_glue PUBLIC ${CMAKE_CURRENT_LIST_DIR})
target_link_libraries(hk_can_glue PUBLIC hk_can_port hk_can_map hk_candump hk_posix hk_kernel hk_options m)
