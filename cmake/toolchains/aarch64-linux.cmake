# 64-bit ARM Linux (Debian gcc-aarch64-linux-gnu); tests run under qemu-aarch64.
set(HK_LX_TRIPLE aarch64-linux-gnu)
set(HK_LX_PROCESSOR aarch64)
set(HK_LX_QEMU qemu-aarch64)
set(HK_TARGET aarch64-linux)
# arm64 liblcm and glib for the LCM port, unpacked by tools/sysroot-arm64.sh into
# build/sysroot-arm64 (elsewhere: -DHK_ARM64_SYSROOT=... or the environment variable); used
# only when complete (its .hk-sysroot stamp), else ports/lcm says why it is skipped
if(NOT HK_ARM64_SYSROOT)
  if(DEFINED ENV{HK_ARM64_SYSROOT})
    set(HK_ARM64_SYSROOT "$ENV{HK_ARM64_SYSROOT}")
  else()
    get_filename_component(HK_ARM64_SYSROOT ${CMAKE_CURRENT_LIST_DIR}/../../build/sysroot-arm64 ABSOLUTE)
  endif()
endif()
set(HK_ARM64_SYSROOT "${HK_ARM64_SYSROOT}" CACHE PATH "arm64 sysroot of liblcm (tools/sysroot-arm64.sh)")
set(HK_LX_LIBROOT "${HK_ARM64_SYSROOT}")
include(${CMAKE_CURRENT_LIST_DIR}/linux-cross.cmake)
