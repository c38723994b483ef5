#!/bin/sh
# expect_exit.sh RC REGEX CMD... - run CMD; pass when it exits with RC and its output (stdout
# and stderr) matches the extended regular expression REGEX.
want=$1
re=$2
shift 2
out=$("$@" 2>&1)
rc=$?
printf '%s\n' "$out"
[ "$rc" -eq "$want" ] || { echo "expect_exit.sh: exit code $rc, expected $want"; exit 1; }
printf '%s\n' "$out" | grep -Eq -- "$re" || { echo "expect_exit.sh: no line matches: $re"; exit 1; }
