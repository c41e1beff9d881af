"""Fixtures shared by the test files."""

import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def croc_bin():
    """The `croc` command: $CROC_BIN, else built here."""
    given = os.environ.get("CROC_BIN")
    if given:
        return given
    subprocess.run(
        ["cargo", "build", "--release", "-q", "-p", "croc-cli"], cwd=ROOT, check=True
    )
    # Where cargo put it: $CARGO_TARGET_DIR when set.
    target = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    return str(target / "release" / "croc")
