#!/usr/bin/env bash
# Sets up meshseq with its C++ unit tests if needed, then runs every test:
# the C++ tests (ctest) and the Python tests (pytest).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
MESHSEQ_BUILD_TESTS=ON bash "$root/scripts/setup.sh"
. "$root/.venv/bin/activate"
cd "$root"
ctest --test-dir build/skb --output-on-failure
python -m pytest -q tests
