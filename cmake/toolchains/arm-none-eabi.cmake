# Shared part of the bare-metal Cortex-M toolchain files (Debian gcc-arm-none-eabi, newlib
# with rdimon semihosting). The including file sets HK_BM_CPU_FLAGS, HK_BM_MACHINE (the QEMU
# MPS2 board), HK_TARGET and the default HK_SCALAR first. Tests run under qemu-system-arm
# through ports/baremetal/qemu-run.sh; the port (start-up, linker script, tick) is
# ports/baremetal/.
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++) # for tests that enable C++
# no linking without the port's start-up and linker script: configure checks compile only
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

set(CMAKE_C_FLAGS_INIT "${HK_BM_CPU_FLAGS} -ffunction-sections -fdata-sections")
set(CMAKE_CXX_FLAGS_INIT "${HK_BM_CPU_FLAGS} -ffunction-sections -fdata-sections")
set(CMAKE_EXE_LINKER_FLAGS_INIT "--specs=rdimon.specs -Wl,--gc-sections")

get_filename_component(HK_BM_PORT_DIR ${CMAKE_CURRENT_LIST_DIR}/../../ports/baremetal ABSOLUTE)
set(CMAKE_CROSSCOMPILING_EMULATOR ${HK_BM_PORT_DIR}/qemu-run.sh;${HK_BM_MACHINE})
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)

set(HK_TARGET "${HK_TARGET}" CACHE STRING "")
# a preset or -D overrides these defaults; the desktop tools (hilkit, bench) are host programs
set(HK_SCALAR "${HK_BM_SCALAR}" CACHE STRING "scalar build: double, float or fixed")
set(HK_BUILD_TOOLS OFF CACHE BOOL "build the desktop tools (hilkit, bench)")
