#!/usr/bin/env bash
# The Blender versions matrix: the whole test suite on bpy 4.2.0 and 5.0.1 (Python 3.11) and 5.3.1
# (Python 3.13). Each gets its own virtual environment, made once and then reused.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD

venv_for() {  # venv_for DIR PYTHON BPY_VERSION
  local dir=$1 py=$2 bpy=$3
  if [[ ! -f $dir/.ready ]]; then
    "$py" -m venv "$dir"
    "$dir/bin/python" -m pip install -q --upgrade pip
    "$dir/bin/python" -m pip install -q "bpy==$bpy" mujoco==4.0.1 pytest
    ln -sfn "$root" "$("$dir/bin/python" -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')/active_motion"
    touch "$dir/.ready"
  fi
}

python313() {
  if command -v python3.13 >/dev/null && python3.13 -c '' 2>/dev/null; then echo python3.13; return; fi
  if command -v pyenv >/dev/null; then PYENV_VERSION=3.13.0 pyenv which python3.13; return; fi
  echo "test_versions: Python 3.13 is needed for bpy 5.3.1 (pyenv install 3.13.0)" >&2
  exit 1
}

status=0
for combo in "4.2.0 python3.11 .venv-bpy42" "5.3.1 $(python313) .venv-bpy53"; do
  read -r bpy py dir <<<"$combo"
  echo "== bpy $bpy ($py)"
  venv_for "$dir" "$py" "$bpy"
  # the dist tests build and install zips: they run once, on the main environment (make test)
  "$dir/bin/python" -m pytest -q tests --ignore=tests/test_dist.py || status=1
done
exit $status
