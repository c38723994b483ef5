#!/usr/bin/env bash
# fetch-cmocka.sh DIR - put CMocka 1.1.5's source (Debian's source package) in DIR/cmocka-1.1.5,
# for the cross targets: Debian ships no arm-none-eabi build of CMocka, and this avoids multiarch.
#
# The machine's apt configuration is never written, and no root is needed: a private apt state
# in DIR/apt-src (its own deb-src list, package lists and cache) points at the machine's own
# Debian/Ubuntu mirrors with their keyrings, plus bookworm on the machine's Debian mirror, where
# 1.1.5 lives. apt checks the Release signature and the files' hashes against it; the upstream
# tarball is then checked against the SHA-256 pinned below. Idempotent: a complete source tree
# is kept; a partial one is made anew.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
. "$here/hk_apt.sh"
hk_apt_init fetch-cmocka.sh
dir=${1:?usage: fetch-cmocka.sh DIR}
# sha256 of cmocka-1.1.5.tar.xz as cmocka.org publishes it (Debian's cmocka_1.1.5.orig.tar.xz)
sha=f0ccd8242d55e2fd74b16ba518359151f6f8383ff8aef4976e48393f77bba8b6
tree=$dir/cmocka-1.1.5
[ -f "$tree/.hk-sha256" ] && [ "$(cat "$tree/.hk-sha256")" = "$sha" ] && exit 0
command -v apt-get >/dev/null ||
  { hk_fail "needs apt-get (Debian or Ubuntu) to fetch CMocka's source" "put CMocka 1.1.5's source tree in $tree by hand"; exit 1; }
command -v xz >/dev/null || hk_apt_install xz-utils || exit 1 # the tarball is .tar.xz
mkdir -p "$dir"
state=$dir/apt-src
hk_apt_private "$state" deb-src || true
# bookworm, where the pinned 1.1.5 lives, on the machine's Debian mirror (a newer release
# carries a newer CMocka; an Ubuntu machine's own suites are kept as they are)
kr=/usr/share/keyrings/debian-archive-keyring.gpg
deb=$(awk '$1 == "deb-src" { for (i = 2; i <= NF; i++) if ($i ~ /:\/\/.*\/debian\/?$/) { print $i; exit } }' "$state/sources.list")
if [ -n "$deb" ] && [ -r "$kr" ] && ! grep -q " $deb bookworm " "$state/sources.list"; then
  echo "deb-src [signed-by=$kr] $deb bookworm main" >>"$state/sources.list"
fi
[ -s "$state/sources.list" ] ||
  { hk_fail "no Debian or Ubuntu archive among this machine's apt sources" "add the distribution's archive to /etc/apt/sources.list.d, or put CMocka 1.1.5's source in $tree"; exit 1; }
if ! apt-get "${HK_APT_OPTS[@]}" update >"$state/update.log" 2>&1 || hk_apt_fetch_failed "$state/update.log"; then
  grep -E '^(E|W|Err):' "$state/update.log" | head -n 8 >&2
  hk_fail "apt-get update of the source lists in $state failed (no network, a mirror down, or a signature apt could not check)" \
    "make 'apt-get update' work for the mirrors in $state/sources.list, then rerun"
  exit 1
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
if ! (cd "$tmp" && { apt-get "${HK_APT_OPTS[@]}" source --download-only cmocka=1.1.5-2.1 >"$tmp/log" 2>&1 ||
  apt-get "${HK_APT_OPTS[@]}" source --download-only cmocka=1.1.5-2 >>"$tmp/log" 2>&1; }); then
  grep -E '^(E|W|Err):' "$tmp/log" | head -n 8 >&2
  hk_fail "apt-get source cmocka 1.1.5 failed from $(awk '{ for (i = 2; i < NF; i++) if ($i ~ /:\/\//) { print $i " " $(i + 1); break } }' "$state/sources.list" | paste -sd, -)" \
    "a mirror with Debian bookworm's sources (deb-src) must be reachable; or put CMocka 1.1.5's source in $tree"
  exit 1
fi
got=$(sha256sum "$tmp/cmocka_1.1.5.orig.tar.xz" | cut -d' ' -f1)
[ "$got" = "$sha" ] ||
  { hk_fail "cmocka_1.1.5.orig.tar.xz has SHA-256 $got, not the pinned $sha" "check the mirror; delete $state and rerun"; exit 1; }
rm -rf "$tree"
tar -C "$dir" -xf "$tmp/cmocka_1.1.5.orig.tar.xz"
[ -f "$tree/src/cmocka.c" ] || { hk_fail "no src/cmocka.c in the tarball" "delete $dir and rerun"; exit 1; }
echo "$sha" >"$tree/.hk-sha256"
echo "fetch-cmocka.sh: CMocka 1.1.5 source in $tree (sha256 $sha, from $(sed -n 's/^Version: //p' "$tmp"/cmocka_*.dsc))" >&2
