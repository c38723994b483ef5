# Cortex-M0 bare metal: ARMv6-M, no FPU, soft-float ABI, the fixed-point scalar (the
# cortex-m0-double preset sets double). Tests run under qemu-system-arm -M mps2-an385 (a
# Cortex-M3 with 4 MB of RAM: it runs ARMv6-M code, and QEMU's only Cortex-M0 board, the
# microbit, has 16 KB).
set(HK_BM_CPU_FLAGS "-mcpu=cortex-m0 -mthumb -mfloat-abi=soft")
set(HK_BM_MACHINE mps2-an385)
set(HK_TARGET cortex-m0)
set(HK_BM_SCALAR fixed)
include(${CMAKE_CURRENT_LIST_DIR}/arm-none-eabi.cmake)
