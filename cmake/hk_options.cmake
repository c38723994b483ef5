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

# hk_add_test(NAME SOURCES src... BUILDS double float fixed [LIBS lib...])
# Registers a CMocka test with CTest only in the scalar builds it declares.
function(hk_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;BUILDS;LIBS" ${ARGN})
  if(NOT HK_SCALAR IN_LIST T_BUILDS)
    return()
  endif()
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE hk_models hk_kernel hk_options hk_testutil ${CMOCKA_LIBRARIES} ${T_LIBS} m)
  target_include_directories(${name} PRIVATE ${CMOCKA_INCLUDE_DIRS})
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "CMOCKA_MESSAGE_OUTPUT=stdout" TIMEOUT 600)
endfunction()
