#!/usr/bin/env bash
# ctest hil_vm_guest: what a command sees inside the HIL VM (docs/sdd/hil.md HIL-03, HIL-08).
# Usage: test-guest.sh BUILD_DIR. Outside the VM: exit 77 (ctest: skipped).
set -uo pipefail
build="$1"
[ "${SPINHOLD_HIL_VM:-}" = 1 ] || { echo "SKIPPED: not inside the HIL VM (test/hil/vm/run-in-vm.sh)"; exit 77; }
fails=0
check() {  # check WHAT COMMAND...
  local what="$1"; shift
  if "$@" >/dev/null 2>&1; then echo "ok: $what"; else echo "FAILED: $what"; fails=$((fails + 1)); fi
}

# HIL-08: explicit environment
check "TERM=dumb" test "${TERM:-}" = dumb
check "NO_COLOR=1" test "${NO_COLOR:-}" = 1
check "SPINHOLD_HIL_REQUIRE_CAN=1" test "${SPINHOLD_HIL_REQUIRE_CAN:-}" = 1
# HIL-08: host root read-only under a tmpfs overlay; the build directory shared read-write.
# (Bash built-ins where possible: every program started in the guest is read over 9p.)
mapfile -t mounts </proc/mounts
on_share=0 root_overlay=0
for m in "${mounts[@]}"; do
  read -r dev dir type _ <<<"$m"
  [[ "$dev" == share* && "$type" == 9p && "$build/" == "$dir/"* ]] && on_share=1
  [[ "$dir" == / && "$type" == overlay ]] && root_overlay=1
done
check "root is an overlay" test "$root_overlay" = 1
check "the build directory is on a 9p share" test "$on_share" = 1
probe="/usr/.spinhold-hil-probe.$$"
check "the overlay takes writes outside the shares" eval "echo x >'$probe' && rm '$probe'"
check "the build directory is writable" eval "echo x >'$build/.hil-probe' && rm '$build/.hil-probe'"
check "/dev/fd exists (process substitution)" eval 'read -r x < <(echo y) && [ "$x" = y ]'
# HIL-03: vcan0 up with CAN FD MTU, usable by can-utils from the host root
link="$(ip -d link show vcan0 2>&1)"
check "vcan0 is a vcan device with MTU 72" eval '[[ "$link" == *"mtu 72 "* && "$link" == *" vcan "* ]]'
check "vcan0 is up" eval '(( $(</sys/class/net/vcan0/flags) & 1 ))'
# candump may take a while to start under TCG: send classic/FD pairs until it has two frames
# (any two consecutive frames are one of each).
dump="$(mktemp)"
timeout 20 candump -n 2 vcan0 >"$dump" 2>&1 &
pid=$!
while kill -0 "$pid" 2>/dev/null; do
  cansend vcan0 123#DEADBEEF
  cansend vcan0 7A5##1.00112233445566778899AABBCCDDEEFF
  sleep 0.2
done
wait "$pid"
check "candump sees cansend's classic frame" grep -q '123 *\[4\] *DE AD BE EF' "$dump"
check "candump sees cansend's FD frame (16 bytes)" grep -q '7A5 *\[16\] *00 11 22 33' "$dump"
[ "$fails" = 0 ] || cat "$dump"
rm -f "$dump"
[ "$fails" = 0 ] && echo "guest checks passed" || { echo "$fails guest check(s) failed"; exit 1; }
