#!/usr/bin/env bash
# with_pyenv.sh DIR SCRIPT ARGS... - make the venv DIR of tools/pyenv.sh (idempotent: a no-op
# when it is there) and run the Python SCRIPT with it (cantools 45.1.0).
set -euo pipefail
dir=$1
shift
py=$(bash "$(dirname "$0")/../../tools/pyenv.sh" "$dir")
exec "$py" "$@"
