#!/usr/bin/env bash
# The main job, from a fresh clone on a fresh Debian 12 machine (as root): installs the
# Debian packages it needs, builds spinhold and spinhold-fsw, and runs the reference scenario
# closed loop with the flight software and the simulator as two processes over vcan0 in
# lockstep (inside the HIL VM, test/hil/vm/run-in-vm.sh, where the host kernel has no CAN).
# Prints the summary table; leaves timeseries.csv, summary.json, the plots and the candump
# bus log in out/demo/ (docs/sim.md). Build output goes to stderr.
#   toolchain/demo.sh [--out DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
B=build/host-release
scenario=sim/scenarios/reference.toml
config=sim/fsw-config/reference.cfg

if [ "${1:-}" = --inner ]; then  # where vcan0 exists (the VM or a CAN-capable host)
  out="$2"
  "$B/fsw/app/spinhold-fsw" --can vcan0 --config "$config" --lockstep >"$out/fsw.log" 2>&1 &
  fsw=$!
  trap 'kill "$fsw" 2>/dev/null || true' EXIT
  sleep 0.3
  "$B/sim/spinhold" sim "$scenario" --fsw-config "$config" --can vcan0 --lockstep --out "$out"
  exit $?
fi

out=out/demo
if [ "${1:-}" = --out ] && [ -n "${2:-}" ]; then out="$2"; fi
toolchain/bootstrap-deps.sh core hil >&2
cmake --preset host-release >/dev/null  # errors still reach stderr
cmake --build --preset host-release -j "$(nproc)" --target spinhold spinhold-fsw >&2
mkdir -p "$out"
out="$(cd "$out" && pwd -P)"
echo "demo: reference scenario, spinhold-fsw + spinhold sim over vcan0 (lockstep); outputs in $out" >&2
shares=(--share "$PWD")
case "$out/" in "$PWD"/*) ;; *) shares+=(--share "$out") ;; esac
exec test/hil/vm/run-in-vm.sh "${shares[@]}" --timeout 900 -- "$PWD/toolchain/demo.sh" --inner "$out"
