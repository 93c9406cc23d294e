#!/usr/bin/env bash
# Optional extras for tools/bench_methods.py and tools/mitsuba_check.py (needs the network; the test
# suite does not use any of this: tools/flip.py is its FLIP). Idempotent.
#   - build/venv: a venv over Debian's python3 (keeps python3-numpy / python3-matplotlib) with
#     flip-evaluator (NVIDIA's FLIP, to cross-check tools/flip.py) and mitsuba (Mitsuba 3).
#   - libllvm19: Mitsuba's LLVM variant aborts on Debian 12's LLVM 15 ("Cannot select: fmaximum");
#     tools/mitsuba_check.py sets DRJIT_LIBLLVM_PATH to libLLVM-19.
set -euo pipefail
cd "$(dirname "$0")/.."
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
if ! dpkg -s python3-venv libllvm19 >/dev/null 2>&1; then
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -q
  $SUDO apt-get install -y -q --no-install-recommends python3-venv libllvm19
fi
if [ ! -x build/venv/bin/python ]; then
  /usr/bin/python3 -m venv --system-site-packages build/venv
fi
build/venv/bin/pip install -q flip-evaluator mitsuba
build/venv/bin/python -c "import flip_evaluator, mitsuba; print('setup_bench: flip_evaluator and mitsuba', mitsuba.__version__, 'ready in build/venv')"
