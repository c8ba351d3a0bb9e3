#!/bin/sh
# HIL-13: the target's side of closed_loop_target.sh, in the target's VM (POSIX sh: it runs
# under that VM's busybox). Waits for the arguments remote_fsw.sh leaves in the exchange
# directory, starts the target's spinhold-fsw with them on vcan0, waits for its socket, then
# joins vcan0 to the simulator's VM through can_link until the simulator's side ends the link.
# Then stops spinhold-fsw with SIGTERM and writes its exit status to EXCHANGE/fsw.rc (its
# output is in EXCHANGE/fsw.log).
# Usage: fsw_side.sh SPINHOLD_FSW CAN_LINK EXCHANGE. Exit: 0 both programs ended cleanly; 1 not.
me="fsw-side"
fsw="$1"; link="$2"; x="$3"
fail() { echo "$me: FAILED: $*" >&2; [ -f "$x/fsw.rc" ] || echo 1 >"$x/fsw.rc"; exit 1; }
dev=""
for p in /sys/class/virtio-ports/*; do
  [ "$(cat "$p/name" 2>/dev/null)" = spinhold.link ] && dev="/dev/${p##*/}"
done
[ -n "$dev" ] || fail "no virtio-serial port spinhold.link in this VM"
i=0
while [ ! -f "$x/fsw.args" ]; do
  i=$((i + 1)); [ "$i" -le 3000 ] || fail "no arguments from the simulator's VM in 300 s"
  sleep 0.1
done
echo "$me: $(uname -m) $(uname -r): $fsw $(tr '\n' ' ' <"$x/fsw.args")"
# The arguments, one a line, become the positional parameters (none holds a newline).
set --
while IFS= read -r a; do set -- "$@" "$a"; done <"$x/fsw.args"
"$fsw" "$@" >"$x/fsw.log" 2>&1 &
pid=$!
# Listening once its receive filters are registered on the interface.
iface="$2"
i=0
until grep -q "^ *$iface " /proc/net/can/rcvlist_sff 2>/dev/null; do
  kill -0 "$pid" 2>/dev/null || { cat "$x/fsw.log" >&2; fail "spinhold-fsw ended at start"; }
  i=$((i + 1)); [ "$i" -le 600 ] || fail "spinhold-fsw opened no socket on $iface in 60 s"
  sleep 0.1
done
"$link" "$iface" "$dev"; lrc=$?
kill -TERM "$pid" 2>/dev/null
wait "$pid"; rc=$?
echo "$rc" >"$x/fsw.rc"
echo "$me: spinhold-fsw exited with $rc, can_link with $lrc"
[ "$rc" = 0 ] && [ "$lrc" = 0 ]
