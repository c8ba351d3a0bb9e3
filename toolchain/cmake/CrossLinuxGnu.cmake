# Shared body of the spinhold cross toolchain files (toolchain/<triple>.cmake).
#
# The including file sets, before include():
#   SPINHOLD_CROSS_TRIPLE     GNU triple of Debian's cross compiler, e.g. aarch64-linux-gnu
#   SPINHOLD_CROSS_PROCESSOR  CMAKE_SYSTEM_PROCESSOR value, e.g. aarch64
#   SPINHOLD_CROSS_QEMU       qemu-user binary that runs target programs, e.g. qemu-aarch64-static
#   SPINHOLD_CROSS_ARCH_FLAGS target code-generation flags (may be empty: the compiler default)
#
# What it promises (docs/sdd/cross.md, XC-01..XC-05):
#   - Debian's cross compilers <triple>-gcc / <triple>-g++ (packages g++-<triple>).
#   - Target headers and libraries come only from the target root: CMAKE_SYSROOT when given
#     (-DCMAKE_SYSROOT=/path/to/rootfs), otherwise Debian's multiarch cross root /usr/<triple>.
#     Programs (ccache, qemu, ...) come from the host.
#   - Eigen is header-only and architecture-independent: its package is taken deliberately from
#     Eigen3_DIR (the target root's share/eigen3/cmake if it has one, else the host's
#     /usr/share/eigen3/cmake); nothing else may come from the host.
#   - Target programs run under qemu-user (CMAKE_CROSSCOMPILING_EMULATOR), so ctest and
#     gtest_discover_tests work unchanged.
#   - -ffp-contract=off: the compiler never fuses a*b+c into one FMA instruction, so target
#     arithmetic rounds exactly as the x86-64 host's (which has no FMA in its baseline).
#
# This file is read again for every try_compile; it only sets variables, so that is harmless.

foreach(_v SPINHOLD_CROSS_TRIPLE SPINHOLD_CROSS_PROCESSOR SPINHOLD_CROSS_QEMU)
  if(NOT ${_v})
    message(FATAL_ERROR "CrossLinuxGnu.cmake: ${_v} must be set by the toolchain file")
  endif()
endforeach()

set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR ${SPINHOLD_CROSS_PROCESSOR})

# Compilers: Debian's unversioned cross compiler names, resolved on the host.
foreach(_lang C CXX)
  if(_lang STREQUAL C)
    set(_name ${SPINHOLD_CROSS_TRIPLE}-gcc)
  else()
    set(_name ${SPINHOLD_CROSS_TRIPLE}-g++)
  endif()
  if(NOT CMAKE_${_lang}_COMPILER)
    find_program(_spinhold_cc_${_lang} ${_name} NO_CACHE)
    if(NOT _spinhold_cc_${_lang})
      message(FATAL_ERROR
        "spinhold cross: ${_name} not found. Install Debian's g++-${SPINHOLD_CROSS_TRIPLE} "
        "(toolchain/bootstrap-deps.sh cross).")
    endif()
    set(CMAKE_${_lang}_COMPILER ${_spinhold_cc_${_lang}})
  endif()
endforeach()

# The target root: an explicit sysroot wins; otherwise Debian's cross root, which the Debian
# cross compilers already search by default (they are built without a sysroot).
if(CMAKE_SYSROOT)
  set(SPINHOLD_TARGET_ROOT ${CMAKE_SYSROOT})
else()
  set(SPINHOLD_TARGET_ROOT /usr/${SPINHOLD_CROSS_TRIPLE})
endif()
if(NOT IS_DIRECTORY ${SPINHOLD_TARGET_ROOT})
  message(FATAL_ERROR "spinhold cross: target root ${SPINHOLD_TARGET_ROOT} does not exist "
    "(install g++-${SPINHOLD_CROSS_TRIPLE} or pass -DCMAKE_SYSROOT=<target rootfs>)")
endif()
set(CMAKE_FIND_ROOT_PATH ${SPINHOLD_TARGET_ROOT})
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

# Code generation. Appended to the *_INIT flags so a user's CMAKE_CXX_FLAGS still adds to them.
string(JOIN " " _spinhold_flags ${SPINHOLD_CROSS_ARCH_FLAGS} -ffp-contract=off)
set(CMAKE_C_FLAGS_INIT "${_spinhold_flags}")
set(CMAKE_CXX_FLAGS_INIT "${_spinhold_flags}")

# Eigen: header-only, the same headers for every architecture. A package search confined to the
# target root would not see the host's copy, so name its config directory explicitly.
if(NOT Eigen3_DIR)
  if(EXISTS ${SPINHOLD_TARGET_ROOT}/usr/share/eigen3/cmake/Eigen3Config.cmake)
    set(_eigen_dir ${SPINHOLD_TARGET_ROOT}/usr/share/eigen3/cmake)
  else()
    set(_eigen_dir /usr/share/eigen3/cmake)
  endif()
  set(Eigen3_DIR ${_eigen_dir} CACHE PATH
      "Eigen3Config.cmake directory (header-only, architecture-independent)")
endif()

# Emulator: qemu-user with the target root as its library prefix (dynamic loader, libc,
# libstdc++ of the target).
if(NOT CMAKE_CROSSCOMPILING_EMULATOR)
  find_program(_spinhold_qemu ${SPINHOLD_CROSS_QEMU} NO_CACHE)
  if(_spinhold_qemu)
    set(CMAKE_CROSSCOMPILING_EMULATOR ${_spinhold_qemu} -L ${SPINHOLD_TARGET_ROOT})
  else()
    message(WARNING "spinhold cross: ${SPINHOLD_CROSS_QEMU} not found: target programs build "
      "but cannot run (install qemu-user-static: toolchain/bootstrap-deps.sh cross)")
  endif()
endif()
