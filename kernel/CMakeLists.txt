file(GLOB HK_KERNEL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
add_library(hk_kernel STATIC ${HK_KERNEL_SOURCES})
target_include_directories(hk_kernel PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hk_kernel PUBLIC hk_options)
# the fixed build links no libm: every function it needs is in hk_math.c
if(NOT HK_SCALAR STREQUAL "fixed")
  target_link_libraries(hk_kernel PUBLIC m)
endif()
