#!/usr/bin/env bash
# hk_canvm.sh - run a command inside a throw-away QEMU guest that has real SocketCAN (vcan).
#
# Why: the kernels of our dev and CI machines may have no CAN (socket(PF_CAN) gives
# EAFNOSUPPORT, no vcan); a stock Debian kernel booted under QEMU has both. Everything comes from
# Debian packages through apt; nothing outside this repository is needed.
#
# Usage:
#   hk_canvm.sh [--rw DIR]... [--ro DIR]... [--] CMD [ARGS...]
#       run CMD chrooted into the host's root file system (shared read-only over 9p), in the
#       current directory, with each --rw DIR shared read-write and each --ro DIR read-only at
#       the same path (needed for directories under /tmp, which is a tmpfs in the guest);
#       returns CMD's exit status. e.g. (what CTest's can_vm_suite runs):
#         hk_canvm.sh --rw build/double -- ctest --test-dir build/double -L '^can$'
#   hk_canvm.sh --ctest BUILD_DIR [CTEST_ARGS...]
#       what CTest's can_vm_suite runs: every test labelled `can` of BUILD_DIR in one guest
#       boot (BUILD_DIR read-write, the source tree read-only), i.e.
#         ctest --test-dir BUILD_DIR -L '^can$' --output-on-failure --no-tests=error CTEST_ARGS
#       and without booting when BUILD_DIR has no such test (exit 0).
#   hk_canvm.sh
#       smoke test without the host root: boots, checks vcan0..vcan3, prints "hk_canvm: ok".
#
# In the guest: vcan0 and vcan1 up with mtu 72 (CAN FD); vcan2 up with mtu 72 and a tbf qdisc
# that behaves like a real 500 kbit/s controller with a 10-frame transmit queue (a flood gets
# ENOBUFS there; plain vcan never pushes back, it has no queue); vcan3 up with mtu 16 (classic
# CAN only); lo up with 224.0.0.0/4 routed to it (LCM udpm works, isolated from the host). HK_CANVM=1 (and CAN_VM=1) are set; the root
# fs is read-only, /tmp /run /var/tmp /dev/shm are tmpfs (lost at exit).
#
# Exit status: CMD's; 124 when the guest gave no exit marker (timeout, crash); 77 when QEMU or
# the kernel cannot be obtained (no apt, no network), unless CI=true, where that is 1.
#
# Environment:
#   HK_CANVM_DIR      cache (kernel, once) and per-run work dirs   (default <repo>/build/canvm)
#   HK_CANVM_MEM      guest memory                                  (default 1G: room for ASan)
#   HK_CANVM_SMP      guest CPUs                                    (default 1)
#   HK_CANVM_TIMEOUT  seconds for the whole guest run               (default 900)
#   HK_CANVM_ACCEL    tcg or kvm                                    (default tcg; see below)
#   HK_CANVM_CTEST    the ctest of --ctest                          (default: ctest on PATH)
#   HK_CANVM_PASSENV  extra host variables exported into the guest; always passed when set:
#                     CMOCKA_MESSAGE_OUTPUT CTEST_OUTPUT_ON_FAILURE ASAN_OPTIONS UBSAN_OPTIONS CI
#
# KVM: /dev/kvm on our machines is kvm-pvm, which only runs PVM-aware guests (a stock kernel
# hangs in its decompressor), hence TCG: about 5-8 s for boot and power-off.
# Concurrent runs are safe: the kernel cache is filled under a lock, each run has its own
# initramfs; the guests' CAN buses are their own.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo=$(cd "$here/../.." && pwd)
DIR=${HK_CANVM_DIR:-$repo/build/canvm}
MEM=${HK_CANVM_MEM:-1G}
SMP=${HK_CANVM_SMP:-1}
TMO=${HK_CANVM_TIMEOUT:-900}
ACCEL=${HK_CANVM_ACCEL:-tcg}
T0=$(date +%s.%N)
log() { printf '[hk_canvm] %s\n' "$*" >&2; }
elapsed() { awk -v a="$T0" -v b="$(date +%s.%N)" 'BEGIN{printf "%.1f", b-a}'; }
unavailable() { # cannot get QEMU or the kernel: a skip (77) outside CI, a failure under CI=true
  log "cannot run the CAN guest: $*"
  if [ "${CI:-}" = true ]; then exit 1; fi
  exit 77
}

rw=() ro=() tmp=()
while (($#)); do
  case $1 in
    --rw) rw+=("$(cd "$2" && pwd)"); shift 2 ;;
    --ro) ro+=("$(cd "$2" && pwd)"); shift 2 ;;
    --) shift; break ;;
    --ctest)
      bdir=$(cd "$2" && pwd); shift 2
      ct=${HK_CANVM_CTEST:-ctest}
      # counted in the generated CTestTestfile.cmake files: `ctest -N` would overwrite the
      # LastTest.log of the host's ctest that runs this
      n=$(grep -rhoE 'LABELS "([^"]*;)?can(;[^"]*)?"' "$bdir" --include=CTestTestfile.cmake | wc -l || true)
      if [ "${n:-0}" = 0 ]; then
        log "no test labelled can in $bdir: nothing to run in the guest"
        exit 0
      fi
      log "$n test(s) labelled can in $bdir"
      # the guest's ctest gets a Testing/ of its own (a tmpfs), so that it does not write into the
      # LastTest.log and cost data of the host's ctest running this very test
      mkdir -p "$bdir/Testing"
      rw+=("$bdir"); ro+=("$repo"); tmp+=("$bdir/Testing")
      set -- "$ct" --test-dir "$bdir" -L '^can$' --output-on-failure --no-tests=error "$@"
      break ;;
    -h|--help) sed -n '2,/^set -euo/p' "$0" | sed '$d'; exit 0 ;;
    *) break ;;
  esac
done

# ---- packages (apt, idempotent; sudo only when not root) ---------------------------------------
. "$repo/tools/hk_apt.sh"
hk_apt_init hk_canvm.sh # sbin on PATH: depmod (kmod) lives in /usr/sbin
sudo=("${hk_sudo[@]}")
apt_install() { hk_apt_install "$@" || unavailable "apt-get install $* failed"; }
apt_install qemu-system-x86 busybox-static cpio kmod gzip

# ---- kernel: the package linux-image-amd64 depends on, extracted once -------------------------
# modules the guest loads (with their dependencies, from modules.dep); the cache keeps only these
WANT="vcan vxcan can-raw can-bcm can-gw can-isotp sch_tbf virtio_pci 9pnet_virtio 9p"
mkdir -p "$DIR"
kpkg() { apt-cache depends linux-image-amd64 2>/dev/null | awk '/Depends: linux-image-[0-9]/{print $2; exit}'; }
KPKG=$(kpkg)
if [ -z "$KPKG" ]; then
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -q >/dev/null 2>&1 || true
  KPKG=$(kpkg)
fi
[ -n "$KPKG" ] || unavailable "apt-cache knows no linux-image-amd64 (not Debian?)"
KROOT=$DIR/kernel/$KPKG
declare -A seen=()
order=()
add_mod() { # $1: path relative to MODDIR; dependencies first
  local p=$1 d
  [ -n "${seen[$p]:-}" ] && return
  seen[$p]=1
  for d in $(grep -m1 "^$p:" "$MODDIR/modules.dep" | cut -d: -f2); do add_mod "$d"; done
  order+=("$p")
}
resolve_mods() {
  local m p
  seen=(); order=()
  for m in $WANT; do
    p=$(grep -m1 -E "(^|/)$m\.ko(\.xz|\.zst|\.gz)?:" "$MODDIR/modules.dep" | cut -d: -f1) || true
    if [ -n "$p" ]; then add_mod "$p"; else log "module $m not in $KPKG (skipped)"; fi
  done
}
(
  flock 9
  if [ "$(cat "$KROOT/.done" 2>/dev/null)" != "$WANT" ]; then
    log "fetching $KPKG (about 70 MB, once) into $DIR"
    rm -rf "$KROOT"
    mkdir -p "$KROOT" "$DIR/deb"
    if ! ls "$DIR"/deb/"$KPKG"_*.deb >/dev/null 2>&1; then
      chown _apt "$DIR/deb" 2>/dev/null || true # apt-get download's sandbox user, when root
      (cd "$DIR/deb" && { apt-get download "$KPKG" >/dev/null 2>&1 ||
        { "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -q >/dev/null 2>&1 &&
          apt-get download "$KPKG" >/dev/null 2>&1; }; }) || unavailable "apt-get download $KPKG failed"
    fi
    dpkg -x "$DIR"/deb/"$KPKG"_*.deb "$KROOT"
    KVER=$(ls "$KROOT/lib/modules")
    depmod -b "$KROOT" "$KVER" # the .deb ships no modules.dep (its postinst makes it)
    MODDIR=$KROOT/lib/modules/$KVER
    resolve_mods
    keep=$(printf '%s\n' "${order[@]}")
    (cd "$MODDIR" && find kernel -type f | grep -vxF "$keep" | xargs -r rm -f)
    rm -rf "$KROOT/usr"
    echo "$WANT" > "$KROOT/.done"
  fi
) 9>"$DIR/.lock"
KVER=$(ls "$KROOT/lib/modules")
VMLINUZ=$KROOT/boot/vmlinuz-$KVER
MODDIR=$KROOT/lib/modules/$KVER
[ -f "$VMLINUZ" ] || unavailable "no kernel image in $KROOT"

# ---- initramfs for this run (busybox /init, the modules, the job) -----------------------------
WORK=$(mktemp -d "$DIR/run.XXXXXX")
trap 'rm -rf "$WORK"' EXIT
IRD=$WORK/root
mkdir -p "$IRD"/{bin,proc,sys,dev,mnt,lib/modules}
cp /bin/busybox "$IRD/bin/busybox"
resolve_mods
: > "$IRD/modules.order"
for p in "${order[@]}"; do
  n=$(basename "$p"); n=${n%%.ko*}
  case $p in
    *.ko.xz) apt_install xz-utils; xz -dc "$MODDIR/$p" > "$IRD/lib/modules/$n.ko" ;;
    *.ko.zst) apt_install zstd; zstd -qdc "$MODDIR/$p" > "$IRD/lib/modules/$n.ko" ;;
    *.ko.gz) gzip -dc "$MODDIR/$p" > "$IRD/lib/modules/$n.ko" ;;
    *) cp "$MODDIR/$p" "$IRD/lib/modules/$n.ko" ;;
  esac
  echo "$n" >> "$IRD/modules.order"
done

MODE=smoke
VIRTFS=()
if (($#)); then
  MODE=cmd
  pass="CMOCKA_MESSAGE_OUTPUT CTEST_OUTPUT_ON_FAILURE ASAN_OPTIONS UBSAN_OPTIONS CI ${HK_CANVM_PASSENV:-}"
  { echo "#!/bin/bash"
    for v in $pass; do [ -n "${!v+x}" ] && echo "export $v=$(printf '%q' "${!v}")"; done
    echo "cd $(printf '%q' "$PWD") || exit 125"
    printf '%q ' "$@"; echo; } > "$IRD/job.sh"
  VIRTFS=(-virtfs "local,path=/,mount_tag=hostroot,security_model=none,readonly=on,multidevs=remap")
  # shares sorted by path length so that a parent is mounted before a directory inside it
  : > "$IRD/shares"
  i=0
  while read -r mode path; do
    [ -n "$path" ] || continue
    if [ "$mode" = tmpfs ]; then
      echo "- tmpfs $path" >> "$IRD/shares"
      continue
    fi
    ro_opt=""; [ "$mode" = ro ] && ro_opt=",readonly=on"
    VIRTFS+=(-virtfs "local,path=$path,mount_tag=hk$i,security_model=none$ro_opt,multidevs=remap")
    echo "hk$i $mode $path" >> "$IRD/shares"
    i=$((i + 1))
  done < <({ for d in "${rw[@]}"; do echo "rw $d"; done; for d in "${ro[@]}"; do echo "ro $d"; done
             for d in "${tmp[@]}"; do echo "tmpfs $d"; done; } |
    awk '{ print length($2), $0 }' | sort -n | cut -d' ' -f2-)
fi
echo "MODE=$MODE" > "$IRD/job.env"

cat > "$IRD/init" <<'IEOF'
#!/bin/busybox sh
/bin/busybox --install -s /bin
export PATH=/bin
mount -t proc proc /proc; mount -t sysfs sys /sys; mount -t devtmpfs dev /dev
. /job.env
while read m; do insmod /lib/modules/$m.ko || echo "[guest] insmod $m failed"; done < /modules.order
ip link set lo up
for i in vcan0 vcan1 vcan2; do ip link add dev $i type vcan && ip link set $i mtu 72 && ip link set $i up; done
ip link add dev vcan3 type vcan && ip link set vcan3 mtu 16 && ip link set vcan3 up
ip link set lo multicast on 2>/dev/null; ip route add 224.0.0.0/4 dev lo 2>/dev/null
rc=0
if [ "$MODE" = smoke ]; then
  for i in vcan0:72 vcan1:72 vcan2:72 vcan3:16; do
    [ "$(cat /sys/class/net/${i%:*}/mtu 2>/dev/null)" = ${i#*:} ] || { echo "[guest] ${i%:*} missing or mtu not ${i#*:}"; rc=1; }
  done
  [ $rc = 0 ] && echo "hk_canvm: ok"
else
  mount -t 9p -o trans=virtio,version=9p2000.L,ro,msize=262144 hostroot /mnt || { echo "[guest] 9p root mount failed"; rc=1; }
  mount -t proc proc /mnt/proc; mount -t sysfs sys /mnt/sys; mount -t devtmpfs dev /mnt/dev
  mount -t tmpfs shm /mnt/dev/shm 2>/dev/null
  mount -t tmpfs tmp /mnt/tmp; mount -t tmpfs run /mnt/run; mount -t tmpfs vartmp /mnt/var/tmp 2>/dev/null
  while read tag mode path; do
    o=""; [ "$mode" = ro ] && o=",ro"
    mkdir -p "/mnt$path" 2>/dev/null
    if [ "$mode" = tmpfs ]; then mount -t tmpfs hk "/mnt$path" || rc=1; continue; fi
    mount -t 9p -o trans=virtio,version=9p2000.L,msize=262144$o "$tag" "/mnt$path" || { echo "[guest] 9p mount of $path failed"; rc=1; }
  done < /shares
  # vcan2: a 500 kbit/s bus behind a 10-frame queue (160 bytes of 16-byte classic frames)
  chroot /mnt /usr/bin/env PATH=/usr/sbin:/usr/bin:/sbin:/bin tc qdisc add dev vcan2 root tbf rate 500kbit burst 160 limit 160 ||
    echo "[guest] tc qdisc on vcan2 failed"
  cp /job.sh /mnt/run/hk_canvm_job.sh
  if [ $rc = 0 ]; then
    chroot /mnt /usr/bin/env -i PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
      HOME=/tmp TERM=dumb HK_CANVM=1 CAN_VM=1 /bin/bash /run/hk_canvm_job.sh; rc=$?
  fi
  sync
  tac /shares 2>/dev/null | while read tag mode path; do umount "/mnt$path" 2>/dev/null; done
fi
echo "HK_CANVM_EXIT=$rc"
poweroff -f
IEOF
chmod +x "$IRD/init"
(cd "$IRD" && find . | cpio -o -H newc --quiet | gzip -1) > "$WORK/initrd.gz"

# ---- boot ---------------------------------------------------------------------------------------
case $ACCEL in
  kvm) ACC=(-enable-kvm -cpu host) ;;
  *) ACC=(-accel tcg -cpu max) ;;
esac
CONSOLE=$WORK/console.log
log "booting $KVER ($ACCEL, $MEM, mode $MODE) after $(elapsed) s of set-up"
set +e
timeout "$TMO" qemu-system-x86_64 "${ACC[@]}" -m "$MEM" -smp "$SMP" -nodefaults -display none \
  -serial stdio -no-reboot -kernel "$VMLINUZ" -initrd "$WORK/initrd.gz" \
  -append "console=ttyS0 quiet panic=-1 mitigations=off" "${VIRTFS[@]}" </dev/null 2>&1 |
  tr -d '\r' | tee "$CONSOLE" | grep -v '^HK_CANVM_EXIT='
qrc=${PIPESTATUS[0]}
set -e
rc=$(sed -n 's/^HK_CANVM_EXIT=\([0-9]*\).*/\1/p' "$CONSOLE" | tail -1)
log "qemu rc=$qrc guest rc=${rc:-none}, wall $(elapsed) s"
if [ -z "$rc" ]; then
  log "no exit marker from the guest (timeout after $TMO s or a crash)"
  exit 124
fi
exit "$rc"
