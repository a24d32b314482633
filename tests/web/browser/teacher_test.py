#!/usr/bin/python3
"""A person-like teacher drives demonstrations through the teach page with key events only.

Usage: teacher_test.py FUSELAB_BINARY SOURCE_DIR [EXPERIMENT:DEMO ...]
(default: scenario 1's narrow and wide, scenario 2's traverse and avoid)

For each demonstration, `fuselab teach EXPERIMENT --demo DEMO --port 0` and one headless Chromium:
the teacher reads window.fuselab.lastState about 20 times a second and follows the demonstration's
route from the experiment YAML by pure pursuit (the current segment's line, a carrot 0.6 m ahead of
the robot's projection on it, the next segment once past a segment's end, as the scripted teacher
does), holding ArrowUp to cruise (0.25: 0.3 m/s) and tapping ArrowLeft/ArrowRight so that the
page's angular axis follows the turn rate it wants (2/s times the heading error, at most 60°/s),
letting go of ArrowUp to turn in place beyond 45°, and of everything within the arrival radius of
the last waypoint (less the stopping distance). Once the robot is at rest there it
presses Finish. Every validation start must then come out as the experiment expects for that
demonstration (#validation's data-observed against the experiment's `expect`), and the try must be
written.
"""
import math
import os
import shutil
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import browser as B  # noqa: E402

DEFAULT = ["config/scenario1.yaml:narrow", "config/scenario1.yaml:wide",
           "config/scenario2.yaml:traverse", "config/scenario2.yaml:avoid"]
LOOKAHEAD_M = 0.6
TURN_GAIN = 2.0             # ω wanted per radian of heading error (1/s), as the scripted teacher's
MAX_TURN_RADPS = math.radians(60)
OMEGA_MAX_RADPS = math.radians(300)   # config/pioneer3dx.yaml teleop.omega_max_deg_s: stick 1
STICK_BAND = 0.015          # the angular stick this close to the wanted one: let go
TURN_IN_PLACE_RAD = math.radians(45)
STOP_MARGIN_M = 0.15        # the distance 0.3 m/s takes to stop at 0.3 m/s²


def wrap(a):
    return (a + math.pi) % (2 * math.pi) - math.pi


class PursuitTeacher:
    def __init__(self, start, waypoints, arrival_radius):
        self.points = [tuple(start[:2])] + [tuple(w) for w in waypoints]
        self.seg = 0
        self.arrival = arrival_radius

    def carrot(self, x, y):
        while True:
            (ax, ay), (bx, by) = self.points[self.seg], self.points[self.seg + 1]
            dx, dy = bx - ax, by - ay
            L = math.hypot(dx, dy)
            u = ((x - ax) * dx + (y - ay) * dy) / (L * L)
            if u > 1.0 and self.seg + 2 < len(self.points):
                self.seg += 1
                continue
            s = u * L + LOOKAHEAD_M
            if self.seg + 2 == len(self.points):
                s = min(s, L)   # the last segment: the carrot stops at the end
            return ax + dx / L * s, ay + dy / L * s

    def wanted(self, pose):
        """(hold ArrowUp?, the angular stick wanted, done?) at this pose."""
        x, y, yaw = pose
        gx, gy = self.points[-1]
        last = self.seg + 2 == len(self.points)
        if last and math.hypot(gx - x, gy - y) < max(0.05, self.arrival - STOP_MARGIN_M):
            return False, 0.0, True
        cx, cy = self.carrot(x, y)
        err = wrap(math.atan2(cy - y, cx - x) - yaw)
        omega = max(-MAX_TURN_RADPS, min(MAX_TURN_RADPS, TURN_GAIN * err))
        return abs(err) < TURN_IN_PLACE_RAD, omega / OMEGA_MAX_RADPS, False


def angular_keys(stick, wanted):
    """The turn key to hold so that the page's angular axis (ramping at 0.5 units/s toward the held
    key's ±0.25, or toward 0 with none) moves to `wanted`: a person tapping the keys."""
    if wanted > stick + STICK_BAND:
        return {"left"}
    if wanted < stick - STICK_BAND:
        return {"right"}
    return set()


def teach_one(binary, src, exp_path, demo_name, tmp, yaml):
    from selenium.webdriver.common.action_chains import ActionChains
    from selenium.webdriver.common.keys import Keys
    KEYS = {"up": Keys.ARROW_UP, "left": Keys.ARROW_LEFT, "right": Keys.ARROW_RIGHT}
    with open(os.path.join(src, exp_path)) as f:
        exp = yaml.safe_load(f)
    demo = next(d for d in exp["demonstrations"] if d["name"] == demo_name)
    teacher = PursuitTeacher(demo["start"], demo["route"]["waypoints"], demo["route"].get("arrival_radius_m", 0.3))
    out = os.path.join(tmp, f"out-{exp['name']}-{demo_name}")
    server = driver = None
    try:
        server = B.Server(binary, [exp_path, "--demo", demo_name, "--port", "0", "--out", out], cwd=src)
        print(f"{exp['name']}/{demo_name}: server pid {server.pid}", flush=True)
        driver = B.chromium(os.path.join(tmp, f"profile-{exp['name']}-{demo_name}"))
        driver.get(server.url)
        B.wait_state(driver, "ready", 60)
        driver.find_element("id", "start").click()
        B.wait_state(driver, "driving", 20)
        B.wait_for(driver, "window.fuselab.lastState", 10, "the first state")
        held = set()
        limit = float(demo.get("max_duration_s", 120))
        done = False
        last_tick = -1
        while not done:
            st = driver.execute_script("const s = window.fuselab.lastState; "
                                       "return s && [s.tick, s.t_s, s.pose, s.v_mps, s.outcome, window.fuselab.stick.angular]")
            if st is None or driver.execute_script("return document.body.dataset.state") != "driving":
                raise B.Failure(f"{demo_name}: the drive ended before the teacher finished "
                                f"(state {driver.execute_script('return document.body.dataset.state')})")
            tick, t_s, pose, v, outcome, stick_ang = st
            if t_s > limit:
                raise B.Failure(f"{demo_name}: not arrived after {t_s} s (at {pose})")
            if tick != last_tick:
                up, ang_wanted, arrived = teacher.wanted(pose)
                last_tick = tick
            want = ({"up"} if up else set()) | angular_keys(stick_ang, ang_wanted)
            if want != held:
                a = ActionChains(driver)
                for k in held - want:
                    a.key_up(KEYS[k])
                for k in want - held:
                    a.key_down(KEYS[k])
                a.perform()
                held = want
            if arrived and not held:
                B.wait_for(driver, "(() => { const s = window.fuselab.lastState; return s && s.stick[0] === 0 && "
                           "s.stick[1] === 0 && Math.abs(s.v_mps) < 1e-3 && Math.abs(s.omega_radps) < 2e-2; })()",
                           20, "the robot at rest at the end of the route")
                done = True
            time.sleep(0.02)
        pose = driver.execute_script("return window.fuselab.lastState.pose")
        print(f"{exp['name']}/{demo_name}: arrived at ({pose[0]:.2f}, {pose[1]:.2f}) after "
              f"{driver.execute_script('return window.fuselab.lastState.t_s'):.1f} s", flush=True)
        driver.find_element("id", "finish").click()
        # a look at the first validation run, drawn live
        B.wait_for(driver, "window.fuselab.lastState && window.fuselab.lastState.validation !== undefined && "
                   "window.fuselab.lastState.tick > 40", 300, "a validation run under way")
        driver.save_screenshot(os.path.join(tmp, f"{exp['name']}-{demo_name}-validating.png"))
        B.wait_state(driver, "done", 900)
        rows = driver.execute_script(
            "return [...document.querySelectorAll('#validation tbody tr')].map(tr => [tr.dataset.start, "
            "tr.dataset.expected, tr.dataset.observed, tr.dataset.success])")
        weights = driver.execute_script("return window.fuselab.result.weights[window.fuselab.result.default_method]")
        driver.save_screenshot(os.path.join(tmp, f"{exp['name']}-{demo_name}-done.png"))
        print(f"{exp['name']}/{demo_name}: default weights {weights}; validation {rows}", flush=True)
        try_dir = os.path.join(out, "anonymous", f"{demo_name}-1")
        B.check(os.path.isfile(os.path.join(try_dir, "outcome.json")), f"{demo_name}: the try was written")
        starts = exp["validation"]["starts"]
        B.check([r[0] for r in rows] == [s["name"] for s in starts], f"{demo_name}: a #validation row per start")
        failures = []
        for (start, expected, observed, success), s in zip(rows, starts):
            want = s["expect"][demo_name]
            if not (expected == want and observed == want and success == "true"):
                failures.append(f"{start}: observed {observed}, expected {want}")
        B.check(not failures, f"{exp['name']}/{demo_name}: every validation as the experiment expects "
                f"({'; '.join(failures) or 'all ' + str(len(rows))})")
    except B.Failure:
        if driver:
            driver.save_screenshot(os.path.join(tmp, f"{exp['name']}-{demo_name}-failed.png"))
        raise
    finally:
        rc = B.shut_down(server, driver)
        if server:
            print(f"{exp['name']}/{demo_name}: server stopped (exit {rc})", flush=True)


def main(argv):
    if len(argv) < 2:
        raise B.Failure("usage: teacher_test.py FUSELAB_BINARY SOURCE_DIR [EXPERIMENT:DEMO ...]")
    binary, src = os.path.abspath(argv[0]), os.path.abspath(argv[1])
    B.require_browser()
    B.in_own_netns()
    import yaml
    tmp = tempfile.mkdtemp(prefix="fuselab-teacher-test-")
    failures = []
    try:
        for item in argv[2:] or DEFAULT:
            exp_path, demo_name = item.rsplit(":", 1)
            try:
                teach_one(binary, src, exp_path, demo_name, tmp, yaml)
            except B.Failure as e:
                print(f"FAILED: {e}", flush=True)
                failures.append(str(e))
    finally:
        if os.environ.get("FUSELAB_BROWSER_KEEP"):
            print(f"kept {tmp}", flush=True)
        else:
            shutil.rmtree(tmp, ignore_errors=True)
    if failures:
        raise B.Failure(f"{len(failures)} demonstration(s) failed: " + " | ".join(failures))


if __name__ == "__main__":
    B.run_main(main)
