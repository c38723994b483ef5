# Shared part of the ARM Linux toolchain files (Debian cross gcc): the including file sets
# HK_LX_TRIPLE (the GNU triple), HK_LX_PROCESSOR, HK_LX_QEMU (the qemu-user binary) and
# HK_TARGET, and optionally HK_LX_LIBROOT (a sysroot of extra target libraries unpacked from
# Debian packages, e.g. tools/sysroot-arm64.sh). binfmt_misc is not registered here, so tests
# run through the emulator explicitly.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR ${HK_LX_PROCESSOR})
set(CMAKE_C_COMPILER ${HK_LX_TRIPLE}-gcc)
set(CMAKE_CROSSCOMPILING_EMULATOR ${HK_LX_QEMU};-L;/usr/${HK_LX_TRIPLE})
set(CMAKE_FIND_ROOT_PATH /usr/${HK_LX_TRIPLE})
if(HK_LX_LIBROOT AND EXISTS "${HK_LX_LIBROOT}/.hk-sysroot")
  # libc stays the cross toolchain's (/usr/<triple>); the extra libraries are found under the
  # sysroot, their own dependencies (glib's) resolved there at link time, and loaded from there
  # under qemu (its -L prefix holds only libc). A build directory configured before the
  # sysroot existed keeps its cached linker flags, but links too: CMake's build RPATH (liblcm
  # is linked by full path) names the same directory, and Debian's cross ld searches it.
  set(hk_libdir ${HK_LX_LIBROOT}/usr/lib/${HK_LX_TRIPLE})
  list(APPEND CMAKE_FIND_ROOT_PATH ${HK_LX_LIBROOT})
  set(CMAKE_EXE_LINKER_FLAGS_INIT "-Wl,-rpath-link,${hk_libdir}")
  set(CMAKE_SHARED_LINKER_FLAGS_INIT "-Wl,-rpath-link,${hk_libdir}")
  list(APPEND CMAKE_CROSSCOMPILING_EMULATOR -E LD_LIBRARY_PATH=${hk_libdir})
endif()
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(HK_TARGET "${HK_TARGET}" CACHE STRING "")
