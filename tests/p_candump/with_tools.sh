#!/usr/bin/env bash
# with_tools.sh PYENV CMD... - the oracles of test_p_candump_oracle, then CMD with HK_PYTHON set:
# can-utils 2020.11 (Debian package can-utils: log2long, log2asc; apt-get install when either
# is missing, a no-op otherwise; tools/deps.sh should list it) and the venv PYENV of
# tools/pyenv.sh with cantools (idempotent: a no-op when the pinned versions are there).
set -euo pipefail
dir=$1
shift
if ! command -v log2long >/dev/null || ! command -v log2asc >/dev/null; then
  if ! command -v apt-get >/dev/null; then
    echo "with_tools.sh: no log2long/log2asc and no apt-get: install can-utils by hand" >&2
    exit 1
  fi
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  echo "with_tools.sh: installing can-utils" >&2
  $sudo env DEBIAN_FRONTEND=noninteractive apt-get update -q >/dev/null
  $sudo env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends \
    can-utils >/dev/null
fi
HK_PYTHON=$(bash "$(dirname "$0")/../../tools/pyenv.sh" "$dir")
export HK_PYTHON
exec "$@"
