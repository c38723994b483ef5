# CMocka 1.1.5 built from Debian's source package, for cross targets (tools/fetch-cmocka.sh
# fetches it once). Sets CMOCKA_LIBRARIES and CMOCKA_INCLUDE_DIRS like pkg-config does.
set(HK_CMOCKA_SRC "${PROJECT_SOURCE_DIR}/build/_deps/cmocka-1.1.5" CACHE PATH "CMocka 1.1.5 source tree")
if(NOT EXISTS "${HK_CMOCKA_SRC}/src/cmocka.c")
  get_filename_component(dir "${HK_CMOCKA_SRC}" DIRECTORY)
  execute_process(COMMAND bash "${PROJECT_SOURCE_DIR}/tools/fetch-cmocka.sh" "${dir}" RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0 OR NOT EXISTS "${HK_CMOCKA_SRC}/src/cmocka.c")
    message(FATAL_ERROR "CMocka source not available at ${HK_CMOCKA_SRC} (tools/fetch-cmocka.sh failed)")
  endif()
endif()
add_library(hk_cmocka STATIC "${HK_CMOCKA_SRC}/src/cmocka.c")
target_include_directories(hk_cmocka PUBLIC "${HK_CMOCKA_SRC}/include")
# what CMocka's own configure finds: newlib has signal.h but no POSIX clocks or sigsetjmp
target_compile_definitions(hk_cmocka PRIVATE HAVE_INTTYPES_H HAVE_STRINGS_H HAVE_SIGNAL_H)
if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
  target_compile_definitions(hk_cmocka PRIVATE HAVE_STRSIGNAL HAVE_STRUCT_TIMESPEC HAVE_CLOCK_GETTIME
    HAVE_CLOCK_REALTIME HAVE_SIGLONGJMP HAVE_GCC_THREAD_LOCAL_STORAGE _GNU_SOURCE)
endif()
target_compile_options(hk_cmocka PRIVATE -w)
set(CMOCKA_LIBRARIES hk_cmocka)
set(CMOCKA_INCLUDE_DIRS "${HK_CMOCKA_SRC}/include")
