#!/usr/bin/env bash
# etc-apt-guard.sh CMD... - run CMD, then show that it left the machine's apt configuration as it
# found it: a SHA-256 over every file under /etc/apt (path and content) before and after, and
# 'apt-get update' afterwards (with sudo when not root). Exits with CMD's status, or 3 when
# /etc/apt changed, or 4 when apt-get update fails afterwards. For checking the README commands
# on a machine as users have it, e.g. tools/etc-apt-guard.sh bash .ci/run
set -uo pipefail
sum() { (cd /etc/apt && find . -type f -print0 | LC_ALL=C sort -z | xargs -0 sha256sum) | sha256sum | cut -d' ' -f1; }
list() { (cd /etc/apt && find . -type f -print0 | LC_ALL=C sort -z | xargs -0 sha256sum); }
before=$(sum)
list >"${TMPDIR:-/tmp}/etc-apt.before.$$"
echo "etc-apt-guard: /etc/apt before: $before"
t0=$(date +%s)
"$@"
rc=$?
echo "etc-apt-guard: command exited $rc after $(( $(date +%s) - t0 )) s"
after=$(sum)
echo "etc-apt-guard: /etc/apt after:  $after"
if [ "$before" != "$after" ]; then
  echo "etc-apt-guard: /etc/apt CHANGED:" >&2
  list | diff "${TMPDIR:-/tmp}/etc-apt.before.$$" - >&2
  [ $rc -eq 0 ] && rc=3
fi
rm -f "${TMPDIR:-/tmp}/etc-apt.before.$$"
sudo=()
[ "$(id -u)" -eq 0 ] || sudo=(sudo)
if "${sudo[@]}" apt-get update -q >/dev/null 2>"${TMPDIR:-/tmp}/etc-apt.update.$$"; then
  echo "etc-apt-guard: apt-get update afterwards: ok"
else
  echo "etc-apt-guard: apt-get update afterwards FAILED:" >&2
  cat "${TMPDIR:-/tmp}/etc-apt.update.$$" >&2
  [ $rc -eq 0 ] && rc=4
fi
rm -f "${TMPDIR:-/tmp}/etc-apt.update.$$"
exit $rc
