"""Recordings and the learners from Python: the same weights and figures as `fuselab learn --json`."""
import json

import numpy as np
import pytest

import fuselab
from conftest import fuselab_cli


def test_read_recording_gives_every_column_as_an_array(narrow_recording):
    rec = fuselab.read_recording(str(narrow_recording))
    header = narrow_recording.read_text().splitlines()[0].split(",")
    assert list(rec) == header
    rows = len(narrow_recording.read_text().splitlines()) - 1
    for name, column in rec.items():
        assert column.shape == (rows,) and column.dtype == np.float64, name
    # the first row's numbers, read back exactly
    first = narrow_recording.read_text().splitlines()[1].split(",")
    for name, text in zip(header, first):
        if text == "":
            assert np.isnan(rec[name][0]), name
        else:
            assert rec[name][0] == float(text), name


@pytest.mark.parametrize("method", [None, "knee", "paper", "lsq", "median"])
def test_learn_gives_what_learn_json_gives(narrow_recording, tmp_path, method):
    args = ["learn", str(narrow_recording), "--behaviors", "avoid,wander", "--json"]
    if method:
        args += ["--method", method]
    cli = fuselab_cli(*args, cwd=tmp_path)
    assert cli.returncode == 0, cli.stderr
    got = fuselab.learn(str(narrow_recording), ["avoid", "wander"], method=method)
    assert got == json.loads(cli.stdout)
    if method is None:
        assert got["method"] == fuselab.default_method


def test_learn_refuses_what_the_command_line_refuses(narrow_recording, tmp_path):
    with pytest.raises(fuselab.InputError, match="at least two behaviors"):
        fuselab.learn(str(narrow_recording), ["avoid"])
    with pytest.raises(fuselab.InputError, match="attract"):
        fuselab.learn(str(narrow_recording), ["avoid", "attract"])
    with pytest.raises(fuselab.InputError, match="method"):
        fuselab.learn(str(narrow_recording), ["avoid", "wander"], method="guess")
    with pytest.raises(fuselab.InputError, match="cannot read file"):
        fuselab.read_recording(str(tmp_path / "missing.csv"))
