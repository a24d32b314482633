"""`import fuselab` from the build folder and from an install prefix (docs/python.md)."""
import os
import subprocess
import sys

import fuselab
from conftest import SCENARIO1

NAMES = ["InputError", "RunError", "World", "Robot", "Laser", "Simulation", "load_world", "load_robot",
         "read_recording", "learn", "known_behaviors", "default_method", "__version__"]


def test_every_name_is_reachable_from_the_package():
    for name in NAMES:
        assert hasattr(fuselab, name), name
    assert issubclass(fuselab.InputError, ValueError)
    assert issubclass(fuselab.RunError, RuntimeError)
    assert fuselab.known_behaviors() == ["avoid", "wander", "attract", "sonar_avoid", "random"]


def python_with(path, code, cwd):
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PYTHONPATH"] = str(path)
    env["PYTHONDONTWRITEBYTECODE"] = "1"
    return subprocess.run(["/usr/bin/python3", "-c", code, SCENARIO1], env=env, cwd=cwd, capture_output=True,
                          text=True, timeout=120)


CHECK = ("import fuselab, sys; print(fuselab.__file__); "
         "print(fuselab.load_world(sys.argv[1]).name)")


def test_import_from_the_build_folder(tmp_path):
    build_python = os.path.join(os.environ["FUSELAB_BUILD_DIR"], "python")
    r = python_with(build_python, CHECK, tmp_path)
    assert r.returncode == 0, r.stderr
    file, name = r.stdout.split()
    assert file.startswith(build_python)
    assert name == "scenario1"


def test_import_from_an_install_prefix(tmp_path):
    prefix = tmp_path / "prefix"
    r = subprocess.run(["cmake", "--install", os.environ["FUSELAB_BUILD_DIR"], "--prefix", str(prefix)],
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    site = prefix / "lib" / "python3" / "dist-packages"
    assert (site / "fuselab" / "__init__.py").is_file()
    r = python_with(site, CHECK, tmp_path)
    assert r.returncode == 0, r.stderr
    file, name = r.stdout.split()
    assert file.startswith(str(site)), "imported another fuselab than the installed one"
    assert name == "scenario1"
    # without PYTHONPATH a prefix other than /usr is not on Debian's path: the docs say to set it
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    r = subprocess.run(["/usr/bin/python3", "-c", "import fuselab"], env=env, cwd=tmp_path, capture_output=True,
                       text=True, timeout=120)
    if not os.path.exists("/usr/lib/python3/dist-packages/fuselab"):
        assert r.returncode != 0
    assert sys.executable  # the tests themselves run under Debian's python3 (ctest's command)
