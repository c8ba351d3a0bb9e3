#!/bin/sh
# Emulated cost of one flight cycle (docs/performance.md, "Target binaries under emulation"):
# guest instructions per task::cycle, counted by qemu-user itself (-singlestep: one instruction
# per translation block; -d nochain,exec: one log line per block executed; Debian's qemu-user
# has no TCG plugins), and the wall time per cycle under the emulator.
#
# Instructions: spinhold_fsw_replay over the reference log's first N and N+100 cycles, each
# also with its ticks renamed (no cycle runs, the same parsing and printing), so
#   per cycle = ((N+100 cycles - same without ticks) - (N cycles - same without ticks)) / 100,
# the cost of cycles N..N+99 alone (N = 200: extraction, past the 150-cycle standby).
#
# Usage: emulated_cycle_cost.sh BUS_LOG FSW_CONFIG QEMU [QEMU_ARGS...] -- REPLAY_BINARY
#   e.g. emulated_cycle_cost.sh out/bus.log sim/fsw-config/reference.cfg \
#          qemu-aarch64-static -L /usr/aarch64-linux-gnu -- build/cross-aarch64/test/cross/spinhold_fsw_replay
set -eu
[ $# -ge 5 ] || { echo "usage: emulated_cycle_cost.sh BUS_LOG FSW_CONFIG QEMU [ARGS...] -- REPLAY" >&2; exit 2; }
log="$1"; cfg="$2"; shift 2
qemu=""
while [ $# -gt 0 ] && [ "$1" != -- ]; do qemu="$qemu $1"; shift; done
[ "${1:-}" = -- ] && [ $# -eq 2 ] || { echo "emulated_cycle_cost.sh: missing -- REPLAY_BINARY" >&2; exit 2; }
replay="$2"
n="${SPINHOLD_CYCLE_COST_FROM:-200}"
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
# Lines per cycle: from the first tick to the second.
per=$(awk '$3 ~ /^100#/ { c++ } c == 2 { print NR - first; exit } c == 1 && !first { first = NR }' "$log")
count() {  # instructions executed by the replay of file $1
  # shellcheck disable=SC2086
  $qemu -singlestep -d nochain,exec -D /dev/stdout "$replay" "$1" "$cfg" /dev/null 2>/dev/null | grep -c '^Trace'
}
for c in "$n" $((n + 100)); do
  head -n $((c * per)) "$log" >"$tmp/c$c.log"
  sed 's/ 100#/ 101#/' "$tmp/c$c.log" >"$tmp/t$c.log"   # 0x101: not an FSW input, no cycle
  eval "i$c=\$(count \"\$tmp/c$c.log\")"; eval "t$c=\$(count \"\$tmp/t$c.log\")"
done
eval "a=\$i$n; b=\$t$n; c=\$i$((n + 100)); d=\$t$((n + 100))"
echo "emulated: $(( ((c - d) - (a - b)) / 100 )) instructions per cycle (cycles $n..$((n + 99)), $per log lines per cycle)"
# Wall time per cycle, the whole log, no instruction logging.
# shellcheck disable=SC2086
$qemu "$replay" "$log" "$cfg" "$tmp/out.log" --cycle-times "$tmp/ns.txt" >/dev/null
sort -n "$tmp/ns.txt" | awk '{ v[NR] = $1; s += $1 } END {
  printf "emulated: task::cycle wall time over %d cycles: p50 %.1f us, mean %.1f us, p99 %.1f us\n",
         NR, v[int(0.5 * NR + 0.999999)] / 1000, s / NR / 1000, v[int(0.99 * NR + 0.999999)] / 1000 }'
