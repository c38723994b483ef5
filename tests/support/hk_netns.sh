#!/usr/bin/env bash
# hk_netns.sh CMD... - run CMD in a network namespace of its own whose loopback carries LCM's
# UDP multicast (lo up, multicast on, 224.0.0.0/4 routed to lo), so that tests CTest runs in
# parallel never hear each other and need no multicast route on the machine. Tries a plain
# network namespace (root), then a user + network namespace (unprivileged); where neither is
# permitted it runs CMD as it is with HK_NETNS=0 in its environment and a warning, and the test
# must then use a multicast port of its own (tests pick distinct ports anyway).
set -u
setup='ip link set lo up && ip link set lo multicast on && ip route add 224.0.0.0/4 dev lo'
for u in "unshare -n" "unshare -rn"; do
  if $u sh -c "$setup" >/dev/null 2>&1; then
    exec $u sh -c "$setup && HK_NETNS=1 exec \"\$@\"" sh "$@"
  fi
done
echo "hk_netns.sh: warning: no network namespace here; running on the host network" >&2
HK_NETNS=0 exec "$@"
