# Shared part of the ARM Linux toolchain files (Debian cross gcc): the including file sets
# HK_LX_TRIPLE (the GNU triple), HK_LX_PROCESSOR, HK_LX_QEMU (the qemu-user binary) and
# HK_TARGET. binfmt_misc is not registered here, so tests run through the emulator explicitly.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR ${HK_LX_PROCESSOR})
set(CMAKE_C_COMPILER ${HK_LX_TRIPLE}-gcc)
set(CMAKE_CROSSCOMPILING_EMULATOR ${HK_LX_QEMU};-L;/usr/${HK_LX_TRIPLE})
set(CMAKE_FIND_ROOT_PATH /usr/${HK_LX_TRIPLE})
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(HK_TARGET "${HK_TARGET}" CACHE STRING "")
