#!/usr/bin/env bash
# HIL (SIM-17): identical faults in process and over CAN. One fault-matrix case of
# sim/campaigns/faults.toml (loss, duplicates and corruption are exercised by "corruption-5pc"
# and "loss-10pc"), resolved with `spinhold campaign --run K`, then run for 330 s (the window
# is 300..360 s) in lockstep over real SocketCAN against spinhold-fsw and in process: the time
# series, the bus log and the fault counts must be equal byte for byte.
# Usage: bus_faults.sh SPINHOLD SPINHOLD_FSW FAULTS_TOML OUT_DIR
# Exit: 0 pass; 1 fail; 77 skipped (no CAN here and SPINHOLD_HIL_REQUIRE_CAN not set); 2 usage.
set -euo pipefail
me="hil-bus-faults"
[ $# -eq 4 ] || { echo "usage: $me SPINHOLD SPINHOLD_FSW FAULTS_TOML OUT_DIR" >&2; exit 2; }
spinhold="$1"; fsw="$2"; faults="$3"; out="$4"
iface="${SPINHOLD_CAN_IFACE:-vcan0}"
fail() { echo "$me: FAILED: $*" >&2; exit 1; }
if [ ! -e "/sys/class/net/$iface" ]; then
  why="no CAN interface $iface on this host (run through test/hil/vm/run-in-vm.sh, docs/hil.md)"
  [ "${SPINHOLD_HIL_REQUIRE_CAN:-0}" = 1 ] && fail "SPINHOLD_HIL_REQUIRE_CAN=1 but $why"
  echo "$me: SKIPPED: $why"
  exit 77
fi
fsw_pid=""
cleanup() { [ -z "$fsw_pid" ] || kill "$fsw_pid" 2>/dev/null || true; }
trap cleanup EXIT
rm -rf "$out"
mkdir -p "$out"
for case_index in 1 8; do   # loss-10pc, corruption-5pc
  c="$out/case$case_index"
  "$spinhold" campaign "$faults" --run "$case_index" --no-plots --out "$c" >/dev/null
  "$fsw" --can "$iface" --config "$c/fsw.cfg" --lockstep >"$c/fsw.log" 2>&1 &
  fsw_pid=$!
  sleep 0.3
  kill -0 "$fsw_pid" 2>/dev/null || { cat "$c/fsw.log" >&2; fail "spinhold-fsw did not start"; }
  "$spinhold" sim "$c/scenario.toml" --can "$iface" --lockstep --duration 330 --no-plots \
    --out "$c/can" >/dev/null
  kill "$fsw_pid" 2>/dev/null || true
  wait "$fsw_pid" 2>/dev/null || true
  fsw_pid=""
  "$spinhold" sim "$c/scenario.toml" --inproc --duration 330 --no-plots --out "$c/inproc" >/dev/null
  cmp "$c/can/timeseries.csv" "$c/inproc/timeseries.csv" || fail "case $case_index: time series differ"
  cmp "$c/can/bus.log" "$c/inproc/bus.log" || fail "case $case_index: bus logs differ"
  python3 - "$c/can/summary.json" "$c/inproc/summary.json" <<'PY' || fail "case $case_index: fault counts differ"
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
assert a["bus_faults"] == b["bus_faults"], (a["bus_faults"], b["bus_faults"])
assert a["bus_faults"]["frames"] > 0
print("hil-bus-faults: case", sys.argv[1].split("/")[-3], a["bus_faults"])
PY
done
echo "$me: passed"
