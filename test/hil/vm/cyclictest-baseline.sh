#!/usr/bin/env bash
# Scheduling-latency baseline of this machine (or HIL VM): cyclictest from rt-tests, one
# SCHED_FIFO 80 thread waking every INTERVAL_US (default 1000: 1 ms) for SECONDS, memory locked. Writes its wake-up
# latency p50/p99/max (nearest rank over the histogram, microseconds) to OUT.json and one line
# to stdout. docs/sdd/hil.md HIL-09; the real-time HIL test reports its jitter beside this.
# Usage: cyclictest-baseline.sh OUT.json [SECONDS (default 10) [INTERVAL_US (default 1000)]]
# Exit: 0 done; 77 no permission for real-time priority / mlock (ctest: skipped); 1 failed;
# 2 bad usage.
set -euo pipefail
me="cyclictest-baseline"
[ $# -ge 1 ] && [ $# -le 3 ] || { echo "usage: $me OUT.json [SECONDS [INTERVAL_US]]" >&2; exit 2; }
out="$1"
seconds="${2:-10}"
[[ "$seconds" =~ ^[1-9][0-9]*$ ]] || { echo "$me: SECONDS '$seconds' is not a whole number > 0" >&2; exit 2; }
command -v cyclictest >/dev/null || { echo "$me: FAILED: cyclictest missing (Debian package rt-tests: toolchain/bootstrap-deps.sh hil)" >&2; exit 1; }

# A fixed duration, not a loop count: a starved (TCG) guest wakes late and would stretch a
# loop count far past its nominal time.
interval_us="${3:-1000}"
[[ "$interval_us" =~ ^[1-9][0-9]*$ ]] || { echo "$me: INTERVAL_US '$interval_us' is not a whole number > 0" >&2; exit 2; }
hist_us=20000
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
cmd=(cyclictest -m -p 80 -i "$interval_us" -D "$seconds" -q -h "$hist_us")
rc=0
"${cmd[@]}" --histfile="$tmp/hist" --json="$tmp/json" >"$tmp/log" 2>&1 || rc=$?
if [ "$rc" != 0 ]; then
  cat "$tmp/log" >&2
  if grep -qiE 'permission denied|not permitted|mlockall' "$tmp/log"; then
    echo "$me: SKIPPED: no permission for SCHED_FIFO priority 80 or mlockall (run as root or in the HIL VM)" >&2
    exit 77
  fi
  echo "$me: FAILED: ${cmd[*]} exited with $rc" >&2
  exit 1
fi

# Histogram lines "USEC COUNT" (leading zeros), then "# Total:", "# Max Latencies:" etc.
read -r total p50 p99 max overflows < <(awk '
  /^[0-9]+ +[0-9]+$/ { us = $1 + 0; n = $2 + 0; if (n > 0) { c[us] = n; order[++k] = us } }
  /^# Total:/ { total = $3 + 0 }
  /^# Max Latencies:/ { max = $4 + 0 }
  /^# Histogram Overflows:/ { over = $4 + 0 }
  END {
    # Wake-ups later than the histogram (overflows) rank above every bucket.
    n = total + over
    r50 = int(0.50 * n); if (r50 < 0.50 * n) r50++
    r99 = int(0.99 * n); if (r99 < 0.99 * n) r99++
    p50 = "null"; p99 = "null"; cum = 0
    for (i = 1; i <= k; i++) {
      cum += c[order[i]]
      if (p50 == "null" && cum >= r50) p50 = order[i]
      if (p99 == "null" && cum >= r99) p99 = order[i]
    }
    print total, p50, p99, max, over
  }' "$tmp/hist")
# cyclictest's own count of wake-ups (its JSON summary) must agree with the histogram.
loops="$(grep -o '"cycles": *[0-9]*' "$tmp/json" | grep -o '[0-9]*$' | head -n 1)"
if [ -z "$loops" ] || [ "$loops" = 0 ] || [ $((total + overflows)) != "$loops" ]; then
  cat "$tmp/log" >&2
  echo "$me: FAILED: histogram holds $total wake-ups + $overflows overflows, cyclictest counted '${loops}'" >&2
  exit 1
fi

in_vm=false
[ "${SPINHOLD_HIL_VM:-}" = 1 ] && in_vm=true
mkdir -p "$(dirname "$out")"
cat >"$out" <<EOF
{
  "what": "cyclictest",
  "interval_us": $interval_us,
  "command": "${cmd[*]}",
  "kernel": "$(uname -r)",
  "in_vm": $in_vm,
  "cpus": $(nproc),
  "wakeups": $((total + overflows)),
  "p50_us": $p50,
  "p99_us": $p99,
  "max_us": $max,
  "over_${hist_us}_us": $overflows
}
EOF
echo "cyclictest baseline ($seconds s, $interval_us us period, SCHED_FIFO 80): $((total + overflows)) wake-ups, latency p50 ${p50/null/>$hist_us} us, p99 ${p99/null/>$hist_us} us, max $max us -> $out"
