#!/usr/bin/env bash
# Sets up meshseq if needed, then segments the built-in generated sequence into OUT
# (default out/demo) and prints its agreement with the ground truth.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/setup.sh"
. "$root/.venv/bin/activate"
meshseq demo -o "${1:-$root/out/demo}"
