#!/usr/bin/env bash
# sysroot-arm64.sh [DIR] - unpack Debian's arm64 liblcm (liblcm1, liblcm-dev) and the libraries
# it needs at run time (glib and its dependencies) into DIR (default build/sysroot-arm64, where
# cmake/toolchains/aarch64-linux.cmake looks), for the aarch64-linux preset's LCM port and tests.
# arm64 packages cannot be co-installed with the amd64 ones, so nothing is installed: a private
# apt state (tools/hk_apt.sh: arch arm64 only, the machine's Debian mirrors and keyrings, empty
# dpkg status, in a temporary directory) downloads the .deb files, and `dpkg -x` unpacks them. The machine's dpkg and apt
# configuration are left untouched. libc, libgcc_s and ld.so come from the cross toolchain
# (/usr/aarch64-linux-gnu, libc6-dev-arm64-cross), so those packages are left out.
# Idempotent: a complete DIR (its .hk-sysroot stamp) is kept as it is; delete DIR to refresh.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
dir=${1:-$root/build/sysroot-arm64}
lib=usr/lib/aarch64-linux-gnu
cross=/usr/aarch64-linux-gnu/lib
. "$root/tools/hk_apt.sh"
hk_apt_init sysroot-arm64.sh
die() { hk_fail "$1" "${2:-see the message above, then rerun bash tools/sysroot-arm64.sh}"; exit 1; }

if [ -f "$dir/.hk-sysroot" ] && [ -e "$dir/$lib/liblcm.so.1" ] && [ -f "$dir/usr/include/lcm/lcm.h" ]; then
  exit 0
fi
command -v apt-get >/dev/null && command -v dpkg-deb >/dev/null ||
  die "needs apt-get and dpkg-deb (Debian or Ubuntu) to fetch arm64 liblcm"
readelf=$(command -v aarch64-linux-gnu-readelf || command -v readelf || true)
[ -n "$readelf" ] || die "needs readelf (binutils-aarch64-linux-gnu: bash tools/deps.sh --cross)"
[ -e "$cross/libc.so.6" ] || die "no arm64 libc in $cross (libc6-dev-arm64-cross: bash tools/deps.sh --cross)"

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/debs"

# a private apt state on the machine's Debian sources (one-line and deb822 formats, their
# keyrings), arm64 only; third-party and Ubuntu repositories are left out (they need not serve
# arm64 at those addresses)
if ! hk_apt_private "$tmp" deb debian-only; then
  suite=$(. /etc/os-release && echo "${VERSION_CODENAME:-bookworm}")
  key=/usr/share/keyrings/debian-archive-keyring.gpg
  echo "deb [signed-by=$key] http://deb.debian.org/debian $suite main" >"$tmp/sources.list"
fi
apt_opts=("${HK_APT_OPTS[@]}" -o APT::Architecture=arm64 -o APT::Architectures=arm64)
awk '{ for (i = 2; i < NF; i++) if ($i ~ /:\/\//) { print $i " " $(i + 1); break } }' "$tmp/sources.list" >"$tmp/suites"
echo "sysroot-arm64.sh: arm64 package lists from $(paste -sd, "$tmp/suites")" >&2
{ apt-get "${apt_opts[@]}" update >"$tmp/update.log" 2>&1 && ! hk_apt_fetch_failed "$tmp/update.log"; } ||
  { cat "$tmp/update.log" >&2; die "apt-get update of the arm64 lists failed"; }
if ! apt-cache "${apt_opts[@]}" show liblcm1 >/dev/null 2>&1; then
  grep -E '^(W|E|Err):' "$tmp/update.log" >&2 || true
  die "no arm64 liblcm1 in the lists of $(paste -sd, "$tmp/suites") (mirror unreachable, or it serves no arm64)"
fi

# liblcm1's run-time closure, without what the cross toolchain provides
pkgs=$(apt-cache "${apt_opts[@]}" depends --recurse --no-recommends --no-suggests --no-conflicts \
  --no-breaks --no-replaces --no-enhances liblcm1 | grep -v '^ ' | grep -v '^<' |
  grep -vxE 'libc6|libgcc-s1|gcc-[0-9]+-base|libcrypt1' | sort -u)
pkgs="$pkgs liblcm-dev"
(cd "$tmp/debs" && apt-get "${apt_opts[@]}" download $pkgs >"$tmp/download.log" 2>&1) ||
  { cat "$tmp/download.log" >&2; die "apt-get download of $pkgs failed"; }

new=$dir.new
rm -rf "$new"
mkdir -p "$new/$lib"
for d in "$tmp"/debs/*.deb; do
  dpkg -x "$d" "$new"
  dpkg-deb -W --showformat='${Package} ${Version}\n' "$d" >>"$new/.hk-sysroot.tmp"
done
# /lib/aarch64-linux-gnu (zlib, libselinux) merged into /usr/lib, as usrmerge would: one
# directory for the linker's -rpath-link and the run-time LD_LIBRARY_PATH
if [ -d "$new/lib/aarch64-linux-gnu" ]; then
  cp -a "$new/lib/aarch64-linux-gnu/." "$new/$lib/" && rm -rf "$new/lib"
fi
[ -f "$new/usr/include/lcm/lcm.h" ] && [ -e "$new/$lib/liblcm.so" ] || die "no lcm.h or liblcm.so in the packages"
# every library needed at run time is in the sysroot or in the cross toolchain's libc
for so in "$new/$lib"/*.so.*; do
  [ -L "$so" ] && continue
  for n in $("$readelf" -d "$so" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p'); do
    [ -e "$new/$lib/$n" ] || [ -e "$cross/$n" ] || die "$(basename "$so") needs $n, found neither in the sysroot nor in $cross"
  done
done
mv "$new/.hk-sysroot.tmp" "$new/.hk-sysroot"
rm -rf "$dir"
mv "$new" "$dir"
echo "sysroot-arm64.sh: $dir: $(awk '{print $1 "=" $2}' "$dir/.hk-sysroot" | paste -sd' ' -)" >&2
