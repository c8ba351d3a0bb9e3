#!/usr/bin/env bash
# ctest hil_harness_cli (label unit, no VM booted): the harness's command line and its
# prerequisite failure (docs/sdd/hil.md HIL-04): bad usage exits 2, a missing VM prerequisite
# exits 125 naming the Debian package and the bootstrap command, never 0 or 77.
set -uo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
harness="$here/run-in-vm.sh"
baseline="$here/cyclictest-baseline.sh"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
fails=0
expect() {  # expect STATUS PATTERN COMMAND...: exit status and a line of its output
  local status="$1" pattern="$2" rc=0; shift 2
  "$@" >"$tmp/out" 2>&1 || rc=$?
  if [ "$rc" = "$status" ] && grep -q -- "$pattern" "$tmp/out"; then
    echo "ok: $* -> $rc"
  else
    echo "FAILED: $* -> $rc (expected $status and '$pattern'):"; sed 's/^/  | /' "$tmp/out"
    fails=$((fails + 1))
  fi
}

expect 2 "no command given" "$harness"
expect 2 "unknown option '--bogus'" "$harness" --bogus -- true
expect 2 "--timeout needs" "$harness" --timeout 0 -- true
expect 2 "--smp needs" "$harness" --smp two -- true
expect 2 "not a directory" "$harness" --share "$tmp/none" -- true
expect 2 "bad variable name" "$harness" --env 1X=2 -- true
expect 2 "--arch needs x86_64 or aarch64" "$harness" --arch riscv64 -- true
expect 2 "--link needs SOCKET,server" "$harness" --link /tmp/x.sock -- true
expect 2 "--link needs SOCKET,server" "$harness" --link "/tmp/a b,client" -- true
expect 0 "Usage: run-in-vm.sh" "$harness" --help

# A machine without the VM packages: only bash and dirname on PATH.
mkdir "$tmp/bin"
ln -s "$(command -v bash)" "$tmp/bin/bash"
ln -s "$(command -v dirname)" "$tmp/bin/dirname"
expect 125 "qemu-system-x86_64 (Debian package qemu-system-x86)" env PATH="$tmp/bin" "$harness" --vm -- true
expect 125 "run: toolchain/bootstrap-deps.sh hil" env PATH="$tmp/bin" "$harness" --vm -- true
expect 125 "qemu-system-aarch64 (Debian package qemu-system-arm)" env PATH="$tmp/bin" "$harness" --arch aarch64 -- true

expect 2 "usage: cyclictest-baseline" "$baseline"
expect 2 "is not a whole number" "$baseline" "$tmp/x.json" 0

[ "$fails" = 0 ] && echo "harness command line checks passed" || { echo "$fails check(s) failed"; exit 1; }
