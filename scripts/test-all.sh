#!/usr/bin/env bash
# The whole test suite: the Rust workspace, then the Python-driven tests (reference scripts, the
# Python package, FMPy, headless-browser checks). Installs what those need on a fresh machine:
# a venv under target/venv with the packages of scripts/requirements-test.txt, and Debian's
# chromium when a browser test is present.
set -euo pipefail
cd "$(dirname "$0")/.."
# A fresh clone gains nothing from incremental caches, and they would double the target folder.
export CARGO_INCREMENTAL=0

# Debian's chromium for the headless-browser tests (Rust: crates/trackride/tests/view_cli.rs;
# Python: tests/python/test_*browser*.py, test_view*.py); without it those tests skip.
ensure_chromium() {
  if ! command -v chromium >/dev/null 2>&1; then
    echo "== installing Debian's chromium for the browser tests"
    if [ "$(id -u)" = 0 ]; then
      (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null) ||
        echo "chromium could not be installed: the browser tests will skip"
    else
      echo "not root: chromium cannot be installed here; the browser tests will skip"
    fi
  fi
}
if [ -e crates/trackride/tests/view_cli.rs ] || compgen -G "tests/python/test_*browser*.py" >/dev/null ||
  compgen -G "tests/python/test_view*.py" >/dev/null; then
  ensure_chromium
fi

echo "== cargo test --workspace"
cargo test --workspace

venv=target/venv
ensure_venv() {
  if [ ! -x "$venv/bin/python" ]; then
    python3 -m venv "$venv"
  fi
  "$venv/bin/python" -m pip install --quiet --upgrade pip
  "$venv/bin/python" -m pip install --quiet -r scripts/requirements-test.txt
}

# Python tests live under tests/python (pytest); each installs nothing itself.
if compgen -G "tests/python/test_*.py" >/dev/null; then
  ensure_venv
  # the binary the Python tests drive, and beside it libtrackride_fmu.so, the library
  # `trackride fmu export` packs (tests/python/test_fmu.py)
  echo "== cargo build --release -p trackride -p trackride-fmu"
  cargo build --release -p trackride -p trackride-fmu
  echo "== pip install ./python (the trackride Python package, README's instruction)"
  "$venv/bin/python" -m pip install --quiet ./python
  echo "== pytest tests/python"
  TRACKRIDE_BIN="$PWD/target/release/trackride" "$venv/bin/python" -m pytest -q tests/python
fi
