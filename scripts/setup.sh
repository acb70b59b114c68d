#!/usr/bin/env bash
# Installs what meshseq needs and builds it, doing only what is missing:
#   Debian/Ubuntu packages (compiler, CMake, CGAL, Eigen, Catch2, Python venv),
#   a virtual environment in .venv, the build tools, and meshseq itself (built in
#   build/skb, with the C++ unit tests when MESHSEQ_BUILD_TESTS=ON).
# Sourced by demo.sh and test.sh; safe to run again.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"

need=()
for pkg in build-essential cmake libcgal-dev libeigen3-dev catch2 python3-venv python3-dev; do
  dpkg -s "$pkg" >/dev/null 2>&1 || need+=("$pkg")
done
if ((${#need[@]})); then
  echo "setup: installing ${need[*]}" >&2
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${need[@]}" >/dev/null
fi

python="${PYTHON:-python3}"
if [ ! -x .venv/bin/python ]; then
  echo "setup: creating .venv" >&2
  "$python" -m venv .venv
fi
. .venv/bin/activate
python -m pip install -q --upgrade pip >/dev/null 2>&1 || true
python - 2>/dev/null <<'PY' || python -m pip install -q "scikit-build-core>=0.10" "pybind11>=2.10" numpy scipy pytest
import importlib, sys
for m in ("scikit_build_core", "pybind11", "numpy", "scipy", "pytest"):
    importlib.import_module(m)
PY

tests="${MESHSEQ_BUILD_TESTS:-OFF}"
echo "setup: building meshseq (C++ tests: $tests)" >&2
python -m pip install -q --no-build-isolation --no-deps \
  -Cbuild-dir=build/skb -Ccmake.define.MESHSEQ_BUILD_TESTS="$tests" . 
