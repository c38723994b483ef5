# The bare-metal Cortex-M port: start-up, vector table, semihosting exit, the SysTick tick, and
# the linker script for QEMU's MPS2 boards. Every test executable links it on the cortex-*
# targets (hk_add_test in cmake/hk_options.cmake); the vector table is pulled in by name, the
# tick only when a program calls it (a weak SysTick_Handler stands in otherwise).
add_library(hk_baremetal STATIC hk_bm_startup.c hk_bm_semihost.c hk_bm_tick.c)
target_include_directories(hk_baremetal PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hk_baremetal PUBLIC hk_kernel hk_options)
set(HK_BM_LINKER_SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/hk_mps2.ld)
target_link_options(hk_baremetal INTERFACE -T${HK_BM_LINKER_SCRIPT} -Wl,-u,hk_bm_vectors)
# a program relinks when the script changes: hk_add_test sets LINK_DEPENDS from this
set_target_properties(hk_baremetal PROPERTIES HK_LINKER_SCRIPT ${HK_BM_LINKER_SCRIPT})

if(NOT COMMAND hk_add_test OR NOT DEFINED CMOCKA_LIBRARIES)
  return()
endif()

# the tick hook: a plant stepped from SysTick equals the same plant stepped directly, bit for bit
hk_add_test(test_bm_tick SOURCES test_bm_tick.c BUILDS double float fixed)

# the fixed-point step path calls no floating-point helper: Cortex-M0 has no FPU, so any float
# or double operation on the step path would be a soft-float call (__aeabi_dadd, ...)
if(HK_TARGET STREQUAL "cortex-m0" AND HK_SCALAR STREQUAL "fixed")
  add_executable(hk_bm_step_roots hk_bm_step_roots.c)
  target_link_libraries(hk_bm_step_roots PRIVATE hk_models hk_kernel hk_baremetal hk_options)
  set_target_properties(hk_bm_step_roots PROPERTIES LINK_DEPENDS ${HK_BM_LINKER_SCRIPT})
  add_test(NAME test_m0_fixed_step_no_softfloat COMMAND ${CMAKE_COMMAND} -DOBJDUMP=${CMAKE_OBJDUMP}
    "-DEMULATOR=${CMAKE_CROSSCOMPILING_EMULATOR}" -DELF=$<TARGET_FILE:hk_bm_step_roots>
    -P ${CMAKE_CURRENT_SOURCE_DIR}/no_softfloat_step.cmake)
  set_tests_properties(test_m0_fixed_step_no_softfloat PROPERTIES TIMEOUT 300)
endif()
