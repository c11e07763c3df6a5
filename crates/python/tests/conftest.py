"""The CLI the package is checked against: FUZZYFACE_BIN, else the clone's
release build (scripts/test builds both from the same sources)."""

import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[3]


def cli_path():
    return os.environ.get("FUZZYFACE_BIN") or str(ROOT / "target" / "release" / "fuzzyface")


@pytest.fixture(scope="session")
def cli():
    path = cli_path()
    assert os.access(path, os.X_OK), f"{path}: no fuzzyface binary (cargo build --release, or set FUZZYFACE_BIN)"

    def run(*args, stdin=None):
        p = subprocess.run([path, *args], input=stdin, capture_output=True, text=True)
        assert p.returncode == 0, f"fuzzyface {' '.join(args)}: {p.stderr}"
        return p.stdout

    return run
