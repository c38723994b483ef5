#!/usr/bin/env bash
# pyenv.sh [DIR] - make (idempotently) a Python virtual environment with LCM's Python bindings
# for the Python controllers (tools/controllers/pid_servo.py) and cantools (the DBC library of
# tools/dbc/hk_dbc2c.py and of the CAN signal tests), and print its python on stdout.
# DIR defaults to $HK_PYENV, else build/pyenv in the repository. Debian bookworm has no
# python3-lcm, so the bindings come from PyPI (lcm==HK_LCM_PY_VERSION, a manylinux wheel for
# CPython 3.11 whose _lcm extension bundles its own liblcm 1.5; the wire protocol and the type
# fingerprints are those of Debian's liblcm 1.3.1). Uses Debian's /usr/bin/python3 when present
# (the interpreter of a fresh machine); installs python3 and python3-venv with apt-get when
# missing (sudo only when not root). cantools==HK_CANTOOLS_VERSION comes from PyPI too (pure
# Python; Debian has none). Nothing is done when the environment already imports the pinned
# versions; an environment that has some of them gets only the missing ones.
# matplotlib, plotly and mcap are for hilkit replay plot/report/mcap (tools/replay/hk_replay.py).
set -euo pipefail
cd "$(dirname "$0")/.."
HK_LCM_PY_VERSION=1.5.3
HK_CANTOOLS_VERSION=45.1.0
pins="lcm==$HK_LCM_PY_VERSION cantools==$HK_CANTOOLS_VERSION matplotlib==3.11.2 plotly==7.1.0 mcap==1.6.0"
dir=${1:-${HK_PYENV:-$PWD/build/pyenv}}
py=$dir/bin/python
# has PIN: the environment imports the package at exactly the pinned version
has() {
  "$py" -c "import importlib, importlib.metadata as m, sys; n, v = sys.argv[1].split('=='); importlib.import_module(n); sys.exit(m.version(n) != v)" "$1" 2>/dev/null
}
missing() {
  local p out=""
  for p in $pins; do has "$p" || out="$out $p"; done
  echo "$out"
}
if [ -x "$py" ] && "$py" -m pip --version >/dev/null 2>&1; then
  need=$(missing)
  if [ -z "$need" ]; then
    echo "$py"
    exit 0
  fi
  # a working environment lacking some pins (e.g. made before cantools was added): add them
  if "$py" -m pip install -q --disable-pip-version-check $need >&2 && [ -z "$(missing)" ]; then
    echo "pyenv.sh: added$need to $dir" >&2
    echo "$py"
    exit 0
  fi
  echo "pyenv.sh: could not add$need to $dir: making it anew" >&2
fi
base=/usr/bin/python3
[ -x "$base" ] || base=$(command -v python3 || true)
if [ -z "$base" ] || ! "$base" -c "import venv, ensurepip" 2>/dev/null; then
  . tools/hk_apt.sh
  hk_apt_init pyenv.sh
  hk_apt_install python3 python3-venv || { echo "pyenv.sh: then rerun: bash tools/pyenv.sh" >&2; exit 1; }
  base=/usr/bin/python3
fi
rm -rf "$dir"
"$base" -m venv "$dir"
"$py" -m pip install -q --disable-pip-version-check $pins >&2 ||
  { echo "pyenv.sh: pip install of $pins into $dir failed (no network to PyPI, or a proxy pip does not trust?)" >&2
    echo "  fix: make '$py -m pip install $pins' work (network, pip.conf), then rerun bash tools/pyenv.sh" >&2; exit 1; }
need=$(missing)
if [ -n "$need" ]; then
  echo "pyenv.sh: $py cannot import$need after installing it" >&2
  exit 1
fi
echo "pyenv.sh: $pins in $dir ($("$py" --version 2>&1))" >&2
echo "$py"
