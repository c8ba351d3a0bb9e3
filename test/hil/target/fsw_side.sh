#!/bin/sh
# HIL-13: the target's side of closed_loop_target.sh, in the target's VM (POSIX sh: it runs
# under that VM's busybox). First runs the CAN_RAW probe (HIL-12). Then, for each run N the
# simulator's VM asks for (remote_fsw.sh leaves spinhold-fsw's arguments in EXCHANGE/fsw.args.N),
# starts the target's spinhold-fsw with them on vcan0, waits for its socket, and joins vcan0 to
# the simulator's VM through can_link until the simulator's side ends the link; then stops
# spinhold-fsw with SIGTERM and writes its exit status to EXCHANGE/fsw.rc.N (its output:
# EXCHANGE/fsw.log.N). Ends when EXCHANGE/done appears.
# Usage: fsw_side.sh SPINHOLD_FSW CAN_LINK PROBE EXCHANGE
# Exit: 0 the probe passed and every run's programs ended cleanly; 1 not.
me="fsw-side"
fsw="$1"; link="$2"; probe="$3"; x="$4"
fails=0
dev=""
for p in /sys/class/virtio-ports/*; do
  [ "$(cat "$p/name" 2>/dev/null)" = spinhold.link ] && dev="/dev/${p##*/}"
done
[ -n "$dev" ] || { echo "$me: FAILED: no virtio-serial port spinhold.link in this VM" >&2; exit 1; }
echo "$me: $(uname -m) $(uname -r)"
"$probe" || { echo "$me: FAILED: the CAN_RAW probe" >&2; fails=$((fails + 1)); }

# run N: runs spinhold-fsw with the arguments of EXCHANGE/fsw.args.N; returns 1 on failure.
run() {
  n="$1"
  echo "$me: run $n: $fsw $(tr '\n' ' ' <"$x/fsw.args.$n")"
  # The arguments, one a line, become the positional parameters (none holds a newline).
  set --
  while IFS= read -r a; do set -- "$@" "$a"; done <"$x/fsw.args.$n"
  "$fsw" "$@" >"$x/fsw.log.$n" 2>&1 &
  pid=$!
  # Listening once its receive filters are registered on the interface (--can IFACE first).
  iface="$2"
  i=0
  until grep -q "^ *$iface " /proc/net/can/rcvlist_sff 2>/dev/null; do
    if ! kill -0 "$pid" 2>/dev/null; then
      wait "$pid"; echo "$?" >"$x/fsw.rc.$n"
      echo "$me: FAILED: spinhold-fsw ended at start" >&2; return 1
    fi
    i=$((i + 1))
    if [ "$i" -gt 600 ]; then
      kill -TERM "$pid"; wait "$pid"; echo 1 >"$x/fsw.rc.$n"
      echo "$me: FAILED: spinhold-fsw opened no socket on $iface in 60 s" >&2; return 1
    fi
    sleep 0.1
  done
  "$link" "$iface" "$dev"; lrc=$?
  kill -TERM "$pid" 2>/dev/null
  wait "$pid"; rc=$?
  echo "$rc" >"$x/fsw.rc.$n"
  echo "$me: run $n: spinhold-fsw exited with $rc, can_link with $lrc"
  [ "$rc" = 0 ] && [ "$lrc" = 0 ]
}

n=1
while :; do
  i=0
  while [ ! -f "$x/fsw.args.$n" ] && [ ! -f "$x/done" ]; do
    i=$((i + 1))
    [ "$i" -le 6000 ] || { echo "$me: FAILED: nothing from the simulator's VM in 600 s" >&2; exit 1; }
    sleep 0.1
  done
  [ -f "$x/fsw.args.$n" ] || break
  run "$n" || fails=$((fails + 1))
  n=$((n + 1))
done
echo "$me: $((n - 1)) run(s), $fails failure(s)"
[ "$fails" = 0 ]
