if(CMAKE_CROSSCOMPILING)
  include(${PROJECT_SOURCE_DIR}/cmake/hk_cmocka_src.cmake)
else()
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(CMOCKA REQUIRED cmocka)
endif()

add_library(hk_testutil STATIC support/hk_test.c support/hk_mtest.c support/hk_classcheck.c)
target_include_directories(hk_testutil PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support ${CMOCKA_INCLUDE_DIRS})
target_link_libraries(hk_testutil PUBLIC hk_kernel hk_models hk_options)

# bare-metal targets: the port every test executable links (hk_add_test), and its own tests
if(HK_TARGET MATCHES "^cortex-")
  add_subdirectory(${PROJECT_SOURCE_DIR}/ports/baremetal ${CMAKE_BINARY_DIR}/ports/baremetal)
endif()

file(GLOB HK_TEST_DIRS CONFIGURE_DEPENDS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(d ${HK_TEST_DIRS})
  if(IS_DIRECTORY ${d} AND EXISTS ${d}/CMakeLists.txt)
    add_subdirectory(${d})
  endif()
endforeach()
