#!/usr/bin/env bash
# HIL: the reference scenario closed loop as two processes, spinhold-fsw and spinhold sim, over
# real SocketCAN (docs/sdd/sim.md SIM-15, docs/hil.md). Asserts behaviour; timing figures are
# printed and written to JSON, never asserted.
#
# Usage: closed_loop.sh lockstep SPINHOLD SPINHOLD_FSW SCENARIO FSW_CONFIG OUT_DIR
#                       [ECHO_JSON [THREAD_ECHO_JSON]]
#        closed_loop.sh realtime SPINHOLD SPINHOLD_FSW SCENARIO FSW_CONFIG OUT_DIR [CYCLICTEST_JSON
#                       [CYCLICTEST_TASK_PERIOD_JSON]]
#   lockstep  full reference extraction (or its first SPINHOLD_HIL_DURATION s) in lockstep over
#             CAN; must meet peak |w - w_ref|/|w0| <= 1e-3, equal the --inproc run bit for bit
#             (CSV and bus log), replay bit for bit, and its log must play back through canplayer; tick-to-command round trip beside
#             the bare echo round trips of ECHO_JSON (echo in a second process: the same
#             topology, the baseline) and THREAD_ECHO_JSON (echo thread), when present. As
#             root the simulator runs at SCHED_FIFO (--rt-priority), spinhold-fsw does not:
#             on the VM's one CPU the simulator then reads the command when it is written,
#             as a rig with its own CPU would, not when the FSW next blocks
#   realtime  60 s simulated (15 s standby + 45 s extraction) at --speed 1 with spinhold-fsw free-running; must complete with
#             every FSW release accounted for (a command received, or a reported overrun);
#             command-arrival jitter (arrival stamped by the kernel at the simulator's
#             socket) beside the cyclictest baseline of CYCLICTEST_JSON. As root spinhold-fsw
#             runs at SCHED_FIFO 80, the baseline's priority
# Exit: 0 pass; 1 fail; 77 skipped (no CAN here and SPINHOLD_HIL_REQUIRE_CAN not set); 2 usage.
set -euo pipefail
me="hil-sim"
[ $# -ge 6 ] || { echo "usage: $me lockstep|realtime SPINHOLD SPINHOLD_FSW SCENARIO FSW_CONFIG OUT_DIR [JSON]" >&2; exit 2; }
mode="$1"; spinhold="$2"; fsw="$3"; scenario="$4"; cfg="$5"; out="$6"; baseline="${7:-}"
baseline2="${8:-}"  # lockstep: the thread echo; realtime: cyclictest at the task's period
iface="${SPINHOLD_CAN_IFACE:-vcan0}"   # the same variable as the C++ HIL tests
fail() { echo "$me: FAILED: $*" >&2; exit 1; }

# No CAN here: skip with the reason, unless this run promised CAN (the VM, CI).
if [ ! -e "/sys/class/net/$iface" ]; then
  why="no CAN interface $iface on this host (run through test/hil/vm/run-in-vm.sh, docs/hil.md)"
  [ "${SPINHOLD_HIL_REQUIRE_CAN:-0}" = 1 ] && fail "SPINHOLD_HIL_REQUIRE_CAN=1 but $why"
  echo "$me: SKIPPED: $why"
  exit 77
fi

# summary.json value of "key" (first occurrence; numbers only).
json_num() { awk -v k="\"$2\":" '$1 == k { gsub(/,$/, "", $2); print $2; exit }' "$1"; }
json_in() {  # value of key $3 inside the object named $2
  awk -v o="\"$2\":" -v k="\"$3\":" '$1 == o { inside = 1 } inside && $1 == k { gsub(/,$/, "", $2); print $2; exit }' "$1"
}

# {"p50": .., "p99": .., "max": ..} of a figures file with p50_us, p99_us, max_us (an echo or
# cyclictest baseline), or null.
json_stats() {
  [ -n "$1" ] && [ -f "$1" ] || { echo null; return; }
  awk -F'[:,]' '/"p50_us"/ { gsub(/ /, "", $2); a = $2 } /"p99_us"/ { gsub(/ /, "", $2); b = $2 }
                /"max_us"/ { gsub(/ /, "", $2); c = $2 }
                END { printf "{\"p50\": %s, \"p99\": %s, \"max\": %s}", a, b, c }' "$1"
}

fsw_pid=""
cleanup() { [ -z "$fsw_pid" ] || kill "$fsw_pid" 2>/dev/null || true; }
trap cleanup EXIT
start_fsw() {
  "$fsw" --can "$iface" --config "$cfg" "$@" >"$out/fsw.log" 2>&1 &
  fsw_pid=$!
  sleep 0.3
  kill -0 "$fsw_pid" 2>/dev/null || { cat "$out/fsw.log" >&2; fail "spinhold-fsw did not start"; }
  # A flight task in another VM (test/hil/target/remote_fsw.sh) is listening once this exists.
  if [ -n "${SPINHOLD_HIL_FSW_READY:-}" ]; then
    for _ in $(seq 3000); do
      [ -e "$SPINHOLD_HIL_FSW_READY" ] && return
      kill -0 "$fsw_pid" 2>/dev/null || { cat "$out/fsw.log" >&2; fail "the remote spinhold-fsw did not start"; }
      sleep 0.1
    done
    fail "the remote spinhold-fsw was not linked within 300 s"
  fi
}
# SIGTERM: spinhold-fsw ends after the cycle in progress and exits 0 (writing its timing log).
stop_fsw() {
  kill "$fsw_pid" 2>/dev/null || true
  local rc=0
  wait "$fsw_pid" 2>/dev/null || rc=$?
  fsw_pid=""
  [ "$rc" = 0 ] || { cat "$out/fsw.log" >&2; fail "spinhold-fsw did not stop cleanly on SIGTERM (exit $rc)"; }
}

# Lockstep: the scenario's first SPINHOLD_HIL_DURATION simulated seconds only, if set.
duration=()
[ -z "${SPINHOLD_HIL_DURATION:-}" ] || duration=(--duration "$SPINHOLD_HIL_DURATION")
case "$mode" in lockstep|realtime) ;; *) echo "$me: unknown mode '$mode' (lockstep or realtime)" >&2; exit 2 ;; esac
mkdir -p "$out"
rm -rf "$out/can" "$out/inproc" "$out/rt"   # only what this script writes there

case "$mode" in
lockstep)
  start_fsw --lockstep
  sim_rt=0
  [ "$(id -u)" = 0 ] && sim_rt=20
  "$spinhold" sim "$scenario" --fsw-config "$cfg" --can "$iface" --lockstep --out "$out/can" \
    --no-plots --timeout-ms 5000 --rt-priority "$sim_rt" "${duration[@]}" || fail "spinhold sim over $iface exited with $?"
  stop_fsw
  "$spinhold" sim "$scenario" --fsw-config "$cfg" --inproc --out "$out/inproc" --no-plots \
    "${duration[@]}" >/dev/null || fail "spinhold sim --inproc exited with $?"

  peak=$(json_in "$out/can/summary.json" rate_error peak_rel)
  peak_torque=$(json_num "$out/can/summary.json" peak_applied_torque_Nm)
  echo "$me: lockstep over $iface: peak |w - w_ref|/|w0| = $peak, peak |torque| = $peak_torque N m"
  awk -v p="$peak" 'BEGIN { exit !(p <= 1e-3) }' || fail "control target missed: peak $peak > 1e-3"
  awk -v p="$peak_torque" 'BEGIN { exit !(p <= 1000) }' || fail "torque beyond 1000 N m: $peak_torque"
  cmp "$out/can/timeseries.csv" "$out/inproc/timeseries.csv" ||
    fail "the trajectory over CAN differs from the in-process one"
  cmp "$out/can/bus.log" "$out/inproc/bus.log" || fail "the bus log over CAN differs from the in-process one"
  echo "$me: CAN and in-process runs identical bit for bit ($(wc -l <"$out/can/timeseries.csv") rows, $(wc -l <"$out/can/bus.log") frames)"
  "$spinhold" replay "$out/can/bus.log" --fsw-config "$cfg" || fail "replay did not reproduce the log"

  # canplayer (can-utils) must accept the log: play its first frames onto the bus and record
  # them with candump; identifiers and payloads must come back unchanged.
  if command -v canplayer >/dev/null && command -v candump >/dev/null; then
    head -n 120 "$out/can/bus.log" >"$out/short.log"
    # candump ends by itself after the 120 frames (-n), however long a busy machine takes to
    # hand them over (a fixed sleep lost the last 44 under load); 60 s is a hang.
    receivers() {  # CAN_RAW receivers bound to the interface (0 if the kernel lists none)
      local n
      n=$(grep -cE "^ +$iface +[0-9A-Fa-f]+ " /proc/net/can/rcvlist_all 2>/dev/null) || true
      echo "${n:-0}"
    }
    before=$(receivers)
    timeout 60 candump -L -n 120 "$iface" >"$out/played.log" &
    dump_pid=$!
    for _ in $(seq 200); do  # until candump's socket is bound: a new receiver on the interface
      [ "$(receivers)" -gt "$before" ] && break
      sleep 0.05
    done
    canplayer -I "$out/short.log" -t -g 2 || { kill "$dump_pid"; fail "canplayer rejected the log"; }
    wait "$dump_pid" || fail "candump did not record the 120 played frames within 60 s"
    diff <(awk '{ print $3 }' "$out/short.log") <(awk '{ print $3 }' "$out/played.log") ||
      fail "canplayer did not play the log as written"
    echo "$me: canplayer played $(wc -l <"$out/short.log") logged frames onto $iface unchanged"
  else
    fail "canplayer/candump missing (Debian package can-utils: toolchain/bootstrap-deps.sh hil)"
  fi

  rtt_p50=$(json_in "$out/can/summary.json" round_trip_us p50)
  rtt_p99=$(json_in "$out/can/summary.json" round_trip_us p99)
  rtt_max=$(json_in "$out/can/summary.json" round_trip_us max)
  p99_of() { [ -n "$1" ] && [ -f "$1" ] && awk -F'[:,]' '/"p99_us"/ { gsub(/ /, "", $2); print $2; exit }' "$1"; }
  ratio_to() { awk -v a="$rtt_p99" -v b="${1:-0}" 'BEGIN { if (b > 0) printf "%.2f", a / b; else print "null" }'; }
  echo_p99=$(p99_of "$baseline" || true)
  thread_p99=$(p99_of "$baseline2" || true)
  ratio=$(ratio_to "$echo_p99")
  thread_ratio=$(ratio_to "$thread_p99")
  echo "$me: tick-to-command round trip p50 $rtt_p50 us, p99 $rtt_p99 us, max $rtt_max us (simulator SCHED_FIFO priority $sim_rt)"
  echo "$me: bare echo p99: two processes ${echo_p99:-n/a} us (ratio $ratio), two threads ${thread_p99:-n/a} us (ratio $thread_ratio)"
  printf '{"iface": "%s", "sim_rt_priority": %s, "round_trip_us": {"p50": %s, "p99": %s, "max": %s}, "echo_process_us": %s, "echo_thread_us": %s, "p99_ratio_to_echo": %s, "p99_ratio_to_thread_echo": %s}\n' \
    "$iface" "$sim_rt" "$rtt_p50" "$rtt_p99" "$rtt_max" "$(json_stats "$baseline")" "$(json_stats "$baseline2")" \
    "$ratio" "$thread_ratio" >"$out/figures.json"
  ;;
realtime)
  # As a flight task: SCHED_FIFO (as root), at the cyclictest baseline's priority, so that the
  # two wake-up latencies compare; the simulator stays at normal priority.
  fsw_rt=0
  [ "$(id -u)" = 0 ] && fsw_rt=80
  start_fsw --rt-priority "$fsw_rt" --timing-log "$out/fsw_timing.txt"
  "$spinhold" sim "$scenario" --fsw-config "$cfg" --can "$iface" --realtime --speed 1 \
    --duration 45 --out "$out/rt" --no-plots || fail "spinhold sim --realtime exited with $?"
  stop_fsw
  s="$out/rt/summary.json"
  cycles=$(json_num "$s" cycles)
  [ "$cycles" = 600 ] || fail "expected 600 simulator cycles, got $cycles"
  received=$(json_num "$s" fsw_commands_received)
  span=$(json_num "$s" fsw_cycle_span)
  overruns=$(json_num "$s" fsw_overruns_during_run)
  lost=$(json_num "$s" frames_lost)
  late=$(json_num "$s" late_events)
  echo "$me: real time 60 s: FSW releases $span, commands received $received, overruns reported $overruns, frames lost $lost, simulator late events $late"
  [ "$received" -gt 0 ] || fail "no torque command received"
  # Every FSW release in the window is either a command we received (or lost on the bus, and
  # counted) or a skipped release that the FSW reported as an overrun.
  unaccounted=$(( span - received - lost ))
  if [ "$unaccounted" -gt 0 ] && [ "$overruns" -eq 0 ]; then
    fail "$unaccounted FSW releases without a command, and no overrun reported"
  fi
  # Cycle-start latency from the FSW's own log (release to start of the cycle, the quantity
  # cyclictest measures), nearest rank like the other figures; and the command latency.
  timing_stats() {  # column -> {"p50": .., "p99": .., "max": ..} in microseconds
    grep -v '^#' "$out/fsw_timing.txt" | awk -v c="$1" '{ print $c / 1000 }' | sort -g |
      awk '{ v[NR] = $1 } END { if (NR == 0) { print "null"; exit }
             r50 = int(0.5 * NR); if (r50 < 0.5 * NR) r50++; r99 = int(0.99 * NR); if (r99 < 0.99 * NR) r99++
             printf "{\"p50\": %s, \"p99\": %s, \"max\": %s}", v[r50], v[r99], v[NR] }'
  }
  logged=$(grep -vc '^#' "$out/fsw_timing.txt" || true)
  [ "$logged" -ge "$span" ] || fail "the FSW's timing log holds $logged cycles, fewer than the $span releases seen"
  start_lat=$(timing_stats 2)
  cmd_lat=$(timing_stats 3)
  echo "$me: FSW cycle-start latency (its own log, $logged cycles): $start_lat us; command latency $cmd_lat us"
  j50=$(json_in "$s" command_arrival_jitter_us p50)
  j99=$(json_in "$s" command_arrival_jitter_us p99)
  jmax=$(json_in "$s" command_arrival_jitter_us max)
  ct_1ms=$(json_stats "$baseline")
  ct_task=$(json_stats "$baseline2")
  echo "$me: cyclictest baseline, same VM run, SCHED_FIFO 80: 1 ms period $ct_1ms us; 100 ms period (the task's) $ct_task us"
  echo "$me: command arrival at the bus (kernel stamp), from the earliest: p50 $j50 us, p99 $j99 us, max $jmax us"
  printf '{"iface": "%s", "fsw_rt_priority": %s, "fsw_start_latency_us": %s, "fsw_command_latency_us": %s, "command_arrival_jitter_us": {"p50": %s, "p99": %s, "max": %s}, "cyclictest_1ms_us": %s, "cyclictest_task_period_us": %s, "overruns": %s, "late_events": %s}\n' \
    "$iface" "$fsw_rt" "$start_lat" "$cmd_lat" "$j50" "$j99" "$jmax" "$ct_1ms" "$ct_task" "$overruns" "$late" >"$out/figures.json"
  ;;
*) echo "$me: unknown mode '$mode' (lockstep or realtime)" >&2; exit 2 ;;
esac
echo "$me: PASSED ($mode)"
