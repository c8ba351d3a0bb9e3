#!/usr/bin/env bash
# Installs the Debian packages spinhold needs. Idempotent: installs only what is missing.
# Usage: toolchain/bootstrap-deps.sh [core] [hil] [cross]   (no argument: all groups)
set -euo pipefail

core=(build-essential cmake ninja-build pkg-config git
      libeigen3-dev libgtest-dev libgmock-dev googletest libbenchmark-dev
      libtomlplusplus-dev libcli11-dev nlohmann-json3-dev
      libslicot-dev libslicot-doc liblapack-dev libblas-dev gfortran
      gnuplot-nox valgrind ccache clang)
core+=(libclang-rt-14-dev)  # libFuzzer and the sanitizer runtimes for clang (the host-asan preset)
core+=(python3-canmatrix)  # independent DBC reader for the frame-dictionary check
core+=(libopenmpi-dev openmpi-bin)  # campaigns over MPI ranks (docs/campaign.md)
core+=(slurmctld slurmd slurm-client munge)  # the one-node Slurm array test of campaigns
hil=(qemu-system-x86 busybox-static cpio kmod xz-utils iproute2 can-utils rt-tests binutils)
# The aarch64 guest of the hil-target tests (test/hil/vm/run-in-vm.sh --arch aarch64): its kernel
# and busybox are Debian arm64 packages, downloaded (never installed) at the first run.
hil+=(qemu-system-arm)
cross=(g++-aarch64-linux-gnu g++-arm-linux-gnueabihf qemu-user-static binutils-aarch64-linux-gnu
       binutils-arm-linux-gnueabihf)

groups=("$@")
[ ${#groups[@]} -gt 0 ] || groups=(core hil cross)
want=()
for g in "${groups[@]}"; do
  case "$g" in
    core) want+=("${core[@]}") ;;
    hil) want+=("${hil[@]}") ;;
    cross) want+=("${cross[@]}") ;;
    *) echo "bootstrap-deps: unknown group '$g' (expected core, hil or cross)" >&2; exit 2 ;;
  esac
done

SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
# apt-get download of the arm64 kernel and busybox needs the architecture in the package lists.
if [[ " ${groups[*]} " == *" hil "* ]] && ! dpkg --print-foreign-architectures | grep -qx arm64; then
  echo "bootstrap-deps: dpkg --add-architecture arm64 (the hil-target guest's kernel and busybox)" >&2
  $SUDO dpkg --add-architecture arm64
  $SUDO apt-get update -q >/dev/null
fi

missing=()
for p in "${want[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

echo "bootstrap-deps: installing ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q >/dev/null
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}" >/dev/null
