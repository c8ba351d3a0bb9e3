#!/usr/bin/env bash
# The whole test suite, from a fresh clone on a fresh Debian 12 machine (as root):
#   installs the Debian packages it needs, builds the host release preset, runs the unit and
#   integration tests, the cross builds' tests under emulation, and the HIL tests over real
#   SocketCAN (in a throw-away VM where the host kernel has no CAN; label hil, and hil-target
#   for the cross builds' programs).
set -euo pipefail
cd "$(dirname "$0")/.."

toolchain/bootstrap-deps.sh

# The sanitizer tree carries debug information (-g): let a clean clone reuse a warm ccache
# whatever its folder (ccache otherwise hashes the working directory of -g compiles).
export CCACHE_NOHASHDIR=1

cmake --preset host-release >/dev/null
cmake --build --preset host-release -j "$(nproc)"
ctest --preset host-release -L 'unit|integration' -j "$(nproc)"

# clang with AddressSanitizer + UndefinedBehaviorSanitizer (docs/reliability.md): the whole tree
# (flight code, ground tools and their tests: clang's warnings are errors too) and the libFuzzer
# harnesses in one build; the unit and integration tests under the sanitizers, then every
# harness for 30 s plus its corpus.
echo "==== host-asan: clang, ASan + UBSan: unit and integration tests, then the fuzz harnesses ===="
stage_start=$SECONDS
cmake --preset host-asan >/dev/null
cmake --build --preset host-asan -j "$(nproc)"
ctest --preset host-asan -L 'unit|integration' -j "$(nproc)"
echo "test.sh: host-asan built and tested in $((SECONDS - stage_start)) s" >&2
stage_start=$SECONDS
ctest --preset fuzz -j "$(nproc)"
echo "test.sh: fuzz harnesses run in $((SECONDS - stage_start)) s" >&2

# Cross stage (docs/flight-build.md): the flight code, board support, flight task and their
# tests built for both lander targets and run under qemu-user.
echo "==== cross: flight code for aarch64 and armhf, tests under qemu-user ===="
for preset in cross-aarch64 cross-armhf; do
  stage_start=$SECONDS
  cmake --preset "$preset" >/dev/null
  cmake --build --preset "$preset" -j "$(nproc)"
  ctest --preset "$preset" -j "$(nproc)"
  echo "test.sh: $preset built and tested in $((SECONDS - stage_start)) s" >&2
done

# HIL: real SocketCAN on vcan0 — directly where the host has it, else one throw-away QEMU VM
# for the whole label (docs/hil.md). A missing VM prerequisite fails here, it is never skipped.
# The same boot runs the cross builds' hil-target tests: their programs under qemu-user on the
# VM's vcan0 (HIL-12; the host build's hil-target tests are part of -L hil).
echo "==== hil: ctest -L hil on real SocketCAN (vcan0; in a QEMU VM when the host kernel has no CAN), then hil-target ===="
test/hil/vm/run-in-vm.sh --share "$PWD" --timeout 1200 -- sh -c '
  ctest --preset host-release -L hil && for preset in cross-aarch64 cross-armhf; do
    ctest --test-dir "build/$preset" -L hil-target -LE vm-pair --output-on-failure || exit 1; done'
# The cross builds' spinhold-fsw natively in a qemu-system-aarch64 guest on its own vcan0,
# closing the loop against the host's simulator in the x86-64 HIL VM (HIL-13). These tests boot
# their VMs themselves, from the host (label vm-pair).
echo "==== hil-target: the cross builds' spinhold-fsw in an aarch64 guest against spinhold sim (two VMs) ===="
stage_start=$SECONDS
for preset in cross-aarch64 cross-armhf; do
  ctest --test-dir "build/$preset" -L vm-pair --output-on-failure
done
echo "test.sh: hil-target guest tests in $((SECONDS - stage_start)) s" >&2
