"""Shared fixtures: the `ferrocam` CLI of the same checkout, so that every comparison is
against figures the Rust side computes in the same test run."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[3]


def _cli() -> Path:
    given = os.environ.get("FERROCAM_CLI")
    if given:
        return Path(given)
    cargo = shutil.which("cargo")
    if cargo is None:
        pytest.fail("cargo is needed to build the ferrocam CLI the tests compare against")
    # Build (or find up to date) the debug binary of this checkout.
    subprocess.run([cargo, "build", "-q", "-p", "ferrocam-cli"], cwd=REPO, check=True)
    return REPO / "target" / "debug" / "ferrocam"


@pytest.fixture(scope="session")
def cli_path() -> Path:
    """The `ferrocam` binary of this checkout."""
    return _cli()


@pytest.fixture(scope="session")
def cli(cli_path):
    """Runs `ferrocam ARGS... --json` (or a plain command) and returns its stdout parsed as
    JSON lines: one object, or a list for several lines."""
    binary = cli_path

    def run(*args: str, cwd: Path | None = None):
        out = subprocess.run(
            [str(binary), *args], cwd=cwd or REPO, check=True, capture_output=True, text=True
        ).stdout
        objects = [json.loads(line) for line in out.splitlines() if line.strip()]
        return objects[0] if len(objects) == 1 else objects

    return run


@pytest.fixture(scope="session")
def repo() -> Path:
    return REPO
