# Cross toolchain: 32-bit ARM hard-float (Debian armhf, ILP32) with Debian's
# g++-arm-linux-gnueabihf.
# Use: cmake --preset cross-armhf   (or -DCMAKE_TOOLCHAIN_FILE=toolchain/arm-linux-gnueabihf.cmake
# [-DCMAKE_SYSROOT=<armhf rootfs>]). See docs/flight-build.md.
set(SPINHOLD_CROSS_TRIPLE arm-linux-gnueabihf)
set(SPINHOLD_CROSS_PROCESSOR arm)
set(SPINHOLD_CROSS_QEMU qemu-arm-static)
# Debian armhf's baseline, stated so it cannot drift with the compiler's defaults: ARMv7-A,
# VFPv3-D16 double-precision FPU, hard-float calling convention, Thumb-2. NEON is left out on
# purpose: ARMv7 NEON has no double-precision lanes, so it would not speed up this double-only
# code, and it would narrow the boards the binary runs on.
# -Wno-psabi silences GCC's note that the passing of some std:: types changed in GCC 7.1: it
# matters only when linking with objects from a compiler older than 7.1, which never happens here.
set(SPINHOLD_CROSS_ARCH_FLAGS -march=armv7-a+fp -mfpu=vfpv3-d16 -mfloat-abi=hard -mthumb -Wno-psabi)
include(${CMAKE_CURRENT_LIST_DIR}/cmake/CrossLinuxGnu.cmake)
