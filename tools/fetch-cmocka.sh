#!/usr/bin/env bash
# fetch-cmocka.sh DIR - put CMocka 1.1.5's source (Debian's source package) in DIR/cmocka-1.1.5,
# for the cross targets: Debian ships no arm-none-eabi build of CMocka, and this avoids multiarch.
# Adds a deb-src entry for bookworm main when none exists. Idempotent.
set -euo pipefail
dir=${1:?usage: fetch-cmocka.sh DIR}
[ -f "$dir/cmocka-1.1.5/src/cmocka.c" ] && exit 0
mkdir -p "$dir"
sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
if ! grep -rqsE '^(deb-src[[:space:]]|Types:.*deb-src)' /etc/apt/sources.list /etc/apt/sources.list.d/; then
  mirror=$(sed -n 's/^URIs: *//p' /etc/apt/sources.list.d/debian.sources 2>/dev/null | head -n1 || true)
  [ -n "$mirror" ] || mirror=$(awk '/^deb /{print $2; exit}' /etc/apt/sources.list 2>/dev/null || true)
  [ -n "$mirror" ] || mirror=http://deb.debian.org/debian
  suite=$(. /etc/os-release && echo "${VERSION_CODENAME:-bookworm}")
  printf 'Types: deb-src\nURIs: %s\nSuites: %s\nComponents: main\n' "$mirror" "$suite" |
    $sudo tee /etc/apt/sources.list.d/hilkit-deb-src.sources >/dev/null
  $sudo env DEBIAN_FRONTEND=noninteractive apt-get update -q >/dev/null
fi
tmp=$(mktemp -d)
(cd "$tmp" && apt-get source --download-only cmocka=1.1.5-2.1 >/dev/null 2>&1 ||
  apt-get source --download-only cmocka >/dev/null)
tar -C "$dir" -xf "$tmp"/cmocka_1.1.5.orig.tar.xz
rm -rf "$tmp"
[ -f "$dir/cmocka-1.1.5/src/cmocka.c" ] || { echo "fetch-cmocka.sh: no cmocka 1.1.5 source" >&2; exit 1; }
