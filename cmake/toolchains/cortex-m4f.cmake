# Cortex-M4F bare metal: single-precision FPU, hard-float ABI, the float scalar; tests under
# qemu-system-arm -M mps2-an386.
set(HK_BM_CPU_FLAGS "-mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard")
set(HK_BM_MACHINE mps2-an386)
set(HK_TARGET cortex-m4f)
set(HK_BM_SCALAR float)
include(${CMAKE_CURRENT_LIST_DIR}/arm-none-eabi.cmake)
