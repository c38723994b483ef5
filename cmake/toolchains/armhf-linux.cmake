# 32-bit ARM Linux, hard float (Debian gcc-arm-linux-gnueabihf: armv7-a+fp); tests under qemu-arm.
set(HK_LX_TRIPLE arm-linux-gnueabihf)
set(HK_LX_PROCESSOR arm)
set(HK_LX_QEMU qemu-arm)
set(HK_TARGET armhf-linux)
include(${CMAKE_CURRENT_LIST_DIR}/linux-cross.cmake)
