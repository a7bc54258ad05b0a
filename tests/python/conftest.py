"""Shared by the Python tests: the `trackride` binary they compare against (TRACKRIDE_BIN, which
scripts/test-all.sh sets to the release build)."""

import os
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]


def trackride_binary():
    path = os.environ.get("TRACKRIDE_BIN") or str(REPO / "target/release/trackride")
    if not Path(path).exists():
        pytest.skip(f"no trackride binary at {path} (scripts/test-all.sh builds it)")
    return path


@pytest.fixture(scope="session")
def cli():
    """Runs `trackride ARGS...`; returns the completed process (text output)."""

    def call(*args, cwd=None):
        return subprocess.run([trackride_binary(), *map(str, args)], capture_output=True, text=True, cwd=cwd)

    return call
