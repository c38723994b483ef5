add_executable(hilkit main.c compose.c)
target_link_libraries(hilkit PRIVATE hk_models hk_kernel hk_options)
