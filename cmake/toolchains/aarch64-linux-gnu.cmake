# Cross-compiling for 64-bit ARM Linux (aarch64) with Debian's g++-aarch64-linux-gnu.
#   cmake -S tests/arm -B build-aarch64 \
#         -DCMAKE_TOOLCHAIN_FILE=cmake/toolchains/aarch64-linux-gnu.cmake -DIAPF_SOURCE_DIR=$PWD
# (scripts/test-arm.sh aarch64 does this, then runs the programs under qemu-aarch64.)
# The target's C and C++ libraries come from /usr/aarch64-linux-gnu (libc6-dev-arm64-cross,
# libstdc++-12-dev-arm64-cross); the host's /usr/include is taken off the compiler's search path
# (below), so a header the project adds explicitly (Eigen, Catch2) is all it takes from the host.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)

set(IAPF_AARCH64_TRIPLE aarch64-linux-gnu CACHE STRING "GNU triple of the aarch64 cross toolchain")
set(IAPF_AARCH64_SYSROOT /usr/${IAPF_AARCH64_TRIPLE} CACHE PATH
    "Target libraries (also qemu-aarch64 -L)")

set(CMAKE_C_COMPILER ${IAPF_AARCH64_TRIPLE}-gcc)
set(CMAKE_CXX_COMPILER ${IAPF_AARCH64_TRIPLE}-g++)
# Debian's cross compilers search the host's /usr/include last, after the target's own headers
# (`aarch64-linux-gnu-g++ -xc++ -E -v /dev/null`): x86-64 headers, and every library installed
# for the host (FCL, yaml-cpp, ...). -isysroot makes that entry sysroot-relative for headers only
# (/usr/aarch64-linux-gnu/usr/include does not exist); --sysroot would break the link, whose
# libc.so script names absolute paths.
set(CMAKE_C_FLAGS_INIT "-isysroot ${IAPF_AARCH64_SYSROOT}")
set(CMAKE_CXX_FLAGS_INIT "-isysroot ${IAPF_AARCH64_SYSROOT}")

# Look for the target's libraries and headers in its sysroot only; programs on the host.
set(CMAKE_FIND_ROOT_PATH ${IAPF_AARCH64_SYSROOT})
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

# add_test() and ctest run the cross-built programs through user-mode qemu.
find_program(IAPF_QEMU_AARCH64 NAMES qemu-aarch64 qemu-aarch64-static)
if(IAPF_QEMU_AARCH64)
  set(CMAKE_CROSSCOMPILING_EMULATOR ${IAPF_QEMU_AARCH64} -L ${IAPF_AARCH64_SYSROOT})
endif()
