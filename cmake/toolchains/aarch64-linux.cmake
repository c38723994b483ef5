# 64-bit ARM Linux (Debian gcc-aarch64-linux-gnu); tests run under qemu-aarch64.
set(HK_LX_TRIPLE aarch64-linux-gnu)
set(HK_LX_PROCESSOR aarch64)
set(HK_LX_QEMU qemu-aarch64)
set(HK_TARGET aarch64-linux)
include(${CMAKE_CURRENT_LIST_DIR}/linux-cross.cmake)
