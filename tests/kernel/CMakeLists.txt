# kernel tests (shared file: each engineer adds own lines)
hk_add_test(test_fixed SOURCES test_fixed.c BUILDS fixed)
hk_add_test(test_math SOURCES test_math.c BUILDS double float fixed)

# the fixed build's kernel and models link no libm (every function they use is in hk_math.c)
if(HK_SCALAR STREQUAL "fixed")
  add_test(NAME test_fixed_no_libm COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM}
    "-DLIBS=$<TARGET_FILE:hk_kernel>;$<TARGET_FILE:hk_models>" -P ${CMAKE_CURRENT_SOURCE_DIR}/no_libm.cmake)
endif()

# the canary fails on purpose: it passes only if the exit status gets through (emulators too)
hk_add_test(test_canary SOURCES test_canary.c BUILDS double float fixed)
if(TARGET test_canary)
  set_tests_properties(test_canary PROPERTIES WILL_FAIL TRUE)
endif()
