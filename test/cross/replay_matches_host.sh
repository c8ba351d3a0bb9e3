#!/bin/sh
# XC-14: the bus log of the reference scenario's lockstep loop, produced by this build's flight
# task, equals the host's byte for byte. The host's `spinhold sim --inproc` (the same frames
# as its run over vcan0: hil_sim_lockstep_closed_loop) writes the log; this build's
# spinhold_fsw_replay, run under the emulator, feeds it the simulator's frames and writes the
# log with its own FSW frames (fsw_replay.cpp). Also reports the wall time of task::cycle
# under the emulator (docs/performance.md).
#
# Usage: replay_matches_host.sh HOST_SPINHOLD SCENARIO FSW_CONFIG OUT_DIR REPLAY_CMD...
# Exit: 0 identical; 1 different; 77 the host build's spinhold is missing (skip, says why).
set -eu
me="cross-replay"
host="$1"; scenario="$2"; cfg="$3"; out="$4"; shift 4
if [ ! -x "$host" ]; then
  echo "$me: SKIPPED: host simulator $host not built (cmake --build --preset host-release --target spinhold)"
  exit 77
fi
mkdir -p "$out"
rm -rf "$out/host"
"$host" sim "$scenario" --fsw-config "$cfg" --inproc --out "$out/host" --no-plots >/dev/null
rc=0
"$@" "$out/host/bus.log" "$cfg" "$out/target.log" --cycle-times "$out/cycle_ns.txt" || rc=$?
[ "$rc" -le 1 ] || { echo "$me: FAILED: the replay could not run (exit $rc)"; exit 1; }
if cmp "$out/host/bus.log" "$out/target.log"; then
  echo "$me: this build's bus log equals the host's byte for byte ($(wc -l <"$out/target.log") frames)"
else
  echo "$me: FAILED: this build's flight task produces other FSW frames than the host's"
  exit 1
fi
sort -n "$out/cycle_ns.txt" | awk '{ v[NR] = $1; s += $1 } END {
  r50 = int(0.5 * NR + 0.999999); r99 = int(0.99 * NR + 0.999999)
  printf "cross-replay: task::cycle wall time under this emulator, %d cycles: mean %.1f us, p50 %.1f us, p99 %.1f us\n",
         NR, s / NR / 1000, v[r50] / 1000, v[r99] / 1000 }'
