"""Allocation per tick from Python against tests/sim/step_allocation_test.cpp's bound for the step loop
(12 blocks in 100 steady ticks with the learner off): counted by a replacement operator new preloaded
into python3 (new_counter.cpp)."""
import os
import subprocess

from conftest import SOURCE

SCRIPT = """
import ctypes, fuselab
lib = ctypes.CDLL(None)
lib.fuselab_new_blocks.restype = ctypes.c_long
sim = fuselab.Simulation(fuselab.load_world(%r), fuselab.load_robot(), start=(0, 0, 0), seed=1, duration_s=100)
sim.add_behavior("avoid", 1)
sim.add_behavior("wander", 3)
sim.use_controller()
sim.step(20)  # the buffers reach their working size
lib.fuselab_count_new(1)
for _ in range(100):
    sim.step()
lib.fuselab_count_new(0)
single = lib.fuselab_new_blocks()
lib.fuselab_count_new(1)
sim.step(100)
lib.fuselab_count_new(0)
print(single, lib.fuselab_new_blocks(), sim.end_reason)
""" % str(SOURCE / "worlds" / "arena100.sdf")


def test_a_tick_from_python_allocates_no_more_than_the_step_loop_in_cxx(tmp_path):
    env = dict(os.environ, LD_PRELOAD=os.environ["FUSELAB_NEW_COUNTER"])
    r = subprocess.run(["/usr/bin/python3", "-c", SCRIPT], env=env, cwd=tmp_path, capture_output=True, text=True,
                       timeout=300)
    assert r.returncode == 0, r.stderr
    single, batch, end = r.stdout.split()
    assert end == "running", "the run ended inside the counted ticks"
    assert int(single) <= 12, f"100 step() calls made {single} blocks"
    assert int(batch) <= 12, f"step(100) made {batch} blocks"
