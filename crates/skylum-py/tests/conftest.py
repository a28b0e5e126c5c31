"""Shared fixtures: the repository root, the `skylum` command line, the measured data."""

import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[3]


@pytest.fixture(scope="session")
def root():
    return ROOT


@pytest.fixture(scope="session")
def cli():
    """The `skylum` binary: $SKYLUM_CLI, or the workspace's release build (built if missing).

    The comparisons with the command line are part of what this suite checks, so a missing
    binary is built, never skipped."""
    path = os.environ.get("SKYLUM_CLI")
    if path:
        return path
    exe = ROOT / "target" / "release" / "skylum"
    if not exe.exists():
        subprocess.run(
            ["cargo", "build", "--release", "-p", "skylum-cli"], cwd=ROOT, check=True
        )
    return str(exe)


def run_cli(cli, args, stdin=None):
    return subprocess.run(
        [cli, *args], input=stdin, capture_output=True, text=True, check=False
    )


@pytest.fixture(scope="session")
def kider_root():
    """The Kider et al. 2014 captures of ../shared/data/kider2014 (beside the repository), or
    $SKYLUM_KIDER; the tests that need them are skipped when the folder is absent."""
    p = os.environ.get("SKYLUM_KIDER")
    cands = [pathlib.Path(p)] if p else []
    cands += [ROOT.parent / "shared" / "data" / "kider2014", pathlib.Path("/work/shared/data/kider2014")]
    for c in cands:
        if c.is_dir() and any(c.iterdir()):
            return c
    pytest.skip("no Kider et al. 2014 captures (../shared/data/kider2014 is absent)")
