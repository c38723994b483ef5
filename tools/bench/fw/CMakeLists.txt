# Firmware for the target cost report (tools/bench/fw/target_report.sh): bare-metal Cortex-M
# programs linked with the port. Built on the cortex-* presets only, never run by CTest.
add_executable(hk_fw_bench hk_fw_bench.c)
target_link_libraries(hk_fw_bench PRIVATE hk_models hk_kernel hk_baremetal hk_options)

# the footprint programs use the kernel and models compiled with RK4 only (HK_METHODS = bit 3),
# as a target that runs one plant with one method would build them
file(GLOB HK_FW_KERNEL_SOURCES ${PROJECT_SOURCE_DIR}/kernel/*.c)
file(GLOB_RECURSE HK_FW_MODEL_SOURCES ${PROJECT_SOURCE_DIR}/models/*.c)
add_library(hk_fw_kernel STATIC ${HK_FW_KERNEL_SOURCES})
add_library(hk_fw_models STATIC ${HK_FW_MODEL_SOURCES})
foreach(l hk_fw_kernel hk_fw_models)
  target_include_directories(${l} PUBLIC ${PROJECT_SOURCE_DIR}/kernel ${PROJECT_SOURCE_DIR}/models)
  target_compile_definitions(${l} PUBLIC HK_METHODS=0x8u)
  target_link_libraries(${l} PUBLIC hk_options)
endforeach()
foreach(fw hk_fw_servo4 hk_fw_composed)
  add_executable(${fw} ${fw}.c ${PROJECT_SOURCE_DIR}/ports/baremetal/hk_bm_startup.c
    ${PROJECT_SOURCE_DIR}/ports/baremetal/hk_bm_semihost.c)
  target_include_directories(${fw} PRIVATE ${PROJECT_SOURCE_DIR}/ports/baremetal)
  target_link_libraries(${fw} PRIVATE hk_fw_models hk_fw_kernel hk_options)
  target_link_options(${fw} PRIVATE -T${PROJECT_SOURCE_DIR}/ports/baremetal/hk_mps2.ld -Wl,-u,hk_bm_vectors
    -Wl,-Map=$<TARGET_FILE:${fw}>.map)
endforeach()
