# Cross toolchain: 64-bit ARM (ARMv8-A, LP64, Debian arm64) with Debian's g++-aarch64-linux-gnu.
# Use: cmake --preset cross-aarch64   (or -DCMAKE_TOOLCHAIN_FILE=toolchain/aarch64-linux-gnu.cmake
# [-DCMAKE_SYSROOT=<arm64 rootfs>]). See docs/flight-build.md.
set(SPINHOLD_CROSS_TRIPLE aarch64-linux-gnu)
set(SPINHOLD_CROSS_PROCESSOR aarch64)
set(SPINHOLD_CROSS_QEMU qemu-aarch64-static)
# The compiler's (and Debian arm64's) baseline: ARMv8-A with FP and Advanced SIMD.
set(SPINHOLD_CROSS_ARCH_FLAGS -march=armv8-a)
include(${CMAKE_CURRENT_LIST_DIR}/cmake/CrossLinuxGnu.cmake)
