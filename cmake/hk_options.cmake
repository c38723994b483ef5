# Compile options shared by every hilkit target: the scalar build, warnings as errors, no FMA
# contraction (same bits on every host and target), sanitizers on request.
if(HK_SCALAR STREQUAL "double")
  set(HK_SCALAR_DEF HK_SCALAR=HK_SCALAR_DOUBLE)
elseif(HK_SCALAR STREQUAL "float")
  set(HK_SCALAR_DEF HK_SCALAR=HK_SCALAR_FLOAT)
elseif(HK_SCALAR STREQUAL "fixed")
  set(HK_SCALAR_DEF HK_SCALAR=HK_SCALAR_FIXED)
else()
  message(FATAL_ERROR "HK_SCALAR must be double, float or fixed (got '${HK_SCALAR}')")
endif()

set(HK_WARNINGS -Wall -Wextra -Wpedantic -Wconversion -Wshadow -Wdouble-promotion -Werror)

add_library(hk_options INTERFACE)
target_compile_definitions(hk_options INTERFACE ${HK_SCALAR_DEF} HK_FIX_FRAC=${HK_FIX_FRAC})
target_compile_options(hk_options INTERFACE ${HK_WARNINGS} -ffp-contract=off
  $<$<COMPILE_LANGUAGE:C>:-Wvla -Wstrict-prototypes>)
if(CMAKE_CROSSCOMPILING)
  # tests run under an emulator: sweeps sample less (HK_N in tests/support/hk_test.h)
  target_compile_definitions(hk_options INTERFACE HK_TEST_EMULATED)
endif()
if(HK_SANITIZE)
  target_compile_options(hk_options INTERFACE -fsanitize=address,undefined -fno-sanitize-recover=all
    -fno-omit-frame-pointer)
  target_link_options(hk_options INTERFACE -fsanitize=address,undefined)
endif()

# hk_add_test(NAME SOURCES src... BUILDS double float fixed [LIBS lib...] [NETNS])
# Registers a CMocka test with CTest only in the scalar builds it declares; NETNS runs it in a
# network namespace of its own (tests that use LCM over UDP multicast).
function(hk_add_test name)
  cmake_parse_arguments(T "NETNS" "" "SOURCES;BUILDS;LIBS" ${ARGN})
  if(NOT HK_SCALAR IN_LIST T_BUILDS)
    return()
  endif()
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE hk_models hk_kernel hk_options hk_testutil ${CMOCKA_LIBRARIES} ${T_LIBS} m)
  target_include_directories(${name} PRIVATE ${CMOCKA_INCLUDE_DIRS})
  if(TARGET hk_baremetal)
    # bare-metal targets: start-up, linker script, semihosting exit status (ports/baremetal)
    target_link_libraries(${name} PRIVATE hk_baremetal)
    get_target_property(ld hk_baremetal HK_LINKER_SCRIPT)
    set_target_properties(${name} PROPERTIES LINK_DEPENDS ${ld})
  endif()
  if(T_NETNS)
    # a network namespace of its own with multicast on loopback (tests/support/hk_netns.sh);
    # the emulator of a cross build goes between the wrapper and the test
    add_test(NAME ${name} COMMAND ${PROJECT_SOURCE_DIR}/tests/support/hk_netns.sh
      ${CMAKE_CROSSCOMPILING_EMULATOR} $<TARGET_FILE:${name}>)
  else()
    add_test(NAME ${name} COMMAND ${name})
  endif()
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "CMOCKA_MESSAGE_OUTPUT=stdout" TIMEOUT 600)
endfunction()

# hk_add_eigen_test(NAME SOURCES src.cpp... [LIBS lib...])
# A C++17 CMocka test linking Eigen 3: host double builds only (linearisation checks).
function(hk_add_eigen_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  if(NOT HK_HAVE_EIGEN)
    return()
  endif()
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE hk_models hk_kernel hk_options hk_testutil Eigen3::Eigen
    ${CMOCKA_LIBRARIES} ${T_LIBS} m)
  target_include_directories(${name} PRIVATE ${CMOCKA_INCLUDE_DIRS})
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "CMOCKA_MESSAGE_OUTPUT=stdout" TIMEOUT 600)
endfunction()
