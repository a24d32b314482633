"""docs/python.md's examples, each run as a user would run it: from a scratch folder, in a fresh
Debian python3 with the module on PYTHONPATH."""
import os
import re
import subprocess

import pytest

from conftest import SOURCE

DOC = (SOURCE / "docs" / "python.md").read_text()
EXAMPLES = dict(re.findall(r"```python\n# example: (\w+)\n(.*?)```", DOC, re.S))


def test_the_docs_hold_the_four_examples():
    assert sorted(EXAMPLES) == ["cloning", "laser", "learn", "random"]


def run(name, tmp_path):
    env = dict(os.environ, FUSELAB=str(SOURCE), MPLBACKEND="Agg", MPLCONFIGDIR=str(tmp_path / "mpl"))
    r = subprocess.run(["/usr/bin/python3", "-c", EXAMPLES[name]], cwd=tmp_path, env=env, capture_output=True, text=True,
                       timeout=600)
    assert r.returncode == 0, r.stderr
    return r.stdout


def test_laser_example_plots_the_scan(tmp_path):
    out = run("laser", tmp_path)
    png = (tmp_path / "laser.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 5000
    t, rest = out.split(" ", 1)
    assert float(t) == pytest.approx(5.0) and rest.strip().endswith("running")


def test_learn_example_learns_the_default_method(tmp_path):
    out = run("learn", tmp_path)
    assert out.startswith("knee {'avoid': 1.0, 'wander': ")


def test_cloning_example_prints_both_matrices(tmp_path):
    out = run("cloning", tmp_path).splitlines()
    assert out[0] == "cloned" and out[4] == "knee"
    # the default method's weights keep every narrow/medium/wide teacher's strategy at rep 1
    assert all(re.fullmatch(r"  (narrow|medium|wide) \[('(traversed|refused)', ){2}'(traversed|refused)'\]", line)
               for line in out[1:4] + out[5:8]), out


def test_random_example_runs(tmp_path):
    assert run("random", tmp_path).startswith("progress ")
