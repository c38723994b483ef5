# candump log recording and replay (hk_candump.h): candump -l lines formatted and parsed, a
# lock-free SPSC ring from the real-time thread to a writer thread (write(2), whole lines), a
# streaming reader and a player for replay into a plant's inputs. Pure POSIX: needs no CAN
# socket, so it builds wherever this directory does (host and ARM Linux).
find_package(Threads REQUIRED)
add_library(hk_candump STATIC ${CMAKE_CURRENT_LIST_DIR}/hk_candump.c)
target_include_directories(hk_candump PUBLIC ${CMAKE_CURRENT_LIST_DIR})
target_link_libraries(hk_candump PUBLIC hk_kernel hk_options Threads::Threads)
