#!/usr/bin/env bash
# pyenv.sh [DIR] - make (idempotently) a Python virtual environment with LCM's Python bindings
# for the Python controllers (tools/controllers/pid_servo.py), and print its python on stdout.
# DIR defaults to $HK_PYENV, else build/pyenv in the repository. Debian bookworm has no
# python3-lcm, so the bindings come from PyPI (lcm==HK_LCM_PY_VERSION, a manylinux wheel for
# CPython 3.11 whose _lcm extension bundles its own liblcm 1.5; the wire protocol and the type
# fingerprints are those of Debian's liblcm 1.3.1). Uses Debian's /usr/bin/python3 when present
# (the interpreter of a fresh machine); installs python3 and python3-venv with apt-get when
# missing (sudo only when not root). Nothing is done when the environment already imports the
# pinned version.
set -euo pipefail
cd "$(dirname "$0")/.."
HK_LCM_PY_VERSION=1.5.3
dir=${1:-${HK_PYENV:-$PWD/build/pyenv}}
py=$dir/bin/python
have() { "$py" -c "import lcm, importlib.metadata as m, sys; sys.exit(m.version('lcm') != '$HK_LCM_PY_VERSION')" 2>/dev/null; }
if [ -x "$py" ] && have; then
  echo "$py"
  exit 0
fi
base=/usr/bin/python3
[ -x "$base" ] || base=$(command -v python3 || true)
if [ -z "$base" ] || ! "$base" -c "import venv, ensurepip" 2>/dev/null; then
  if ! command -v apt-get >/dev/null; then
    echo "pyenv.sh: no python3 with venv here and no apt-get: install python3-venv by hand" >&2
    exit 1
  fi
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  echo "pyenv.sh: installing python3 python3-venv" >&2
  $sudo env DEBIAN_FRONTEND=noninteractive apt-get update -q >/dev/null
  $sudo env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends \
    python3 python3-venv >/dev/null
  base=/usr/bin/python3
fi
rm -rf "$dir"
"$base" -m venv "$dir"
"$py" -m pip install -q --disable-pip-version-check "lcm==$HK_LCM_PY_VERSION" >&2
if ! have; then
  echo "pyenv.sh: $py cannot import lcm $HK_LCM_PY_VERSION after installing it" >&2
  exit 1
fi
echo "pyenv.sh: lcm $HK_LCM_PY_VERSION in $dir ($("$py" --version 2>&1))" >&2
echo "$py"
