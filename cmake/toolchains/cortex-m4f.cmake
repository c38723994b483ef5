# Cortex-M4F bare metal (Debian gcc-arm-none-eabi, newlib with rdimon semihosting): single-
# precision FPU, hard-float ABI. Tests run under qemu-system-arm -M mps2-an386 through
# ports/baremetal/qemu-run.sh; the port (start-up, linker script, tick) is ports/baremetal/.
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++) # for tests that enable C++
# no linking without the port's start-up and linker script: configure checks compile only
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

set(HK_BM_CPU_FLAGS "-mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard")
set(CMAKE_C_FLAGS_INIT "${HK_BM_CPU_FLAGS} -ffunction-sections -fdata-sections")
set(CMAKE_CXX_FLAGS_INIT "${HK_BM_CPU_FLAGS} -ffunction-sections -fdata-sections")
set(CMAKE_EXE_LINKER_FLAGS_INIT "--specs=rdimon.specs -Wl,--gc-sections")

get_filename_component(HK_BM_PORT_DIR ${CMAKE_CURRENT_LIST_DIR}/../../ports/baremetal ABSOLUTE)
set(CMAKE_CROSSCOMPILING_EMULATOR ${HK_BM_PORT_DIR}/qemu-run.sh;mps2-an386)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)

set(HK_TARGET "cortex-m4f" CACHE STRING "")
# defaults for this target (a preset or -D overrides them): the FPU is single precision, and
# the desktop tools (hilkit, bench) are host programs
set(HK_SCALAR "float" CACHE STRING "scalar build: double, float or fixed")
set(HK_BUILD_TOOLS OFF CACHE BOOL "build the desktop tools (hilkit, bench)")
