#!/bin/busybox sh
# /init of the spinhold HIL VM (PID 1 in the initramfs; see docs/hil.md and run-in-vm.sh).
# Loads CAN and 9p support, creates vcan0, mounts the host root read-only under a tmpfs
# overlay plus the read-write shares, chroots, runs the job and reports its exit status on the
# virtio-serial port spinhold.result, or else the second serial port (ttyS1), as
# "spinhold-exit=N". Then powers off. With spinhold.foreign=1 (a guest whose architecture is not
# the host root's: --arch aarch64) the job runs under this busybox, installed in /.spinhold/bin.
/bin/busybox mkdir -p /bin /dev /proc /sys /lower /upper /newroot
/bin/busybox --install -s /bin
mount -t devtmpfs dev /dev
exec </dev/console >/dev/console 2>&1
mount -t proc proc /proc
mount -t sysfs sys /sys

# 125: the VM itself failed (as env(1) and friends use it), not the command.
result=/dev/ttyS1
finish() {
  echo "spinhold-exit=$1" >"$result"
  sync
  poweroff -f
}
fail() {
  echo "spinhold-vm: FAILED: $*"
  finish 125
}

for m in $(cat /modules.list); do
  insmod "/lib/modules/$m.ko" || fail "insmod $m"
done

for p in /sys/class/virtio-ports/*; do
  [ "$(cat "$p/name" 2>/dev/null)" = spinhold.result ] && result="/dev/${p##*/}"
done

ip link add dev vcan0 type vcan || fail "cannot create vcan0"
ip link set dev vcan0 mtu 72 || fail "cannot set vcan0 MTU 72 (CAN FD)"
ip link set dev vcan0 up || fail "cannot bring vcan0 up"

job=
foreign=0
for arg in $(cat /proc/cmdline); do
  case "$arg" in
    spinhold.job=*) job="${arg#spinhold.job=}" ;;
    spinhold.foreign=1) foreign=1 ;;
  esac
done
[ -n "$job" ] || fail "no spinhold.job= on the kernel command line"

mount -t 9p -o trans=virtio,version=9p2000.L,msize=512000,ro hostroot /lower \
  || fail "cannot mount the host root over 9p"
mount -t tmpfs -o mode=0755 upper /upper || fail "cannot mount the tmpfs overlay"
mkdir -p /upper/data /upper/work
mount -t overlay -o lowerdir=/lower,upperdir=/upper/data,workdir=/upper/work overlay /newroot \
  || fail "cannot mount the overlay"
mount -t proc proc /newroot/proc
mount -t sysfs sys /newroot/sys
mount -t devtmpfs dev /newroot/dev
mkdir -p /newroot/dev/pts /newroot/dev/shm
mount -t devpts devpts /newroot/dev/pts
mount -t tmpfs -o mode=1777 shm /newroot/dev/shm
# devtmpfs has no /dev/fd: bash's process substitution and /dev/stdin need these.
ln -sf /proc/self/fd /newroot/dev/fd
ln -sf /proc/self/fd/0 /newroot/dev/stdin
ln -sf /proc/self/fd/1 /newroot/dev/stdout
ln -sf /proc/self/fd/2 /newroot/dev/stderr
mount -t tmpfs -o mode=0755 run /newroot/run

[ -f "/newroot$job/run.sh" ] || fail "job $job/run.sh not visible through the host root"
i=0
while read -r dir; do
  [ -n "$dir" ] || continue
  mount -t 9p -o trans=virtio,version=9p2000.L,msize=512000 "share$i" "/newroot$dir" \
    || fail "cannot mount share $i at $dir"
  i=$((i + 1))
done <"/newroot$job/shares"

out=/dev/null
err=/dev/null
for p in /sys/class/virtio-ports/*; do
  case "$(cat "$p/name")" in
    spinhold.out) out="/dev/${p##*/}" ;;
    spinhold.err) err="/dev/${p##*/}" ;;
  esac
done
[ "$out" != /dev/null ] && [ "$err" != /dev/null ] || fail "virtio-serial ports not found"

shell=/bin/sh
if [ "$foreign" = 1 ]; then
  mkdir -p /newroot/.spinhold/bin
  cp /bin/busybox /newroot/.spinhold/bin/busybox || fail "cannot install busybox in the guest root"
  chroot /newroot /.spinhold/bin/busybox --install -s /.spinhold/bin || fail "busybox --install"
  # The cross builds' dynamically linked programs ask for their loader under /lib; the host
  # root keeps it in /usr/<triple>/lib (LD_LIBRARY_PATH, set by run-in-vm.sh, finds the rest).
  for l in aarch64-linux-gnu/lib/ld-linux-aarch64.so.1 arm-linux-gnueabihf/lib/ld-linux-armhf.so.3; do
    [ -e "/newroot/usr/$l" ] && ln -sf "/usr/$l" "/newroot/lib/${l##*/}"
  done
  shell=/.spinhold/bin/sh
fi
chroot /newroot "$shell" "$job/run.sh" </dev/null >"$out" 2>"$err"
rc=$?
sync
finish "$rc"
