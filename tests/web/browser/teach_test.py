#!/usr/bin/python3
"""A real headless Chromium teaches the robot through `fuselab teach`.

Usage: teach_test.py FUSELAB_BINARY SOURCE_DIR

`fuselab teach config/scenario1.yaml --demo medium --port 0 --out TMP`; the page at the URL it prints;
Start; ArrowUp held 8 s, then ArrowLeft 1 s, as real key events (WebDriver actions); Finish. Then:

- TMP/anonymous/medium-1/ holds the try: recording.csv, joystick.csv, trajectory.csv, outcome.json;
- the path is as long as the key value (0.25), the teleop mapping (config/pioneer3dx.yaml
  teleop.v_max_mps), the page's 0.5 s ramp and the drive's acceleration limits (drive.accel_mps2,
  decel_mps2) make it, within 10 % (computed here from those numbers); the ArrowLeft turned the robot
  counter-clockwise;
- the joystick log holds the page's stick: 0.25 while ArrowUp was held, then angular 0.25;
- `fuselab learn` on the recording exits 0 with weights, or 2 with its no-estimate line;
- `fuselab drive WORLD --start START --joystick joystick.csv` replays the try to identical trajectory rows;
- #weights shows outcome.json's learned weights (every method, the default first) and #validation
  the validation outcomes the server reported, each row's expected one the experiment's; the
  validation runs were drawn live in the experiment's order, the run label naming each start's
  expected outcome and then the observed one;
- each #validation row's observed outcome is what `fuselab drive WORLD --start START --weights
  avoid=1,wander=W --seed S --duration D` gives with the default method's weights from outcome.json and
  the validation's seed and duration, judged here from the drive's trajectory.csv as the experiment's
  judge does; the page's trail of each validation run is that trajectory, tick by tick;
- a screenshot taken with the robot at rest has the robot's body colour at the pixel
  window.fuselab.worldToClient gives for the pose of the trajectory's row of that tick, and not the
  body colour 1 m beside it.
"""
import csv
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import browser as B  # noqa: E402

DEMO_START = "-3,0,0"        # config/scenario1.yaml, demonstration medium: start [-3.0, 0.0, 0]
KEY_VALUE = 0.25             # the page's key value (docs/teach.md, Demonstrating)
RAMP_S = 0.5                 # ... reached in 0.5 s
HOLD_UP_S = 8.0
HOLD_LEFT_S = 1.0


def expected_distance(v_max, accel, decel, hold_s, dt=1e-4):
    """Path length of a straight drive: the stick ramps to KEY_VALUE in RAMP_S, is held hold_s from the
    key's press, ramps back; the drive's speed setpoint follows the command within its acceleration and
    deceleration limits."""
    rate = KEY_VALUE / RAMP_S
    t, v, d = 0.0, 0.0, 0.0
    while True:
        stick = min(KEY_VALUE, rate * t) if t < hold_s else max(0.0, min(KEY_VALUE, rate * hold_s) - rate * (t - hold_s))
        cmd = stick * v_max
        if cmd > v:
            v = min(cmd, v + accel * dt)
        else:
            v = max(cmd, v - decel * dt)
        d += v * dt
        t += dt
        if t > hold_s and v <= 0.0:
            return d


def document_state_done(driver):
    return driver.execute_script("return document.body.dataset.state") == "done"


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.reader(f))


def in_box(box, x, y):
    """docs/experiments.md: a region [x_min, x_max, y_min, y_max], closed (experiment/region.h)."""
    return box[0] <= x <= box[1] and box[2] <= y <= box[3]


def judge_drive(vs, rows, drive_outcome):
    """The outcome a validation start's judge (docs/experiments.md, experiment/judge.cpp) gives the drive's
    run. trajectory.csv row k is the pose after step k (row 0 the start pose), the pose the judge looks at
    after each step; the drive ran on past where a corridor judge stops (the exit or back-out region), its
    rows up to there are the validation run's."""
    judge = vs.get("judge", "corridor")
    end = drive_outcome.get("end")
    if judge == "corridor":
        for k, r in enumerate(rows[1:], start=1):
            if in_box(vs["exit"], r[1], r[2]):
                return "traversed", k
            if "back_out" in vs and in_box(vs["back_out"], r[1], r[2]):
                return "refused", k
        return ("left_world" if end == "left_world" else "refused"), len(rows) - 1
    first = None
    if judge == "via":
        for r in rows:
            first = first or next((n for n, box in vs["via"].items() if in_box(box, r[1], r[2])), None)
    if end == "left_world":
        return "left_world", len(rows) - 1
    if not drive_outcome.get("reached_goal"):
        return "stopped", len(rows) - 1
    return (f"via_{first}" if first else "reached_goal"), len(rows) - 1


def check_validation_by_drive(binary, src, tmp, experiment, outcome, result, validation_rows, past_runs):
    """#validation's observed outcome for each start is what `fuselab drive WORLD --start START --weights
    avoid=1,wander=W --seed S --duration D` gives, judged as the experiment judges; and the page's trail of
    each validation run is that drive's trajectory, tick by tick. The run's settings are those of
    run_unit_validation (experiment/runner.cpp): the default method's weights (outcome.json's, every digit
    it holds), the validation world, max_duration_s, stop when stalled (drive --weights always does), the
    start's goal for goal and via starts, and the seed unit seed + 1000 (method index + 1) + start index
    (the unit seed is outcome.json's provenance seed)."""
    behaviors = experiment["behaviors"]
    methods = experiment["methods"]
    default = experiment.get("default_method", "knee")  # FuseLab's one default (docs/learning.md, "The default method, and why")
    B.check(result["default_method"] == default, f"the result's default method is the experiment's ({default})")
    weights = outcome["learned"][default]["weights"]
    unit_seed = int(outcome["provenance"]["seed"])
    world = experiment.get("validation_world", experiment["world"])
    duration = experiment["validation"].get("max_duration_s", 180)
    runs = {r["start"]: r for r in past_runs}
    for s_index, (vs, row) in enumerate(zip(experiment["validation"]["starts"], validation_rows)):
        name = vs["name"]
        if any(weights[b] is None for b in behaviors):
            B.check(row["observed"] == "no_estimate", f"#validation {name}: no estimate, no run ({row['observed']})")
            continue
        seed = (unit_seed + 1000 * (methods.index(default) + 1) + s_index) % 2 ** 64
        out_dir = os.path.join(tmp, f"validation-{name}")
        args = [binary, "drive", world, "--start", ",".join(repr(float(v)) for v in vs["start"]),
                "--weights", ",".join(f"{b}={weights[b]!r}" for b in behaviors),
                "--seed", str(seed), "--duration", repr(float(duration)), "--out", out_dir]
        if vs.get("judge", "corridor") in ("goal", "via"):
            args += ["--goal", ",".join(repr(float(v)) for v in vs["goal"])]
        p = subprocess.run(args, cwd=src, capture_output=True, text=True, timeout=600)
        B.check(p.returncode == 0, f"{' '.join(args[1:])} exits 0 ({p.returncode}: {p.stderr.strip()!r})")
        rows = [[float(c) for c in r] for r in read_csv(os.path.join(out_dir, "trajectory.csv"))[1:]]
        with open(os.path.join(out_dir, "outcome.json")) as f:
            drive_outcome = json.load(f)
        observed, ticks = judge_drive(vs, rows, drive_outcome)
        print(f"validation {name}: fuselab drive {' '.join(args[2:])} -> {observed} at tick {ticks} "
              f"(the page: {row['observed']})", flush=True)
        B.check(row["observed"] == observed,
                f"#validation {name}: observed {row['observed']}, the outcome fuselab drive gives ({observed})")
        trail = runs.get(name, {}).get("points") or []
        B.check(len(trail) == ticks, f"the page's validation run from {name} has a pose per tick of the drive's run "
                f"up to where the judge stops ({len(trail)} and {ticks})")
        bad = next((k for k, (a, b) in enumerate(zip(trail, rows[1:]), start=1)
                    if abs(a[0] - b[1]) > 1e-9 or abs(a[1] - b[2]) > 1e-9), None)
        B.check(bad is None, f"the page's validation run from {name} is the drive's trajectory tick by tick"
                + ("" if bad is None else f" (tick {bad}: {trail[bad - 1]} vs {rows[bad][1:3]})"))


def main(argv):
    if len(argv) < 2:
        raise B.Failure("usage: teach_test.py FUSELAB_BINARY SOURCE_DIR")
    binary, src = os.path.abspath(argv[0]), os.path.abspath(argv[1])
    B.require_browser()
    B.in_own_netns()
    import yaml
    from selenium.webdriver.common.action_chains import ActionChains
    from selenium.webdriver.common.keys import Keys

    with open(os.path.join(src, "config/pioneer3dx.yaml")) as f:
        robot = yaml.safe_load(f)
    v_max = float(robot["teleop"]["v_max_mps"])
    accel, decel = float(robot["drive"]["accel_mps2"]), float(robot["drive"]["decel_mps2"])
    d_expect = expected_distance(v_max, accel, decel, HOLD_UP_S)
    print(f"expected path: {d_expect:.4f} m (v_max {v_max} m/s, accel {accel}, decel {decel} m/s², "
          f"stick {KEY_VALUE} in {RAMP_S} s, held {HOLD_UP_S} s)", flush=True)

    keep = os.environ.get("FUSELAB_BROWSER_KEEP")
    tmp = tempfile.mkdtemp(prefix="fuselab-teach-test-")
    out = os.path.join(tmp, "out")
    server = driver = None
    try:
        server = B.Server(binary, ["config/scenario1.yaml", "--demo", "medium", "--port", "0", "--out", out], cwd=src)
        print(f"server pid {server.pid}: {server.url}", flush=True)
        driver = B.chromium(os.path.join(tmp, "profile"))
        driver.get(server.url)
        B.wait_state(driver, "ready", 60)
        geometry = B.wait_for(driver, "window.fuselab.geometry", 10, "the geometry message")
        hello = driver.execute_script("return window.fuselab.hello")
        B.check(hello["behaviors"] == ["avoid", "wander"], f"hello: scenario 1's behaviors ({hello['behaviors']})")

        driver.find_element("id", "start").click()
        B.wait_state(driver, "driving", 20)
        B.wait_for(driver, "window.fuselab.lastState", 10, "the first state message")
        ActionChains(driver).key_down(Keys.ARROW_UP).perform()
        time.sleep(HOLD_UP_S)
        ActionChains(driver).key_up(Keys.ARROW_UP).key_down(Keys.ARROW_LEFT).perform()
        time.sleep(HOLD_LEFT_S)
        ActionChains(driver).key_up(Keys.ARROW_LEFT).perform()
        # at rest: the stick centred and applied, the robot stopped
        B.wait_for(driver, "(() => { const s = window.fuselab.lastState; return s && s.stick[0] === 0 && s.stick[1] === 0 && "
                   "Math.abs(s.v_mps) < 1e-3 && Math.abs(s.omega_radps) < 1e-2; })()", 15, "the robot at rest")
        time.sleep(0.3)
        # the screenshot with the robot at rest: its pose as the page drew it
        shot_state = driver.execute_script(
            "const s = window.fuselab.lastState, p = window.fuselab.drawnPose; "
            "return {tick: s.tick, pose: s.pose, drawn: p, px: window.fuselab.worldToClient(s.pose[0], s.pose[1]), "
            "beside: window.fuselab.worldToClient(s.pose[0] - 1.0 * Math.sin(s.pose[2]), s.pose[1] + 1.0 * Math.cos(s.pose[2])), "
            "dpr: window.fuselab.devicePixelRatio}")
        png = driver.get_screenshot_as_png()
        shot_path = os.path.join(tmp, "driving.png")
        with open(shot_path, "wb") as f:
            f.write(png)
        print(f"screenshot {shot_path} at tick {shot_state['tick']}, pose {shot_state['pose']}", flush=True)
        B.check(all(abs(a - b) < 1e-3 for a, b in zip(shot_state["drawn"], shot_state["pose"])),
                f"the page draws the last state's pose at rest, within 1 mm ({shot_state['drawn']} vs {shot_state['pose']})")
        w, h, pixels = B.decode_png(png)
        body = B.hex_rgb(geometry["robot_colors"]["body"])
        cx, cy = (int(round(v * shot_state["dpr"])) for v in shot_state["px"])
        B.check(0 <= cx < w and 0 <= cy < h, f"the robot's pixel ({cx}, {cy}) is in the {w}×{h} screenshot")
        got = tuple(pixels[cy][cx])
        B.check(all(abs(a - b) <= 6 for a, b in zip(got, body)),
                f"the screenshot has the body colour {geometry['robot_colors']['body']} {body} at the pose's pixel ({got})")
        bx, by = (int(round(v * shot_state["dpr"])) for v in shot_state["beside"])
        far = tuple(pixels[by][bx])
        B.check(sum(abs(a - b) for a, b in zip(far, body)) > 60, f"1 m beside the robot is not the body colour ({far})")

        driver.find_element("id", "finish").click()
        B.wait_for(driver, "['finished', 'validating', 'done'].includes(document.body.dataset.state)", 30, "the try finished")
        # the validation runs drawn live, one after the other: what the page shows while they run
        seen, labels, states = [], [], set()
        deadline = time.monotonic() + 600
        while time.monotonic() < deadline:
            st, run, label, current = driver.execute_script(
                "const s = window.fuselab.lastState, l = document.getElementById('run-label'), "
                "c = document.querySelector('#validation tr.current'); "
                "return [document.body.dataset.state, s && s.validation !== undefined ? s.validation : null, "
                "l.hidden ? null : l.innerText, c ? c.dataset.start : null]")
            states.add(st)
            if run is not None and (not seen or seen[-1] != run):
                seen.append(run)
            if label and (not labels or labels[-1] != label):
                labels.append(label)
            if st == "done":
                break
            time.sleep(0.05)
        B.check(document_state_done(driver), "the session reached done")
        B.check("validating" in states, f"the page went through validating ({sorted(states)})")
        result = driver.execute_script("return window.fuselab.result")
        validations = driver.execute_script("return window.fuselab.validations")
        weights_rows = driver.execute_script(
            "return [...document.querySelectorAll('#weights tbody tr')].map(tr => ({method: tr.dataset.method, "
            "kind: tr.dataset.kind, cells: Object.fromEntries([...tr.querySelectorAll('td[data-behavior]')]"
            ".map(td => [td.dataset.behavior, [td.dataset.value, td.textContent]]))}))")
        validation_rows = driver.execute_script(
            "return [...document.querySelectorAll('#validation tbody tr')].map(tr => ({start: tr.dataset.start, "
            "expected: tr.dataset.expected, observed: tr.dataset.observed, success: tr.dataset.success}))")
        driver.save_screenshot(os.path.join(tmp, "done.png"))
        errs = [e for e in B.page_errors(driver) if "favicon" not in e]
        B.check(not errs, f"no errors in the page's console ({errs})")

        # ---- the try's files
        try_dir = os.path.join(out, "anonymous", "medium-1")
        for name in ["recording.csv", "joystick.csv", "trajectory.csv", "outcome.json"]:
            B.check(os.path.isfile(os.path.join(try_dir, name)), f"the try wrote {name}")
        B.check(os.path.realpath(result["dir"]) == os.path.realpath(try_dir), f"result names the try's folder ({result['dir']})")
        with open(os.path.join(try_dir, "outcome.json")) as f:
            outcome = json.load(f)
        traj = read_csv(os.path.join(try_dir, "trajectory.csv"))
        B.check(traj[0][:4] == ["t_s", "x_m", "y_m", "yaw_rad"], f"trajectory.csv header ({traj[0]})")
        rows = [[float(c) for c in r] for r in traj[1:]]
        path = sum(((b[1] - a[1]) ** 2 + (b[2] - a[2]) ** 2) ** 0.5 for a, b in zip(rows, rows[1:]))
        B.check(abs(path - d_expect) <= 0.1 * d_expect, f"path length {path:.4f} m within 10 % of {d_expect:.4f} m")
        forward = rows[-1][1] - rows[0][1]
        B.check(forward >= 0.85 * d_expect, f"the robot went forward along +x: {forward:.4f} m")
        turn = rows[-1][3] - rows[0][3]
        B.check(0.2 < turn < 3.0, f"ArrowLeft turned the robot counter-clockwise ({turn:.3f} rad)")

        joy = read_csv(os.path.join(try_dir, "joystick.csv"))
        B.check(joy[0][:3] == ["t_s", "axis_lin", "axis_ang"], f"joystick.csv header ({joy[0]})")
        lin = [float(r[1]) for r in joy[1:]]
        ang = [float(r[2]) for r in joy[1:]]
        held = sum(1 for v in lin if v == KEY_VALUE)
        B.check(6.5 / 0.1 <= held <= 8.5 / 0.1, f"joystick.csv: linear {KEY_VALUE} for {held} ticks (the 8 s hold less its ramp)")
        B.check(max(ang) == KEY_VALUE and min(ang) >= 0, f"joystick.csv: angular up to {KEY_VALUE}, never negative")
        B.check(max(lin) == KEY_VALUE and min(lin) >= 0, "joystick.csv: linear never beyond the key value or negative")

        # the pixel of the pose at the screenshot's tick: the trajectory's row of that tick
        B.check(1 <= shot_state["tick"] < len(rows), f"the screenshot's tick {shot_state['tick']} is in trajectory.csv")
        row = rows[shot_state["tick"]]
        B.check(abs(row[1] - shot_state["pose"][0]) < 1e-9 and abs(row[2] - shot_state["pose"][1]) < 1e-9,
                f"trajectory.csv row {shot_state['tick']} is the pose the page got ({row[1:3]} vs {shot_state['pose'][:2]})")

        # ---- fuselab learn on the recording
        rec = os.path.join(try_dir, "recording.csv")
        p = subprocess.run([binary, "learn", rec, "--behaviors", "avoid,wander", "--method", "knee", "--json"],
                           cwd=src, capture_output=True, text=True, timeout=300)
        if p.returncode == 0:
            j = json.loads(p.stdout)
            B.check(set(j["weights"]) == {"avoid", "wander"}, f"fuselab learn: weights {j['weights']}")
        else:
            lines = p.stderr.strip().splitlines()
            B.check(p.returncode == 2 and len(lines) == 1 and "no estimate" in lines[0],
                    f"fuselab learn: exit 0, or 2 with its no-estimate line (exit {p.returncode}: {p.stderr.strip()!r})")

        # ---- the joystick log replays the try
        replay = os.path.join(tmp, "replay")
        p = subprocess.run([binary, "drive", "worlds/scenario1.sdf", "--start", DEMO_START, "--joystick",
                            os.path.join(try_dir, "joystick.csv"), "--out", replay],
                           cwd=src, capture_output=True, text=True, timeout=600)
        B.check(p.returncode == 0, f"fuselab drive --joystick exits 0 ({p.returncode}: {p.stderr.strip()!r})")
        rtraj = read_csv(os.path.join(replay, "trajectory.csv"))
        B.check(rtraj == traj, f"the replay's trajectory.csv rows equal the try's ({len(rtraj) - 1} and {len(traj) - 1} rows"
                + ("" if rtraj == traj else f"; first difference at row {next((i for i, (a, b) in enumerate(zip(rtraj, traj)) if a != b), min(len(rtraj), len(traj)))}") + ")")

        # ---- the tables against outcome.json and the server's messages
        learned = outcome["learned"]
        learned_rows = [r for r in weights_rows if r["kind"] == "learned"]
        B.check([r["method"] for r in learned_rows] == result["methods"] and set(result["methods"]) == set(learned),
                f"#weights: a row per method, in the result's order ({[r['method'] for r in learned_rows]})")
        B.check(learned_rows[0]["method"] == result["default_method"], f"#weights: the default method first ({result['default_method']})")
        for r in learned_rows:
            for b in ["avoid", "wander"]:
                w_file = learned[r["method"]]["weights"][b]
                value, text = r["cells"][b]
                B.check(json.loads(value) == w_file,
                        f"#weights {r['method']}/{b}: data-value {value} equals outcome.json's {w_file}")
                if w_file is None:
                    B.check(text == "—", f"#weights {r['method']}/{b}: no weight shown as —")
                else:
                    B.check(abs(float(text) - w_file) <= 5e-4 * max(1.0, abs(w_file)),
                            f"#weights {r['method']}/{b}: text {text} is the weight to four digits")
        for kind, key in [("teacher", "teacher_weights"), ("paper", "paper_weights")]:
            rws = [r for r in weights_rows if r["kind"] == kind]
            if result.get(key) is None:
                B.check(not rws, f"#weights: no {kind} row when the result has none")
                continue
            B.check(len(rws) == 1 and rws[0]["method"] == kind, f"#weights: one row data-method={kind}")
            for b, w in result[key].items():
                B.check(json.loads(rws[0]["cells"][b][0]) == w, f"#weights {kind}/{b}: {w}")
        with open(os.path.join(src, "config/scenario1.yaml")) as f:
            experiment = yaml.safe_load(f)
        starts = [s["name"] for s in experiment["validation"]["starts"]]
        B.check([r["start"] for r in validation_rows] == starts, f"#validation: a row per validation start ({starts})")
        B.check(seen == starts, f"the validation runs drawn live one after the other, in order ({seen})")
        for name, s_ in zip(starts, experiment["validation"]["starts"]):
            want = f"validation from {name}: expected {s_['expect']['medium']}"
            B.check(any(lbl.split("\n")[-1].startswith(want) for lbl in labels),
                    f"while {name} ran, the run label's last line said '{want}'")
            obs = validations[name]["observed"]
            B.check(f"{want}, observed {obs}" in labels[-1].split("\n")[[n for n in starts].index(name)],
                    f"the run label gives {name}'s outcome {obs} against the expected one")
        file_validation = outcome.get("validation")
        for r, s in zip(validation_rows, experiment["validation"]["starts"]):
            v = validations.get(r["start"])
            B.check(v is not None, f"#validation {r['start']}: the server reported it")
            B.check(r["expected"] == s["expect"]["medium"] == v["expected"],
                    f"#validation {r['start']}: expected {r['expected']} (the experiment's {s['expect']['medium']})")
            B.check(r["observed"] == v["observed"] and r["success"] == str(v["success"]).lower(),
                    f"#validation {r['start']}: observed {r['observed']}, success {r['success']}")
            if file_validation is not None:
                fv = file_validation[r["start"]] if isinstance(file_validation, dict) else \
                    next(x for x in file_validation if x.get("start") == r["start"])
                B.check(fv.get("observed") == r["observed"], f"#validation {r['start']}: outcome.json's observed {fv.get('observed')}")
        print(f"outcome.json {'has' if file_validation is not None else 'has no'} validation results", flush=True)

        # ---- each validation run against `fuselab drive` with the default method's weights from outcome.json
        past_runs = driver.execute_script("return window.fuselab.pastRuns")
        check_validation_by_drive(binary, src, tmp, experiment, outcome, result, validation_rows, past_runs)
    finally:
        rc = B.shut_down(server, driver)
        if server:
            print(f"server stopped (exit {rc}); its log:\n{server.stderr()}", flush=True)
        if keep:
            print(f"kept {tmp}", flush=True)
        else:
            shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    B.run_main(main)
