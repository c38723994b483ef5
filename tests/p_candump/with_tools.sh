#!/usr/bin/env bash
# with_tools.sh PYENV CMD... - the oracles of test_p_candump_oracle, then CMD with HK_PYTHON set:
# can-utils 2020.11 (Debian package can-utils: log2long, log2asc; apt-get install when either
# is missing, a no-op otherwise; tools/deps.sh should list it) and the venv PYENV of
# tools/pyenv.sh with cantools (idempotent: a no-op when the pinned versions are there).
set -euo pipefail
dir=$1
shift
if ! command -v log2long >/dev/null || ! command -v log2asc >/dev/null; then
  . "$(dirname "$0")/../../tools/hk_apt.sh"
  hk_apt_init with_tools.sh
  hk_apt_install can-utils || exit 1
fi
HK_PYTHON=$(bash "$(dirname "$0")/../../tools/pyenv.sh" "$dir")
export HK_PYTHON
exec "$@"
