"""Shared fixtures: the example case and the command line to compare with.

The CLI is the workspace's release binary (tools/test-all builds it), or
the one named by LIFTPROP_BIN.
"""

import json
import os
import subprocess
from pathlib import Path

import pytest

import liftprop

ROOT = Path(__file__).resolve().parents[3]


def cli_bin() -> str:
    b = os.environ.get("LIFTPROP_BIN", str(ROOT / "target" / "release" / "liftprop"))
    if not Path(b).is_file():
        pytest.fail(f"the liftprop binary {b} is missing: run cargo build --release first")
    return b


def cli_json(*args: str) -> dict:
    p = subprocess.run([cli_bin(), *args, "--json"], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    return json.loads(p.stdout)


def without_times(d):
    """The document with the measured times (elapsed_s, time_ratio) set to 0."""
    if isinstance(d, dict):
        return {
            k: 0 if k in ("elapsed_s", "time_ratio") else without_times(v)
            for k, v in d.items()
        }
    if isinstance(d, list):
        return [without_times(x) for x in d]
    return d


@pytest.fixture(scope="session")
def example() -> liftprop.Case:
    return liftprop.Case.example()
