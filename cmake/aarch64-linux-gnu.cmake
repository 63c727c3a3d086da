# Cross-compiling for AArch64 Linux with Debian's cross toolchain (crossbuild-essential-arm64) and the arm64
# -dev packages installed beside the native ones (dpkg --add-architecture arm64; scripts/cross-aarch64.sh).
# Executables run under qemu-user: ctest and gtest discovery go through CMAKE_CROSSCOMPILING_EMULATOR.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
# Debian multiarch: the arm64 libraries and their CMake packages live under /usr/lib/aarch64-linux-gnu; the
# header-only packages (xsimd, glm) and the arch-independent configs under /usr/share and /usr/include.
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)
set(CMAKE_FIND_ROOT_PATH /usr/aarch64-linux-gnu)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)   # build tools (python3, qemu) are the host's
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)
# qemu-aarch64 runs them with the multiarch arm64 loader and libraries (/lib/ld-linux-aarch64.so.1 and
# /usr/lib/aarch64-linux-gnu, from libc6:arm64, which the arm64 -dev packages pull in). Not with
# -L /usr/aarch64-linux-gnu (the cross toolchain's copy of libc): under Debian 12's qemu 7.2 a program run that way
# hangs in its first pthread_create (seen with a two-line std::thread program), and the thread tests with it.
set(CMAKE_CROSSCOMPILING_EMULATOR qemu-aarch64)
