#!/usr/bin/env bash
# with_pyenv.sh DIR NETNS SCRIPT CASE - make the venv DIR (tools/pyenv.sh, idempotent: a no-op
# when it is there) on this network, then run SCRIPT CASE with that venv's python inside a
# network namespace of its own (NETNS: tests/support/hk_netns.sh), so the test cannot reach
# any network: the report must open offline. HK_PYENV is exported so hilkit finds the venv.
set -euo pipefail
dir=$1 netns=$2 script=$3
shift 3
HK_PYTHON=$(bash "$(dirname "$0")/../../tools/pyenv.sh" "$dir")
HK_PYENV=$dir
export HK_PYTHON HK_PYENV
exec "$netns" "$HK_PYTHON" "$script" "$@"
