#!/usr/bin/env bash
# Runs a command where real SocketCAN (vcan0, CAN FD MTU 72) exists: directly when the host
# has vcan0 (or can create it), else inside a throw-away QEMU VM (TCG) booted from Debian's
# stock kernel, with the host's root read-only (tmpfs overlay on top) and the --share
# directories read-write at the same paths. The command's stdout/stderr come out on
# stdout/stderr, its exit status is this script's exit status. See docs/hil.md (HIL-01..).
#
# Usage: run-in-vm.sh [options] -- COMMAND [ARGS...]
#   --arch ARCH        x86_64 (default; the host build's programs, the host's root as the
#                      guest's) or aarch64 (qemu-system-aarch64 -M virt, Debian's arm64
#                      kernel: the cross builds' aarch64 and armhf programs run natively, the
#                      host root's /usr/<triple> serving their shared libraries; the command
#                      runs under the arm64 busybox, whose applets come first on PATH)
#   --link SOCKET,server|client  join a virtio-serial port named spinhold.link to the Unix
#                      socket SOCKET, listening (server) or connecting (client): two VMs started
#                      with the same SOCKET share a byte stream (test/hil/target/can_link.cpp)
#   --share DIR        share DIR read-write at the same path (repeatable); results written
#                      anywhere else are lost with the VM
#   --env NAME=VALUE   set NAME in the command's environment (repeatable); --env NAME passes
#                      the caller's value. The guest starts from an explicit environment:
#                      PATH, HOME, LANG, TERM=dumb, NO_COLOR=1, CI (if set), SPINHOLD_HIL_VM=1,
#                      SPINHOLD_HIL_REQUIRE_CAN=1 (also set in a direct run: no CAN = failure)
#   --vm               always use the VM, even when the host has vcan0
#   --timeout SECONDS  kill the VM after this long (default 600); exit status 124
#   --smp N            virtual CPUs (default 1: lowest latency); --mem MIB (default 512)
#   --verbose          show the guest's console (kernel messages) and timings
#   --prepare          only fetch the kernel and build the initramfs (cached), then exit
# Exit status: the command's; 124 timeout; 125 the harness or VM failed; 2 bad usage.
# Environment: SPINHOLD_VM_CACHE (default /var/cache/spinhold-vm, or ~/.cache/spinhold-vm
# when that is not writable) holds the unpacked kernel and the initramfs between runs;
# SPINHOLD_VM_APPEND adds guest kernel parameters (experiments).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
me="run-in-vm"

# Modules the guest loads (their dependencies are added in order from modinfo).
modules=(virtio_pci virtio_console 9pnet_virtio 9p overlay can can-raw vcan)

die() { echo "$me: FAILED: $*" >&2; exit 125; }
usage() { sed -n '2,/^set -euo/{/^#/s/^# \{0,1\}//p}' "${BASH_SOURCE[0]}"; }
bad_usage() { echo "$me: $*" >&2; echo "usage: $me [options] -- COMMAND [ARGS...] (--help)" >&2; exit 2; }
say() { [ "$verbose" = 0 ] || echo "$me: $*" >&2; }
now() { date +%s.%N; }
elapsed() { awk -v a="$1" -v b="$(now)" 'BEGIN { printf "%.1f", b - a }'; }

shares=(); envs=(); arch=x86_64; link=""; force_vm=0; timeout_s=600; smp=1; mem=512; verbose=0; prepare_only=0
while [ $# -gt 0 ]; do
  case "$1" in
    --share) [ $# -ge 2 ] || bad_usage "--share needs a directory"
             [ -d "$2" ] || bad_usage "--share $2: not a directory"
             shares+=("$(cd "$2" && pwd -P)"); shift 2 ;;
    --env) [ $# -ge 2 ] || bad_usage "--env needs NAME=VALUE or NAME"
           name="${2%%=*}"
           [[ "$name" =~ ^[A-Za-z_][A-Za-z0-9_]*$ ]] || bad_usage "--env $2: bad variable name"
           if [[ "$2" == *=* ]]; then envs+=("$2")
           elif [ -n "${!name+x}" ]; then envs+=("$name=${!name}"); fi
           shift 2 ;;
    --arch) case "${2:-}" in x86_64|aarch64) arch="$2" ;; *) bad_usage "--arch needs x86_64 or aarch64" ;; esac
            shift 2 ;;
    --link) [[ "${2:-}" =~ ^[A-Za-z0-9/._-]+,(server|client)$ ]] \
              || bad_usage "--link needs SOCKET,server or SOCKET,client (SOCKET without commas or spaces)"
            link="$2"; shift 2 ;;
    --vm) force_vm=1; shift ;;
    --timeout) [[ "${2:-}" =~ ^[1-9][0-9]*$ ]] || bad_usage "--timeout needs whole seconds > 0"
               timeout_s="$2"; shift 2 ;;
    --smp) [[ "${2:-}" =~ ^[1-9][0-9]*$ ]] || bad_usage "--smp needs a CPU count > 0"
           smp="$2"; shift 2 ;;
    --mem) [[ "${2:-}" =~ ^[1-9][0-9]*$ ]] || bad_usage "--mem needs MiB > 0"
           mem="$2"; shift 2 ;;
    --verbose) verbose=1; shift ;;
    --prepare) prepare_only=1; shift ;;
    -h|--help) usage; exit 0 ;;
    --) shift; break ;;
    *) bad_usage "unknown option '$1' (the command goes after --)" ;;
  esac
done
[ "$prepare_only" = 1 ] || [ $# -gt 0 ] || bad_usage "no command given after --"
[ -n "${CI+x}" ] && envs=("CI=$CI" "${envs[@]}")
# A guest of another architecture, or one joined to another VM, is always a VM.
[ "$arch" = "$(uname -m)" ] && [ -z "$link" ] || force_vm=1
case "$arch" in
  x86_64) qemu=qemu-system-x86_64; qemu_pkg=qemu-system-x86; debarch=amd64 ;;
  aarch64) qemu=qemu-system-aarch64; qemu_pkg=qemu-system-arm; debarch=arm64 ;;
esac

# ---- Direct run where the host kernel has CAN -------------------------------------------
host_vcan0() {
  if [ ! -d /sys/class/net/vcan0 ]; then
    command -v ip >/dev/null || return 1
    modprobe vcan >/dev/null 2>&1 || true
    ip link add dev vcan0 type vcan >/dev/null 2>&1 || return 1
    ip link set dev vcan0 mtu 72 >/dev/null 2>&1 || true
  fi
  ip link set dev vcan0 up >/dev/null 2>&1 || grep -q up /sys/class/net/vcan0/operstate
}
if [ "$force_vm" = 0 ] && [ "$prepare_only" = 0 ] && host_vcan0; then
  echo "$me: the host has vcan0: running directly, no VM" >&2
  export SPINHOLD_HIL_REQUIRE_CAN=1
  for e in "${envs[@]}"; do export "${e?}"; done
  exec "$@"
fi

# ---- Prerequisites: all missing ones are reported at once, as a failure -----------------
missing=()
for tool in "$qemu:$qemu_pkg" busybox:busybox-static cpio:cpio \
            modinfo:kmod xz:xz-utils apt-get:apt dpkg:dpkg dpkg-deb:dpkg timeout:coreutils \
            flock:util-linux readelf:binutils; do
  command -v "${tool%%:*}" >/dev/null || missing+=("${tool%%:*} (Debian package ${tool#*:})")
done
busybox_bin="$(command -v busybox || true)"
if [ "$arch" = x86_64 ] && [ -n "$busybox_bin" ] && LC_ALL=C readelf -l "$busybox_bin" 2>/dev/null | grep -q INTERP; then
  missing+=("a static busybox ($busybox_bin is dynamic: install busybox-static)")
fi
[ ${#missing[@]} -eq 0 ] || die "the HIL VM needs: $(printf "%s; " "${missing[@]}")run: toolchain/bootstrap-deps.sh hil"

# ---- Cache: kernel (per version) and initramfs (per input hash), under a lock ------------
cache="${SPINHOLD_VM_CACHE:-/var/cache/spinhold-vm}"
if ! mkdir -p "$cache" 2>/dev/null || [ ! -w "$cache" ]; then
  [ -z "${SPINHOLD_VM_CACHE:-}" ] || die "cache directory $cache is not writable"
  cache="${XDG_CACHE_HOME:-$HOME/.cache}/spinhold-vm"
  mkdir -p "$cache" || die "cannot create cache directory $cache"
fi
exec 9>"$cache/.lock"
flock 9

# Prints "PACKAGE VERSION" of KIND for $debarch: kernel, the image linux-image-$debarch currently
# points to (the package apt-get download would fetch); busybox, busybox-static's candidate.
# apt-cache takes a second to read the package lists, so the answer is kept until the lists
# change (apt-get update).
resolve() {
  local kind="$1" file="$cache/resolved-$1-$debarch" stamp answer
  stamp="$(stat -c '%n %Y %s' /var/lib/apt/lists/*Packages* 2>/dev/null | sha256sum | cut -c1-16)"
  if [ -f "$file" ] && [ "$(cut -d' ' -f1 "$file")" = "$stamp" ]; then
    cut -d' ' -f2- "$file"; return
  fi
  case "$kind" in
    kernel) answer="$(LC_ALL=C apt-cache show --no-all-versions "linux-image-$debarch:$debarch" 2>/dev/null \
              | sed -n 's/^Depends: *\(linux-image-[^ ,]*\) *(= *\([^)]*\)).*/\1 \2/p' | head -n 1)" ;;
    busybox) answer="$(LC_ALL=C apt-cache show --no-all-versions "busybox-static:$debarch" 2>/dev/null \
               | sed -n 's/^Version: *\(.*\)/busybox-static \1/p' | head -n 1)" ;;
  esac
  [ -z "$answer" ] || echo "$stamp $answer" >"$file"
  echo "$answer"
}
apt_update() {
  [ "$(id -u)" = 0 ] || return 1
  echo "$me: apt-get update (resolving linux-image-$debarch)" >&2
  rm -f "$cache"/resolved-*
  apt-get update -q >/dev/null 2>&1
}
# Downloads PKG:$debarch VERSION and unpacks it into $cache/SUB/PKG_VERSION/root (once).
fetch_deb() {
  local pkg="$1" ver="$2" dir="$cache/$3/${1}_${2}" tmp deb
  [ -f "$dir/.complete" ] && return 0
  echo "$me: fetching $pkg:$debarch $ver (once per version) into $cache" >&2
  tmp="$(mktemp -d "$cache/fetch.tmp.XXXXXX")"
  if ! (cd "$tmp" && apt-get download -q "$pkg:$debarch=$ver" >/dev/null 2>&1); then
    rm -rf "$tmp"; return 1
  fi
  deb="$(ls "$tmp"/*.deb)"
  dpkg -x "$deb" "$tmp/root" || { rm -rf "$tmp"; return 1; }
  rm -rf "$deb" "$tmp/root/usr/share"
  if [ "$3" = kernel ] && [ "$arch" = x86_64 ]; then
    extract_vmlinux "$tmp/root/boot/vmlinuz-${pkg#linux-image-}" "$tmp/vmlinux" || true
  fi
  chmod 0755 "$tmp"; touch "$tmp/.complete"
  rm -rf "$dir"; mkdir -p "$cache/$3"; mv "$tmp" "$dir"
}
# Sets got to the cached, unpacked package of KIND (resolved and fetched as needed) under
# $cache/SUB; a stale answer (the version left the archive) is retried after apt-get update;
# offline, the newest cached copy matching GLOB is used with a warning.
obtain() {
  local kind="$1" sub="$2" glob="$3" pkg ver
  got=""
  read -r pkg ver <<<"$(resolve "$kind")" || true
  if [ -z "${pkg:-}" ]; then apt_update || true; read -r pkg ver <<<"$(resolve "$kind")" || true; fi
  if [ -n "${pkg:-}" ]; then
    if fetch_deb "$pkg" "$ver" "$sub" || { apt_update && read -r pkg ver <<<"$(resolve "$kind")" \
                                          && fetch_deb "$pkg" "$ver" "$sub"; }; then
      got="$cache/$sub/${pkg}_${ver}"
      return
    fi
  fi
  got="$(ls -d "$cache/$sub"/$glob/ 2>/dev/null | sort -V | tail -n 1 || true)"
  got="${got%/}"
  [ -n "$got" ] && [ -f "$got/.complete" ] \
    || die "cannot resolve or download Debian's $kind for $debarch (apt sources, network? for arm64: dpkg --add-architecture arm64, see toolchain/bootstrap-deps.sh) and none is cached in $cache"
  echo "$me: WARNING: the $kind for $debarch could not be resolved or downloaded; using cached $(basename "$got")" >&2
}
# The bzImage carries the kernel as a compressed ELF; the uncompressed ELF boots through PVH,
# skipping SeaBIOS and the in-guest decompression (about half the boot time under TCG).
extract_vmlinux() {
  local img="$1" out="$2" off magic unpack
  for magic in $'\xfd7zXZ:xz -dc' $'\x1f\x8b\x08:gzip -dc' $'\x28\xb5\x2f\xfd:zstd -dc'; do
    unpack="${magic#*:}"; command -v "${unpack%% *}" >/dev/null || continue
    for off in $(LC_ALL=C grep -abo "${magic%%:*}" "$img" | cut -d: -f1); do
      tail -c "+$((off + 1))" "$img" | $unpack >"$out" 2>/dev/null || true
      if [ "$(head -c 4 "$out" | od -An -c | tr -d ' ')" = '177ELF' ] \
         && LC_ALL=C readelf -n "$out" 2>/dev/null | grep -q 'Xen.*0x00000012'; then
        return 0
      fi
    done
  done
  rm -f "$out"; return 1
}

prepare_start="$(now)"
obtain kernel kernel "linux-image-*-${debarch}_*"
kdir="$got"
if [ "$arch" != x86_64 ]; then
  obtain busybox "busybox-$debarch" "*"
  bbdir="$got"; busybox_bin="$bbdir/root/bin/busybox"
  [ -x "$busybox_bin" ] || die "no bin/busybox in $bbdir (delete it and run again)"
fi
krel="$(basename "$kdir")"; krel="${krel%%_*}"; krel="${krel#linux-image-}"
moddir="$kdir/root/lib/modules/$krel"
[ -d "$moddir" ] || die "kernel modules missing in $kdir (delete it and run again)"
if [ -f "$kdir/vmlinux" ]; then kernel="$kdir/vmlinux"; else kernel="$kdir/root/boot/vmlinuz-$krel"; fi

# The initramfs depends on the kernel, init.sh, busybox and the module list only.
key="$( { echo "$(basename "$kdir") ${modules[*]}"; sha256sum <"$here/init.sh"; sha256sum <"$busybox_bin"; } \
        | sha256sum | cut -c1-16)"
initrd="$cache/initramfs-$key.cpio"
if [ ! -f "$initrd" ]; then
  # Modules in load order: each after its dependencies (modinfo -F depends), none twice.
  declare -A modpath=() seen=()
  while IFS= read -r f; do
    n="${f##*/}"; n="${n%%.ko*}"; modpath["${n//-/_}"]="$f"
  done < <(find "$moddir/kernel" -name '*.ko' -o -name '*.ko.xz' -o -name '*.ko.zst' -o -name '*.ko.gz')
  order=()
  add_module() {
    local name="${1//-/_}" dep
    [ -z "${seen[$name]:-}" ] || return 0
    seen[$name]=1
    [ -n "${modpath[$name]:-}" ] || die "module $1 not found in $moddir"
    for dep in $(modinfo -F depends "${modpath[$name]}" | tr ',' ' '); do add_module "$dep"; done
    order+=("$name")
  }
  for m in "${modules[@]}"; do add_module "$m"; done
  say "building initramfs $initrd (${order[*]})"
  stage="$(mktemp -d "$cache/initramfs.tmp.XXXXXX")"
  mkdir -p "$stage/bin" "$stage/lib/modules"
  install -m 0755 "$here/init.sh" "$stage/init"
  install -m 0755 "$busybox_bin" "$stage/bin/busybox"
  for m in "${order[@]}"; do
    f="${modpath[$m]}"
    case "$f" in
      *.ko.xz) xz -dc "$f" ;; *.ko.gz) gzip -dc "$f" ;;
      *.ko.zst) command -v zstd >/dev/null || die "module $f is zstd-compressed: install zstd"
                zstd -dc "$f" ;;
      *) cat "$f" ;;
    esac >"$stage/lib/modules/$m.ko" || die "cannot unpack module $f"
    echo "$m" >>"$stage/modules.list"
  done
  # Uncompressed: decompressing in the emulated CPU costs more than copying the bytes.
  (cd "$stage" && find . -print0 | LC_ALL=C sort -z | cpio -o -H newc -0 -R 0:0 --quiet) \
    >"$initrd.tmp" || die "cpio failed"
  mv "$initrd.tmp" "$initrd"
  rm -rf "$stage"
fi
# Other checkouts (other init.sh versions) may use other images at the same time: prune only
# what no run has used for a day.
touch "$initrd" "$kdir/.complete" ${bbdir:+"$bbdir/.complete"}
find "$cache" -maxdepth 1 -name 'initramfs-*.cpio' -mtime +0 -delete
unpacked=("$cache/kernel")
for d in "$cache"/busybox-*; do [ -d "$d" ] && unpacked+=("$d"); done
find "${unpacked[@]}" -mindepth 2 -maxdepth 2 -name .complete -mtime +0 -printf '%h\0' \
  | xargs -0 -r rm -rf
flock -u 9
say "kernel $krel ($(basename "$kernel")), initramfs $(basename "$initrd"), ready in $(elapsed "$prepare_start") s"
if [ "$prepare_only" = 1 ]; then echo "$kernel $initrd"; exit 0; fi

# ---- The run ---------------------------------------------------------------------------
run="$(mktemp -d "${TMPDIR:-/tmp}/spinhold-vm.XXXXXX")"
run="$(cd "$run" && pwd -P)"
[[ "$run" =~ ^[A-Za-z0-9/._-]+$ ]] || { rm -rf "$run"; die "temporary directory '$run' has characters the kernel command line cannot carry"; }
qpid=""
cleanup() {
  if [ -n "$qpid" ]; then kill "$qpid" 2>/dev/null || true; wait "$qpid" 2>/dev/null || true; fi
  rm -rf "$run"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

quote() { printf "'%s' " "${1//\'/\'\\\'\'}"; }
path=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin
guest_env=()
env_bin=/usr/bin/env
if [ "$arch" != x86_64 ]; then
  # The host root's programs cannot run here: init.sh installs the guest's busybox applets in
  # /.spinhold/bin, and links the cross loaders to where the cross builds' programs look.
  path="/.spinhold/bin:$path"; env_bin=/.spinhold/bin/env
  guest_env=(LD_LIBRARY_PATH=/usr/aarch64-linux-gnu/lib:/usr/arm-linux-gnueabihf/lib)
fi
{
  echo "cd $(quote "$(pwd -P)") || exit 125"
  printf 'exec %s -i ' "$env_bin"
  for e in PATH="$path" HOME=/root \
           LANG=C.UTF-8 TERM=dumb NO_COLOR=1 GTEST_COLOR=no SPINHOLD_HIL_VM=1 SPINHOLD_HIL_ARCH="$arch" \
           SPINHOLD_HIL_REQUIRE_CAN=1 ${guest_env[@]+"${guest_env[@]}"} "${envs[@]}"; do
    quote "$e"
  done
  for a in "$@"; do quote "$a"; done
  echo
} >"$run/run.sh"
printf '%s\n' "${shares[@]}" >"$run/shares"
: >"$run/out"; : >"$run/err"; : >"$run/result"; : >"$run/console"

# A throw-away test VM needs no hardening: every emulated instruction counts under TCG
# (measured: echo round-trip median ~20 % lower, less QEMU CPU time per run).
guest_tuning="mitigations=off init_on_alloc=0 lsm=capability audit=0"
case "$arch" in
  x86_64) machine=(-cpu max); console=ttyS0
          result=(-serial "file:$run/result") ;;
  # cortex-a57: ARMv8.0-A like the cross build's -march=armv8-a, with AArch32 at EL0 (armhf).
  # The virt board has one UART: the exit status goes through a virtio-serial port.
  aarch64) machine=(-M virt -cpu cortex-a57); console=ttyAMA0
           result=(-chardev "file,id=result,path=$run/result" -device virtserialport,chardev=result,name=spinhold.result) ;;
esac
args=(-nodefaults -no-user-config -display none -no-reboot -accel tcg "${machine[@]}"
      -m "$mem" -smp "$smp" -kernel "$kernel" -initrd "$initrd"
      -append "console=$console $([ "$verbose" = 1 ] || echo quiet) panic=-1 $guest_tuning ${SPINHOLD_VM_APPEND:-} spinhold.job=$run$([ "$arch" = x86_64 ] || echo " spinhold.foreign=1")"
      -serial "file:$run/console"
      -device virtio-serial-pci "${result[@]}"
      -chardev "file,id=out,path=$run/out" -device virtserialport,chardev=out,name=spinhold.out
      -chardev "file,id=err,path=$run/err" -device virtserialport,chardev=err,name=spinhold.err
      -fsdev local,id=hostroot,path=/,security_model=none,readonly=on,multidevs=remap
      -device virtio-9p-pci,fsdev=hostroot,mount_tag=hostroot)
if [ -n "$link" ]; then
  # The client retries each second until the server VM listens (either may start first).
  case "${link##*,}" in server) how="server=on,wait=off" ;; client) how="reconnect=1" ;; esac
  args+=(-chardev "socket,id=link,path=${link%,*},$how" -device virtserialport,chardev=link,name=spinhold.link)
fi
i=0
for d in "${shares[@]}"; do
  [[ "$d" != *,* ]] || die "--share $d: QEMU cannot take a path with a comma"
  args+=(-fsdev "local,id=share$i,path=$d,security_model=none,multidevs=remap"
         -device "virtio-9p-pci,fsdev=share$i,mount_tag=share$i")
  i=$((i + 1))
done

start="$(now)"
say "booting: $qemu ${args[*]}"
timeout -k 5 "$timeout_s" "$qemu" "${args[@]}" </dev/null >"$run/qemu.log" 2>&1 &
qpid=$!
qrc=0; wait "$qpid" || qrc=$?
qpid=""

cat "$run/out"
cat "$run/err" >&2
[ "$verbose" = 0 ] || { echo "---- VM console ----"; cat "$run/console"; echo "----"; } >&2
rc="$(tr -d '\r' <"$run/result" | sed -n 's/^spinhold-exit=\([0-9]*\)$/\1/p' | tail -n 1)"
if [ -z "$rc" ]; then
  if [ "$qrc" = 124 ]; then echo "$me: FAILED: the VM ran longer than --timeout $timeout_s s and was killed" >&2
  else echo "$me: FAILED: the VM stopped (qemu status $qrc) without reporting an exit status" >&2; fi
  tail -n 20 "$run/qemu.log" "$run/console" >&2 || true
  [ "$qrc" = 124 ] && exit 124
  exit 125
fi
[ "$rc" != 125 ] || { echo "$me: the VM or the job failed; guest console:" >&2; tail -n 30 "$run/console" >&2; }
echo "$me: VM cycle (boot, run, power off) $(elapsed "$start") s, exit status $rc" >&2
exit "$rc"
