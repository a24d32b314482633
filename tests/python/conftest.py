"""The Python module's tests (docs/python.md), run by ctest with PYTHONPATH on the build's python/
folder: FUSELAB_BINARY is the command line they compare against, FUSELAB_SOURCE_DIR the source tree."""
import os
import pathlib
import subprocess

import pytest

SOURCE = pathlib.Path(os.environ["FUSELAB_SOURCE_DIR"])
BINARY = os.environ["FUSELAB_BINARY"]
SCENARIO1 = str(SOURCE / "worlds" / "scenario1.sdf")


def fuselab_cli(*args, cwd):
    """Runs the fuselab command line; gives the finished process (stdout and stderr as text)."""
    return subprocess.run([BINARY, *args], cwd=cwd, capture_output=True, text=True, timeout=600)


@pytest.fixture(scope="session")
def narrow_recording(tmp_path_factory):
    """Scenario 1's narrow demonstration, recorded by `fuselab demo`."""
    out = tmp_path_factory.mktemp("demo")
    r = fuselab_cli("demo", str(SOURCE / "config" / "scenario1.yaml"), "--demo", "narrow", "--out", str(out / "d"), cwd=out)
    assert r.returncode == 0, r.stderr
    return out / "d" / "recording.csv"
