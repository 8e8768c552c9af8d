"""Shared fixtures: the CLI binary the Python results are compared with.

scripts/test-python builds it and passes its path in SOSMC_CLI; without it the
tests look in target/ (debug, then release, then fast) and skip those that need it.
"""

from __future__ import annotations

import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[3]


@pytest.fixture(scope="session")
def cli() -> str:
    exe = os.environ.get("SOSMC_CLI")
    if exe:
        return exe
    for profile in ["debug", "release", "fast"]:
        p = ROOT / "target" / profile / "sosmc"
        if p.exists():
            return str(p)
    pytest.skip("no sosmc CLI binary (set SOSMC_CLI or cargo build -p sosmc-cli)")


def run_cli(cli: str, *args: str) -> str:
    out = subprocess.run([cli, *args], capture_output=True, text=True)
    assert out.returncode in (0, 3), f"{cli} {' '.join(args)}: exit {out.returncode}\n{out.stderr}"
    return out.stdout
