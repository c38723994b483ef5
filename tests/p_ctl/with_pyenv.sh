#!/usr/bin/env bash
# with_pyenv.sh DIR CMD... - make the venv DIR with LCM's Python bindings (tools/pyenv.sh,
# idempotent: a no-op when it is there) on this network, then run CMD with HK_PYTHON set to it.
set -euo pipefail
dir=$1
shift
HK_PYTHON=$(bash "$(dirname "$0")/../../tools/pyenv.sh" "$dir")
export HK_PYTHON
exec "$@"
