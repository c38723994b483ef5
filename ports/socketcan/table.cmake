# The CAN mapping's text table (hk_can_table: a table that tools/dbc/hk_dbc2c.py --table wrote
# from a DBC, read at start-up and bound to a plant by name; pure C and stdio, no allocation).
# Included by ports/socketcan/CMakeLists.txt (host and ARM Linux, every scalar build) after
# sig.cmake, whose hk_can_map it links.
if(TARGET hk_can_table OR NOT TARGET hk_can_map)
  return()
endif()
add_library(hk_can_table STATIC ${CMAKE_CURRENT_LIST_DIR}/hk_can_table.c)
target_include_directories(hk_can_table PUBLIC ${CMAKE_CURRENT_LIST_DIR})
target_link_libraries(hk_can_table PUBLIC hk_can_map hk_can_sig hk_kernel hk_options)
