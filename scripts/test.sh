#!/usr/bin/env bash
# Install everything the tests need on a fresh Debian machine with Python 3.11, then
# run the whole test suite. Used as-is by CI (.ci/run). Extra arguments go to pytest.
set -euo pipefail
cd "$(dirname "$0")/.."

# Install a Debian package (as root) when its command is missing; otherwise say what to do.
need() {  # need COMMAND PACKAGE WHAT-NEEDS-IT
  if ! command -v "$1" >/dev/null 2>&1; then
    if [ "$(id -u)" = 0 ]; then
      echo "installing $2 (apt-get install -y $2)"
      apt-get update -qq
      DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "$2" >/dev/null
    else
      echo "$2 is not installed and this is not root: run 'sudo apt-get install -y $2'." >&2
      echo "$3 will be skipped." >&2
    fi
  fi
}
# The three installs below are independent and mostly wait on the disk and the network, so
# they run side by side (about a minute less on a fresh machine); each is waited for, and
# its failure fails this script, before the first test.
trap 'kill $(jobs -p) 2>/dev/null || true' EXIT  # an install that failed stops the others
# POV-Ray 3.7 is the golden-image oracle; headless Chromium opens the HTML reports.
(
  need povray povray "The tests that need POV-Ray"
  need chromium chromium "The tests that open reports in a browser"
) &
apt_job=$!
# The production renderers in a Python of their own: bpy 5.0.1 pins numpy < 2, and the
# tracer needs numpy >= 2 (float32 promotion, bit-identical images). Their adapters run
# each render in a child process of this interpreter (docs/peers.md).
(
  python3 -m venv .venv-peers
  .venv-peers/bin/python -m pip install -q --upgrade pip
  .venv-peers/bin/python -m pip install -q -e '.[cycles,luxcore]'
) &
peers_job=$!

python3 -m venv .venv
.venv/bin/python -m pip install -q --upgrade pip
.venv/bin/python -m pip install -q -e '.[test,plots,mitsuba,report,campaign,mutation]'
export OPTICS_CHECKS_PEER_PYTHON="$PWD/.venv-peers/bin/python"
# Byte-compile the project as an installed package is: an editable install writes no .pyc
# itself, and where PYTHONDONTWRITEBYTECODE is set (some sandboxes and CI images) every fresh
# process (each optics-checks run, CLI call, pytest child, Dask worker) would compile every
# module it imports from source again, ~0.85 CPU-s a run (docs/test-time.md).
.venv/bin/python -m compileall -q optics_checks reference_tracer safe_io benchmarks >/dev/null
# The same for pytest's assertion rewriting (the test modules, and optics_checks as a pytest11
# plugin): pytest writes its cache only where bytecode may be written, but reads it under
# PYTHONDONTWRITEBYTECODE too. Without it each xdist worker of every run, this one and each
# later quick loop, rewrites ~400 modules again: ~5 CPU-s a worker (docs/test-time.md).
env -u PYTHONDONTWRITEBYTECODE .venv/bin/python -m pytest --collect-only -q >/dev/null || true
wait "$apt_job"
wait "$peers_job"
.venv/bin/python -m pytest -n 2 "$@"

# Prove the declared mpmath and gmpy2 floors (pyproject.toml): install exactly them, rerun what
# uses mpmath (test_exact: the exact helpers call mpmath.libmp on raw values).
floor=$(sed -n 's/^ *"mpmath>=\([0-9.]*\)".*/\1/p' pyproject.toml)
gfloor=$(sed -n 's/^ *"gmpy2>=\([0-9.]*\)".*/\1/p' pyproject.toml)
echo "mpmath floor run: mpmath==${floor}, gmpy2==${gfloor}"
.venv/bin/python -m pip install -q "mpmath==${floor}" "gmpy2==${gfloor}"
.venv/bin/python -c "import mpmath, sys; sys.exit(mpmath.__version__.split('.')[:2] != '${floor}'.split('.')[:2])"
.venv/bin/python -c "import gmpy2, sys; sys.exit(gmpy2.version().split('.')[:2] != '${gfloor}'.split('.')[:2])"
.venv/bin/python -m pytest -n 2 -q tests/test_dependencies.py tests/optics_checks/test_exact.py tests/optics_checks/stability
