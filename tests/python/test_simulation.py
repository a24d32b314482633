"""A Simulation stepped from Python: the same bytes as `fuselab drive`, sensors as views on FuseLab's
buffers, the GIL released while it steps, bad input as fuselab.InputError."""
import json
import math
import threading

import numpy as np
import pytest

import fuselab
from conftest import SCENARIO1, fuselab_cli


def corridor_sim(duration_s=5.0, seed=1):
    world = fuselab.load_world(SCENARIO1)
    sim = fuselab.Simulation(world, fuselab.load_robot(), start=(0.5, -3, 0), seed=seed, duration_s=duration_s)
    sim.add_behavior("avoid", 1)
    sim.add_behavior("wander", 12)
    sim.use_controller()
    return sim


def test_a_drive_stepped_tick_by_tick_is_the_command_lines_drive(tmp_path):
    sim = corridor_sim(duration_s=5.0)
    ticks = 0
    while sim.end_reason == "running":
        sim.step()
        ticks += 1
    r = fuselab_cli("drive", SCENARIO1, "--start", "0.5,-3,0", "--weights", "avoid=1,wander=12", "--duration", "5",
                    "--out", "d", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert sim.trajectory_csv() == (tmp_path / "d" / "trajectory.csv").read_text()
    outcome = json.loads((tmp_path / "d" / "outcome.json").read_text())
    del outcome["provenance"]
    assert sim.outcome == outcome
    assert sim.end_reason == outcome["end"] == "duration"
    assert ticks == 50  # 5 s of 0.1 s control ticks
    assert sim.time == pytest.approx(5.0)
    # the pose is the outcome's final pose, and the trajectory's last row
    assert sim.pose == (outcome["final"]["x_m"], outcome["final"]["y_m"], outcome["final"]["yaw_rad"])
    traj = sim.trajectory
    assert traj.shape[1] == 6 and traj.dtype == np.float64


def test_run_to_the_end_and_step_n_give_the_same_run():
    a = corridor_sim(duration_s=3.0)
    a.run()
    b = corridor_sim(duration_s=3.0)
    b.step(7)
    b.run(1.0)
    assert b.end_reason == "running" and b.time == pytest.approx(1.7)
    b.step(1000)  # stops at the run's end
    assert a.trajectory_csv() == b.trajectory_csv()
    assert a.state_hash == b.state_hash


def test_a_fixed_command_drives_the_distance_it_asks_for():
    # 0.2 m/s straight ahead for 2 s from rest: the wheels' ramp makes it a little short of 0.4 m
    world = fuselab.load_world(SCENARIO1)
    sim = fuselab.Simulation(world, fuselab.load_robot(), start=(0.5, -3, 0), seed=1)
    sim.command(0.2, 0.0)
    sim.run(2.0)
    x, y, yaw = sim.pose
    assert 0.3 < x - 0.5 <= 0.4 + 1e-3
    assert abs(y + 3) < 0.01 and abs(yaw) < 0.01


def test_the_laser_is_a_view_on_fuselabs_buffer_not_a_copy():
    sim = corridor_sim()
    sim.step()
    ranges = sim.laser.ranges
    pointer = ranges.__array_interface__["data"][0]
    first = ranges.copy()
    sim.step(3)
    assert sim.laser.ranges.__array_interface__["data"][0] == pointer, "the buffer moved between ticks"
    assert ranges.__array_interface__["data"][0] == pointer
    assert not np.array_equal(ranges, first), "the view did not follow the new scan"
    assert np.array_equal(ranges, sim.laser.ranges)
    assert not ranges.flags.writeable
    assert ranges.shape == sim.laser.angles.shape == sim.laser.intensities.shape == (181,)
    # the angles are the laser's bearings: -90 to 90 degrees in 1 degree steps
    assert sim.laser.angles[0] == pytest.approx(-math.pi / 2) and sim.laser.angles[-1] == pytest.approx(math.pi / 2)
    assert np.all((ranges >= 0) & (ranges <= sim.laser.max_range))
    assert sim.sonar.shape == (16,)
    assert sim.behavior_vectors.shape == (2, 2)
    assert sim.behavior_names == ["avoid", "wander"]
    del sim  # the views keep the Simulation alive
    assert np.isfinite(ranges).all()


def test_two_simulations_in_two_threads_give_the_bytes_of_one_after_the_other():
    alone = [corridor_sim(duration_s=20.0, seed=s) for s in (1, 2)]
    for s in alone:
        s.run()
    pair = [corridor_sim(duration_s=20.0, seed=s) for s in (1, 2)]
    threads = [threading.Thread(target=s.run) for s in pair]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for a, b in zip(alone, pair):
        assert a.trajectory_csv() == b.trajectory_csv()
    assert alone[0].trajectory_csv() != alone[1].trajectory_csv(), "the seeds made no difference"


def test_behavior_settings_are_passed_as_the_experiment_yaml_would():
    world = fuselab.load_world(SCENARIO1)
    sim = fuselab.Simulation(world, fuselab.load_robot(), start=(0.5, -3, 0))
    sim.add_behavior("attract", 1, goal_ids=[1], magnitude=2.0)
    with pytest.raises(fuselab.InputError, match="unknown"):
        sim.add_behavior("attract", 1, no_such_setting=3)


@pytest.mark.parametrize("make, match", [
    (lambda: fuselab.load_world("/nonexistent/world.sdf"), r"^/nonexistent/world.sdf: cannot read file"),
    (lambda: fuselab.load_robot(config="/nonexistent/robot.yaml"), r"/nonexistent/robot.yaml"),
    (lambda: corridor_sim().add_behavior("flee", 1), r"flee"),
    (lambda: fuselab.Simulation(fuselab.load_world(SCENARIO1), fuselab.load_robot(), start=(500, 0, 0)),
     r"outside the world"),
    (lambda: fuselab.Simulation(fuselab.load_world(SCENARIO1), fuselab.load_robot(), start=(0, 0)),
     r"x_m, y_m, yaw_deg"),
    (lambda: corridor_sim().command(float("nan"), 0.0), r"finite"),
    (lambda: fuselab.Simulation(fuselab.load_world(SCENARIO1), fuselab.load_robot(), start=(0.5, -3, 0)).run(),
     r"nothing would end the run"),
])
def test_bad_input_raises_input_error_with_the_command_lines_message(make, match):
    with pytest.raises(fuselab.InputError, match=match) as e:
        make()
    assert isinstance(e.value, ValueError)
    assert "\n" not in str(e.value)


def test_a_bad_world_names_its_file_and_line(tmp_path):
    bad = tmp_path / "bad.sdf"
    bad.write_text('<?xml version="1.0"?>\n<sdf version="1.7">\n<world name="w">\n<model name="m"><static>true</static>'
                   '<link name="l"><collision name="c"><geometry><box><size>1 -2 1</size></box></geometry></collision>'
                   '</link></model>\n</world>\n</sdf>\n')
    with pytest.raises(fuselab.InputError, match=r"bad.sdf:4: .*box size must be a positive finite number"):
        fuselab.load_world(str(bad))
    cli = fuselab_cli("drive", str(bad), "--start", "0,0,0", "--cmd", "0,0", "--out", "o", cwd=tmp_path)
    assert cli.returncode == 2
    with pytest.raises(fuselab.InputError) as e:
        fuselab.load_world(str(bad))
    assert cli.stderr.strip() == "fuselab: " + str(e.value)


def test_pictures_are_height_by_width_by_three_bytes():
    sim = corridor_sim()
    sim.step(10)
    top = sim.overhead(width=400)
    assert top.dtype == np.uint8 and top.ndim == 3 and top.shape[2] == 3
    # scenario1.sdf's bounds with the snapshot's 0.5 m margin: 14.2 m x 9.4 m (tests/app/render_cli_test.cpp)
    assert abs(top.shape[1] - 400) <= 1 and abs(top.shape[0] - 400 * 9.4 / 14.2) <= 2
    assert len(np.unique(top.reshape(-1, 3), axis=0)) > 10, "a blank snapshot"
    frame = sim.camera_frame()
    assert frame.shape == (240, 320, 3) and frame.dtype == np.uint8  # config/pioneer3dx.yaml's camera
    assert frame.std() > 5, "a blank camera frame"
    assert sim.camera_frame(width=160, height=120).shape == (120, 160, 3)
    with pytest.raises(fuselab.InputError):
        sim.overhead(width=50)


def test_generated_worlds_are_the_command_lines(tmp_path):
    w = fuselab.world.corridors(widths=[0.8, 1.5], out=str(tmp_path / "c.sdf"))
    r = fuselab_cli("world", "corridors", "--widths", "0.8,1.5", "--out", "cli.sdf", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "c.sdf").read_text() == (tmp_path / "cli.sdf").read_text() == w.sdf
    assert w.path == str(tmp_path / "c.sdf") and w.name == "corridors"
    inline = fuselab.world.corridors(widths=[0.8, 1.5])
    assert inline.path == "<generated corridors>" and inline.sdf == w.sdf
    for make in (fuselab.world.gap, fuselab.world.fork, lambda: fuselab.world.arena(obstacles=5)):
        world = make()
        sim = fuselab.Simulation(world, fuselab.load_robot(), start=(-1.0, 0.0, 0.0) if world.name != "arena" else (0, 0, 0))
        sim.command(0.2, 0.0)
        sim.run(1.0)
    with pytest.raises(fuselab.InputError):
        fuselab.world.corridors(widths=[-1.0])
