"""Experiments from Python: the demonstrations `fuselab demo` records, validation starts driven by a
controller of one's own and judged by the experiment's judges, and `fuselab run` through run_experiment."""
import csv
import io
import json
import math

import pytest

import fuselab
from conftest import SOURCE, fuselab_cli

SCENARIO1 = str(SOURCE / "config" / "scenario1.yaml")
SCENARIO2 = str(SOURCE / "config" / "scenario2.yaml")

# The command mapping of docs/robot.md with config/pioneer3dx.yaml's constants (FuseLab's defaults):
# forward in the front zone, reverse in the rear one, turning in place at the sides.
V_FWD, V_REV, OMEGA_TURN, K_OMEGA, EPSILON, OMEGA_MAX = 0.3, 0.15, math.radians(45), 1.0, 1e-9, math.radians(300)


def fused_controller(weights):
    """FuseLab's controller written from docs/: the weighted sum of the behaviors' vectors, then the
    command mapping. No FuseLab code is called."""
    def control(obs):
        fx = fy = 0.0
        for w, (x, y) in zip(weights, obs["behavior_vectors"]):
            fx += w * x
            fy += w * y
        norm = math.hypot(fx, fy)
        if not norm >= EPSILON or norm == 0.0:
            return (0.0, 0.0)
        theta = math.atan2(fy, fx)
        cap = lambda w: min(max(w, -OMEGA_MAX), OMEGA_MAX)  # noqa: E731
        if fx >= abs(fy):
            return (V_FWD, cap(K_OMEGA * theta))
        if -fx >= abs(fy):
            return (-V_REV, cap(K_OMEGA * (theta - math.copysign(math.pi, theta))))
        return (0.0, OMEGA_TURN if theta > 0 else -OMEGA_TURN)
    return control


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """`fuselab run --reps 1` of scenarios 1 and 2: their validation.csv rows and learned weights."""
    out = {}
    for yaml in (SCENARIO1, SCENARIO2):
        folder = tmp_path_factory.mktemp("run")
        r = fuselab_cli("run", yaml, "--reps", "1", "--jobs", "2", "--no-snapshots", "--out", str(folder / "o"), cwd=folder)
        assert r.returncode == 0, r.stderr
        rows = list(csv.DictReader(io.StringIO((folder / "o" / "validation.csv").read_text())))
        results = json.loads((folder / "o" / "results.json").read_text())
        out[yaml] = (rows, results, folder / "o")
    return out


@pytest.mark.parametrize("yaml", [SCENARIO1, SCENARIO2])
def test_fuselabs_weights_and_a_python_fused_controller_get_the_runs_outcomes(yaml, runs):
    x = fuselab.load_experiment(yaml)
    rows, _, _ = runs[yaml]
    demos = fuselab.demonstrations(x, reps=1)
    assert [d["demo"] for d in demos] == x.demonstrations
    for d in demos:
        weights = d["weights"][x.default_method]
        expected = [r for r in rows if r["demo"] == d["demo"] and r["method"] == x.default_method]
        assert len(expected) == len(x.starts)
        by_weights = fuselab.validate(x, weights, d["demo"])
        by_python = fuselab.validate(x, fused_controller(weights), d["demo"])
        for e, w, p in zip(expected, by_weights, by_python):
            assert (w["start"], w["expected"], w["observed"], w["success"]) == \
                   (e["start"], e["expected"], e["observed"], int(e["success"])), "FuseLab's controller from Python"
            assert p["observed"] == w["observed"], f"the Python controller from {p['start']}"
            assert set(p) == set(csv.DictReader(io.StringIO("scenario,demo,rep,method,start,expected,observed,success\n")).fieldnames)


def test_standing_still_is_refused_or_stopped():
    # scenario 1's starts are corridor starts (refused when not traversed), scenario 2's goal starts
    for row in fuselab.validate(SCENARIO1, lambda obs: (0.0, 0.0), "narrow"):
        assert row["observed"] == "refused", row
    s2 = fuselab.load_experiment(SCENARIO2)
    for row in fuselab.validate(s2, lambda obs: (0.0, 0.0), s2.demonstrations[0]):
        assert row["observed"] == "stopped", row


def test_the_observation_holds_what_the_docs_say():
    seen = []

    def look(obs):
        seen.append(obs)
        return (0.3, 0.0)
    x = fuselab.load_experiment(SCENARIO1)
    fuselab.validate(x, look, "narrow")
    obs = seen[0]
    assert set(obs) == {"time_s", "pose", "laser_ranges", "laser_intensities", "laser_angles", "sonar", "fiducials",
                        "behaviors", "behavior_vectors"}
    assert obs["laser_ranges"].shape == (181,) and obs["sonar"].shape == (16,)
    assert obs["behavior_vectors"].shape == (2, 2) and obs["behaviors"] == ["avoid", "wander"]
    assert seen[1]["time_s"] == pytest.approx(seen[0]["time_s"] + 0.1)


class Stop(Exception):
    pass


def test_an_exception_in_a_controller_propagates_as_itself(tmp_path):
    def broken(obs):
        if obs["time_s"] > 1.0:
            raise Stop("from the controller")
        return (0.3, 0.0)
    with pytest.raises(Stop, match="from the controller") as e:
        fuselab.validate(SCENARIO1, broken, "narrow")
    assert any(t.name == "broken" for t in e.traceback)
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("answer, match", [
    ((0.3,), "must return"), ("fast", "must return"), ((float("nan"), 0.0), "finite"), ((0.1, 0.2, 0.3), "must return"),
])
def test_a_controller_that_answers_wrongly_is_input_error(answer, match):
    with pytest.raises(fuselab.InputError, match=match):
        fuselab.validate(SCENARIO1, lambda obs: answer, "narrow")


def test_validate_refuses_what_it_cannot_run():
    with pytest.raises(fuselab.InputError, match="narrow, medium, wide"):
        fuselab.validate(SCENARIO1, [1.0, 2.0], "nowhere")
    with pytest.raises(fuselab.InputError, match="2 weights"):
        fuselab.validate(SCENARIO1, [1.0], "narrow")
    with pytest.raises(fuselab.InputError, match="cannot read file"):
        fuselab.load_experiment("/nonexistent/experiment.yaml")


def test_a_malformed_experiment_names_its_file_and_line(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: x\nbehaviors: [avoid, wander\n")
    with pytest.raises(fuselab.InputError, match=r"bad.yaml:\d+: "):
        fuselab.load_experiment(str(bad))
    cli = fuselab_cli("run", str(bad), "--out", "o", cwd=tmp_path)
    assert cli.returncode == 2
    with pytest.raises(fuselab.InputError) as e:
        fuselab.load_experiment(str(bad))
    assert cli.stderr.strip() == "fuselab: " + str(e.value)


def test_demonstrations_are_the_recordings_fuselab_demo_writes(tmp_path):
    d = fuselab.demonstrations(SCENARIO1, reps=2, demo="medium")
    assert [(x["demo"], x["rep"]) for x in d] == [("medium", 1), ("medium", 2)]
    for item in d:
        r = fuselab_cli("demo", SCENARIO1, "--demo", "medium", "--rep", str(item["rep"]), "--out", f"d{item['rep']}",
                        cwd=tmp_path)
        assert r.returncode == 0, r.stderr
        assert item["recording_csv"] == (tmp_path / f"d{item['rep']}" / "recording.csv").read_text()
        assert item["recording"]["t_s"].shape[0] == item["recording_csv"].count("\n") - 1
    assert d[0]["recording_csv"] != d[1]["recording_csv"], "the repetitions' teacher seeds made no difference"


def test_run_experiment_gives_fuselab_runs_results(runs, tmp_path):
    _, results, _ = runs[SCENARIO1]
    got = fuselab.run_experiment(SCENARIO1, reps=1, jobs=2, out=tmp_path / "o")
    for r in (got, results):
        r.pop("provenance", None)
    assert got == results
    assert (tmp_path / "o" / "validation.csv").is_file()
    with pytest.raises(fuselab.InputError, match="not empty|--force"):
        fuselab.run_experiment(SCENARIO1, reps=1, out=tmp_path / "o")


def test_generalize_gives_the_runs_generalization_rows(runs):
    x = fuselab.load_experiment(SCENARIO1)
    _, _, folder = runs[SCENARIO1]
    rows = list(csv.DictReader(io.StringIO((folder / "generalization.csv").read_text())))
    assert rows, "scenario 1 has a generalization section"
    d = fuselab.demonstrations(x, reps=1, demo="medium")[0]
    weights = d["weights"][x.default_method]
    expected = [r for r in rows if r["demo"] == "medium" and r["rep"] == "1"]
    got = fuselab.generalize(x, weights, "medium")
    assert [(g["width_m"], g["expected"], g["observed"], g["success"], g["judged"]) for g in got] == \
           [(float(e["width_m"]), e["expected"], e["observed"], int(e["success"]), int(e["judged"])) for e in expected]
    by_python = fuselab.generalize(x, fused_controller(weights), "medium", widths=[0.9, 1.6])
    by_weights = fuselab.generalize(x, weights, "medium", widths=[0.9, 1.6])
    assert [g["observed"] for g in by_python] == [g["observed"] for g in by_weights]
    assert [g["expected"] for g in by_weights] == ["refused", "traversed"]  # demonstrated at 1.2 m, band 0.1 m
    with pytest.raises(fuselab.InputError):
        fuselab.generalize(x, weights, "medium", widths=[0.1])  # narrower than the robot
    with pytest.raises(fuselab.InputError, match="no generalization section"):
        fuselab.generalize(SCENARIO2, [1.0, 1.0, 1.0][:len(fuselab.load_experiment(SCENARIO2).behaviors)],
                           fuselab.load_experiment(SCENARIO2).demonstrations[0])
