file(GLOB_RECURSE HK_MODEL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
add_library(hk_models STATIC ${HK_MODEL_SOURCES})
target_include_directories(hk_models PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hk_models PUBLIC hk_kernel hk_options)
