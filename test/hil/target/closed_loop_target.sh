#!/usr/bin/env bash
# HIL-13: a cross build's spinhold-fsw closes the loop on vcan0 in a qemu-system guest of its
# own architecture (aarch64; armhf as AArch32 programs on the arm64 kernel) against the host's
# spinhold sim in the x86-64 HIL VM. The two VMs' vcan0 are one bus through can_link on each
# side and a virtio-serial port each, joined by a QEMU socket chardev. The simulator's VM runs
# test/hil/sim/closed_loop.sh once per mode with remote_fsw.sh standing in for spinhold-fsw, so
# the target run is judged exactly as the host's; the target's VM first runs the CAN_RAW probe
# (HIL-12) there, then serves each run (fsw_side.sh). One boot of each VM for everything
# (docs/hil.md, docs/sdd/hil.md HIL-13):
#   lockstep  the first DURATION simulated seconds: control target met, trajectory and bus log
#             identical bit for bit to the host's in-process run, spinhold replay reproduces
#             the log, canplayer plays it; round-trip figures
#   realtime  60 s simulated at --speed 1, the target's spinhold-fsw free-running on its own
#             clock at SCHED_FIFO 80: every release accounted for; cycle-start latency,
#             overruns and command latency from the target's own timing log
# Usage: closed_loop_target.sh MODES GUEST_ARCH HOST_BUILD TARGET_FSW TARGET_CAN_LINK TARGET_PROBE
#                              SCENARIO FSW_CONFIG OUT_DIR [DURATION (lockstep, default 60)]
#   MODES: lockstep, realtime or lockstep,realtime (OUT_DIR/<mode>: closed_loop.sh's output)
#   HOST_BUILD: the host-release build directory (its sim/spinhold, test/hil/target/spinhold_can_link)
# Exit: 0 pass; 1 fail; 2 usage; 124/125 a VM timed out / failed (run-in-vm.sh).
set -uo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
me="hil-target"
[ $# -ge 9 ] && [ $# -le 10 ] || { sed -n '2,/^set -uo/{/^#/s/^# \{0,1\}//p}' "${BASH_SOURCE[0]}" >&2; exit 2; }
modes="$1"; garch="$2"; host="$3"; fsw="$4"; tlink="$5"; probe="$6"; scenario="$7"; cfg="$8"; out="$9"
dur="${10:-60}"
case "$modes" in lockstep|realtime|lockstep,realtime) ;;
  *) echo "$me: unknown MODES '$modes' (lockstep, realtime or lockstep,realtime)" >&2; exit 2 ;; esac
[[ "$dur" =~ ^[1-9][0-9]*$ ]] || { echo "$me: DURATION '$dur' is not whole seconds > 0" >&2; exit 2; }
fail() { echo "$me: FAILED: $*" >&2; exit 1; }
spinhold="$host/sim/spinhold"; hlink="$host/test/hil/target/spinhold_can_link"
for f in "$spinhold" "$hlink" "$fsw" "$tlink" "$probe"; do
  [ -x "$f" ] || fail "$f missing: build the host-release preset (spinhold, spinhold_can_link) and this cross build"
done

rm -rf "$out"; mkdir -p "$out/exchange" || fail "cannot create $out"
out="$(cd "$out" && pwd -P)"
sock="$(mktemp -u "${TMPDIR:-/tmp}/spinhold-link.XXXXXX")"
sim_pid=""; tgt_pid=""
cleanup() {
  for p in $sim_pid $tgt_pid; do kill "$p" 2>/dev/null || true; done
  wait 2>/dev/null; rm -f "$sock"
}
trap cleanup EXIT
vm_timeout=$((420 + 2 * dur))   # each VM; under load a lockstep cycle costs ~30 ms here
start=$SECONDS
# The simulator's VM listens on the link socket, the target's connects (and retries until then).
"$here/../vm/run-in-vm.sh" --link "$sock,server" --share "$out" --timeout "$vm_timeout" \
  --env SPINHOLD_HIL_EXCHANGE="$out/exchange" --env SPINHOLD_HIL_CAN_LINK="$hlink" \
  --env SPINHOLD_HIL_FSW_READY=/tmp/spinhold-fsw-linked --env SPINHOLD_HIL_DURATION="$dur" \
  --env MODES="$modes" --env OUT="$out" \
  -- bash -c 'loop="$1"; shift; rc=0
             for m in ${MODES//,/ }; do rm -f "$SPINHOLD_HIL_FSW_READY"
               "$loop" "$m" "$@" "$OUT/$m" || { rc=1; break; }; done
             touch "$SPINHOLD_HIL_EXCHANGE/done"; exit "$rc"' -- \
     "$here/../sim/closed_loop.sh" "$spinhold" "$here/remote_fsw.sh" "$scenario" "$cfg" \
  >"$out/sim-vm.log" 2>&1 &
sim_pid=$!
"$here/../vm/run-in-vm.sh" --arch "$garch" --link "$sock,client" --share "$out" --timeout "$vm_timeout" \
  -- sh "$here/fsw_side.sh" "$fsw" "$tlink" "$probe" "$out/exchange" >"$out/target-vm.log" 2>&1 &
tgt_pid=$!
src=0; wait "$sim_pid" || src=$?; sim_pid=""
trc=0; wait "$tgt_pid" || trc=$?; tgt_pid=""
echo "---- the target's VM ($garch) ----"; cat "$out/target-vm.log"
echo "---- the simulator's VM (x86-64) ----"; cat "$out/sim-vm.log"
echo "$me: both VMs done in $((SECONDS - start)) s: simulator side exit $src, target side exit $trc"
[ "$src" = 0 ] || fail "the simulator's side (closed_loop.sh $modes) exited with $src"
[ "$trc" = 0 ] || fail "the target's side exited with $trc"
echo "$me: PASSED ($modes, $(file -b "$fsw" | cut -d, -f1-2))"
