"""Shared fixtures: the repository root as the working folder, and the evsim command line to
compare the binding with."""

import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[3]
TESLA = "vehicles/tesla-model-3-lr-awd-2022.toml"
BOLT = "vehicles/chevrolet-bolt-ev-2017.toml"
DC = "vehicles/paper-dc-ev.toml"
CAMRY = "vehicles/toyota-camry-le-2.5-8at-2022.toml"


@pytest.fixture(autouse=True)
def at_root(monkeypatch):
    """Every test runs in the repository root, where the vehicle paths are."""
    monkeypatch.chdir(ROOT)


@pytest.fixture(scope="session")
def cli():
    """The `evsim` binary: $EVSIM_BIN if set (it must exist), else the workspace's debug build,
    brought up to date first (a no-op after `cargo test --workspace`), so that it is never an
    older evsim than the binding."""
    given = os.environ.get("EVSIM_BIN")
    if given:
        path = pathlib.Path(given)
        assert path.is_file(), f"EVSIM_BIN={given} is not a file"
        return path
    subprocess.run(["cargo", "build", "-q", "-p", "evsim-cli"], cwd=ROOT, check=True)
    return ROOT / "target" / "debug" / "evsim"


def run_cli(cli, *args):
    """Runs the command line in the repository root; fails the test on a non-zero exit."""
    done = subprocess.run([str(cli), *map(str, args)], cwd=ROOT, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    return done
