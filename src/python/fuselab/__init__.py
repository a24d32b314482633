"""FuseLab from Python: worlds, robots, a Simulation stepped tick by tick with its sensors as numpy
arrays, recordings, the learners, and the experiments' validation starts driven by a controller of
your own and judged by the experiments' judges (docs/python.md). Units are FuseLab's: metres,
seconds, radians (degrees only in a Simulation's start yaw, as on the command line)."""

import json
import os
import pathlib
import shutil
import subprocess
import tempfile

from ._fuselab import (  # noqa: F401
    Experiment,
    InputError,
    Laser,
    Robot,
    RunError,
    Simulation,
    World,
    __version__,
    default_method,
    demonstration_simulation,
    demonstrations,
    generalize,
    known_behaviors,
    learn,
    load_experiment,
    load_robot,
    load_world,
    read_recording,
    validate,
)

__all__ = [
    "Experiment", "InputError", "Laser", "Robot", "RunError", "Simulation", "World", "default_method",
    "demonstration_simulation", "demonstrations", "envs", "executable", "generalize", "known_behaviors", "learn", "load_experiment", "load_robot", "load_world",
    "read_recording", "run_experiment", "validate", "world",
]


def executable():
    """The `fuselab` executable that run_experiment starts: $FUSELAB_EXECUTABLE, else the one beside this
    package (PREFIX/bin/fuselab for an installed package, build/<preset>/fuselab in a build folder),
    else the first `fuselab` on PATH."""
    given = os.environ.get("FUSELAB_EXECUTABLE")
    if given:
        return given
    here = pathlib.Path(__file__).resolve().parent
    candidates = [here.parent.parent / "fuselab"]  # build/<preset>/python/fuselab -> build/<preset>/fuselab
    if len(here.parents) > 3:
        candidates.insert(0, here.parents[3] / "bin" / "fuselab")  # PREFIX/lib/python3/dist-packages/fuselab
    for c in candidates:
        if c.is_file() and os.access(c, os.X_OK):
            return str(c)
    found = shutil.which("fuselab")
    if found:
        return found
    raise RunError("the fuselab executable was not found: set FUSELAB_EXECUTABLE")


def run_experiment(yaml, reps=1, jobs=1, out=None, seed=None):
    """Runs an experiment as `fuselab run YAML --reps REPS --jobs JOBS --out OUT` does and gives its
    results.json as a dict. The run is the `fuselab` executable's (executable()): its workers are processes
    of its own, and this Python process is never forked. With `out` None the outputs go to a temporary
    folder that is removed afterwards; otherwise `out` must be new or empty, as on the command line.
    Bad input raises InputError with the command line's message, a failed run RunError."""
    if not isinstance(reps, int) or reps < 1:
        raise InputError(f"reps: must be a whole number >= 1, got {reps!r}")
    if not isinstance(jobs, int) or jobs < 1:
        raise InputError(f"jobs: must be a whole number >= 1, got {jobs!r}")
    with tempfile.TemporaryDirectory(prefix="fuselab-run-") as tmp:
        folder = str(out) if out is not None else os.path.join(tmp, "run")
        cmd = [executable(), "run", str(yaml), "--reps", str(reps), "--jobs", str(jobs), "--out", folder]
        if seed is not None:
            cmd += ["--seed", str(seed)]
        r = subprocess.run(cmd, stdin=subprocess.DEVNULL, capture_output=True, text=True)
        message = r.stderr.strip().splitlines()[-1] if r.stderr.strip() else f"exit code {r.returncode}"
        if message.startswith("fuselab: "):
            message = message[len("fuselab: "):]
        if r.returncode == 2:
            raise InputError(message)
        if r.returncode != 0:
            raise RunError(message)
        with open(os.path.join(folder, "results.json"), encoding="utf-8") as f:
            return json.load(f)


from ._fuselab import world  # noqa: E402,F401  (fuselab.world.corridors, gap, fork, arena)
from . import envs  # noqa: E402,F401  (envs uses the names above)
