#!/usr/bin/env bash
# HIL-13: stands in for spinhold-fsw in test/hil/sim/closed_loop.sh when the flight task runs in
# another VM (closed_loop_target.sh). Runs in the simulator's VM; takes spinhold-fsw's arguments,
# hands them to fsw_side.sh in the target's VM through the exchange directory both VMs share,
# joins this VM's CAN interface to the target's through can_link and the virtio-serial port
# spinhold.link, and creates $SPINHOLD_HIL_FSW_READY once the link is up (the target's
# spinhold-fsw is listening then). On SIGTERM it ends the link, which stops the target's
# spinhold-fsw the same way (SIGTERM), and exits with that program's exit status. Each call is
# one run (N = 1, 2, ...: EXCHANGE/fsw.args.N, fsw.rc.N, fsw.log.N).
# Environment: SPINHOLD_HIL_EXCHANGE (the shared directory), SPINHOLD_HIL_CAN_LINK (this VM's
# can_link), SPINHOLD_HIL_FSW_READY. Arguments: spinhold-fsw's (--can IFACE first).
set -uo pipefail
me="remote-fsw"
x="${SPINHOLD_HIL_EXCHANGE:?}"; link="${SPINHOLD_HIL_CAN_LINK:?}"; ready="${SPINHOLD_HIL_FSW_READY:?}"
[ "${1:-}" = --can ] && [ -n "${2:-}" ] || { echo "$me: expected --can IFACE first" >&2; exit 2; }
iface="$2"
dev=""
for p in /sys/class/virtio-ports/*; do
  [ "$(cat "$p/name" 2>/dev/null)" = spinhold.link ] && dev="/dev/${p##*/}"
done
[ -n "$dev" ] || { echo "$me: FAILED: no virtio-serial port spinhold.link in this VM" >&2; exit 1; }
# Runs are numbered in the order this VM asks for them; fsw_side.sh serves them in that order.
n=$(( $(cat "$x/runs" 2>/dev/null || echo 0) + 1 ))
echo "$n" >"$x/runs"
printf '%s\n' "$@" >"$x/fsw.args.tmp" && mv "$x/fsw.args.tmp" "$x/fsw.args.$n"

"$link" "$iface" "$dev" "$ready" &
link_pid=$!
stop=0
trap 'stop=1' TERM INT
wait "$link_pid"; lrc=$?
[ "$stop" = 1 ] || { echo "$me: FAILED: can_link ended (exit $lrc) before spinhold-fsw was stopped" >&2; exit 1; }
kill -TERM "$link_pid" 2>/dev/null
wait "$link_pid"; lrc=$?
# The target's side writes spinhold-fsw's exit status once the program has ended.
for _ in $(seq 600); do [ -f "$x/fsw.rc.$n" ] && break; sleep 0.1; done
cat "$x/fsw.log.$n" 2>/dev/null
[ -f "$x/fsw.rc.$n" ] || { echo "$me: FAILED: the target's spinhold-fsw did not report its exit within 60 s" >&2; exit 1; }
[ "$lrc" = 0 ] || { echo "$me: FAILED: can_link exited with $lrc" >&2; exit 1; }
exit "$(cat "$x/fsw.rc.$n")"
