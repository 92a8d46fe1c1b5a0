#!/usr/bin/env bash
# Install everything the tests need on a fresh Debian machine with Python 3.11, then
# run the whole test suite. Used as-is by CI (.ci/run). Extra arguments go to pytest.
set -euo pipefail
cd "$(dirname "$0")/.."

# POV-Ray 3.7 is the golden-image oracle: install it where it is missing.
if ! command -v povray >/dev/null 2>&1; then
  if [ "$(id -u)" = 0 ]; then
    echo "installing POV-Ray (apt-get install -y povray)"
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq povray >/dev/null
  else
    echo "POV-Ray is not installed and this is not root: run 'sudo apt-get install -y povray'." >&2
    echo "The tests that need POV-Ray will be skipped." >&2
  fi
fi

# Headless Chromium opens the HTML reports in the report tests (Debian's package, as root).
if ! command -v chromium >/dev/null 2>&1; then
  if [ "$(id -u)" = 0 ]; then
    echo "installing Chromium (apt-get install -y chromium)"
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null
  else
    echo "Chromium is not installed and this is not root: run 'sudo apt-get install -y chromium'." >&2
    echo "The tests that open reports in a browser will be skipped." >&2
  fi
fi

python3 -m venv .venv
.venv/bin/python -m pip install -q --upgrade pip
.venv/bin/python -m pip install -q -e '.[test,plots,mitsuba,report,campaign]'
.venv/bin/python -m pytest -n 2 "$@"
