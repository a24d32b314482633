"""`fuselab view` in headless Chromium: on a folder that a `fuselab teach` session driven from the page
left, a try's slider shows its trajectory.csv rows; on a paper run, a validation cell plays its unit's
path_m; and the page keeps teach's rules.

Usage: view_test.py FUSELAB_BINARY SOURCE_DIR [SCREENSHOT_DIR]
"""
import csv
import http.client
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time
import urllib.parse

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import browser as B  # noqa: E402


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def row_at(rows, t):
    """The row with the largest t_s <= t (the first before it), as the page's rows are chosen."""
    best = rows[0]
    for r in rows:
        if float(r["t_s"]) <= t + 1e-9:
            best = r
    return best


def dom_pose(driver):
    d = driver.execute_script(
        "const p = document.getElementById('pose').dataset;"
        "return [p.x, p.y, p.yaw, document.getElementById('time').value, JSON.stringify(window.fuselabView)]")
    view = json.loads(d[4])
    return [float(d[0]), float(d[1]), float(d[2])], float(d[3]), view


def set_time(driver, t):
    driver.execute_script(
        "const s = document.getElementById('time'); s.value = String(arguments[0]);"
        "s.dispatchEvent(new Event('input', {bubbles: true}));", t)


def status(url, path, headers=None):
    """The status of GET `path` (sent as it is, no normalisation) on the server of `url`."""
    u = urllib.parse.urlsplit(url)
    c = http.client.HTTPConnection(u.hostname, u.port, timeout=10)
    c.putrequest("GET", path, skip_host=True, skip_accept_encoding=True)
    h = {"Host": f"{u.hostname}:{u.port}"}
    h.update(headers or {})
    for k, v in h.items():
        c.putheader(k, v)
    c.endheaders()
    r = c.getresponse()
    r.read()
    c.close()
    return r.status


def screenshot(driver, out_dir, name):
    if not out_dir:
        return
    os.makedirs(out_dir, exist_ok=True)
    path = os.path.join(out_dir, name)
    driver.save_screenshot(path)
    print(f"screenshot: {path}", flush=True)


def check_rules(url):
    token = urllib.parse.parse_qs(urllib.parse.urlsplit(url).query)["token"][0]
    q = "?token=" + token
    for p in ["/", "/view_app.js", "/folder.json", "/files/", "/files/manifest.json"]:
        B.check(status(url, p) == 403, f"{p} without the token: 403")
    B.check(status(url, "/?token=" + "0" * 32) == 403, "a wrong token: 403")
    B.check(status(url, "/" + q) == 200 and status(url, "/folder.json" + q) == 200, "with the token: 200")
    port = urllib.parse.urlsplit(url).port
    B.check(status(url, "/folder.json" + q, {"Host": f"evil.example:{port}"}) == 403, "another Host: 403")
    B.check(status(url, "/folder.json" + q, {"Origin": "http://evil.example"}) == 403, "another Origin: 403")
    for p in ["/files/../manifest.json", "/files/%2e%2e/x", "/files//manifest.json", "/../view.html", "/files/units/../../x"]:
        B.check(status(url, p + q) == 404, f"{p}: 404")


def teach_folder(binary, src, tmp):
    """A teach folder as a person leaves it: `fuselab teach --teacher anna` driven from Chromium
    (Start, ArrowUp 8 s, ArrowLeft 1 s, Finish), then Quit while the validation runs. Returns the
    folder (<teacher>/<demo>-<n>/ below it)."""
    from selenium.webdriver.common.action_chains import ActionChains
    from selenium.webdriver.common.keys import Keys
    teach = os.path.join(tmp, "teach")
    server = driver = None
    try:
        server = B.Server(binary, ["config/scenario1.yaml", "--demo", "medium", "--teacher", "anna", "--port", "0",
                                   "--out", teach], cwd=src)
        print(f"teach pid {server.pid}: {server.url}", flush=True)
        driver = B.chromium(os.path.join(tmp, "profile-teach"))
        driver.get(server.url)
        B.wait_state(driver, "ready", 60)
        driver.find_element("id", "start").click()
        B.wait_state(driver, "driving", 20)
        ActionChains(driver).key_down(Keys.ARROW_UP).perform()
        time.sleep(8.0)
        ActionChains(driver).key_up(Keys.ARROW_UP).key_down(Keys.ARROW_LEFT).perform()
        time.sleep(1.0)
        ActionChains(driver).key_up(Keys.ARROW_LEFT).perform()
        driver.find_element("id", "finish").click()
        B.wait_for(driver, "['validating', 'done'].includes(document.body.dataset.state)", 60, "the try finished")
        driver.find_element("id", "quit").click()
        B.check(server.wait(30) == 0, "teach exits 0 on Quit")
    finally:
        B.shut_down(server, driver)
    return teach


def demo_part(binary, src, tmp, shots):
    teach = teach_folder(binary, src, tmp)
    try_dir = os.path.join(teach, "anna", "medium-1")
    with open(os.path.join(try_dir, "outcome.json")) as f:
        B.check(json.load(f)["end"] == "finished", "the teach try ended by Finish")
    rows = read_csv(os.path.join(try_dir, "trajectory.csv"))
    server = driver = None
    try:
        server = B.Server(binary, [teach, "--port", "0"], cwd=src, command="view")
        print(f"view pid {server.pid}: {server.url}", flush=True)
        check_rules(server.url)
        driver = B.chromium(os.path.join(tmp, "profile-demo"))
        driver.get(server.url)
        B.wait_for(driver, "['ready', 'paused'].includes(document.body.dataset.state)", 30, "the page ready")
        items = driver.execute_script("return [...document.querySelectorAll('#runs [data-run]')].map(e => e.dataset.run)")
        B.check(items == ["anna/medium-1"], f"#runs lists the try ({items})")
        text = driver.execute_script("return document.querySelector('#runs [data-run]').textContent")
        B.check(text == "anna/medium-1 (scenario1)", f"the try's item names it and its experiment ({text!r})")
        driver.find_element("css selector", '#runs [data-run="anna/medium-1"]').click()
        B.wait_state(driver, "paused", 30)
        end = float(rows[-1]["t_s"])
        B.check(abs(float(driver.execute_script("return document.getElementById('time').max")) - end) < 1e-9,
                f"#time runs to the trajectory's end ({end} s)")
        for t in [0, 1.0, 3.7, 8.6, round(end / 2, 1), end]:
            set_time(driver, t)
            pose, shown_t, view = dom_pose(driver)
            r = row_at(rows, shown_t)
            want = [float(r["x_m"]), float(r["y_m"]), float(r["yaw_rad"])]
            B.check(abs(shown_t - t) < 1e-6 and pose == want and view["pose"] == want and abs(view["t_s"] - t) < 1e-6,
                    f"slider at {t} s: #pose {pose} is trajectory.csv's row t_s={r['t_s']}")
        B.check(view["run"] == "anna/medium-1", "window.fuselabView.run names the try")
        # the behavior vectors and the laser at the chosen tick are drawn from recording and perception
        set_time(driver, 5.0)
        screenshot(driver, shots, "view_demo.png")
        # play, pause, speed
        driver.execute_script("document.getElementById('speed').value = '4'")
        set_time(driver, 0)
        driver.find_element("id", "play").click()
        B.wait_state(driver, "playing", 5)
        time.sleep(1.0)
        driver.find_element("id", "pause").click()
        B.wait_state(driver, "paused", 5)
        pose, t1, _ = dom_pose(driver)
        B.check(2.0 < t1 < 8.0, f"1 s at ×4 played about 4 s ({t1} s)")
        time.sleep(0.5)
        B.check(dom_pose(driver)[1] == t1, "paused: the time stays")
        B.check(not B.page_errors(driver), f"no page errors ({B.page_errors(driver)})")
    finally:
        B.shut_down(server, driver)


def get_json(url, path):
    token = urllib.parse.parse_qs(urllib.parse.urlsplit(url).query)["token"][0]
    u = urllib.parse.urlsplit(url)
    c = http.client.HTTPConnection(u.hostname, u.port, timeout=10)
    c.request("GET", path + "?token=" + token)
    r = c.getresponse()
    body = r.read()
    c.close()
    return json.loads(body)


def drive_part(binary, src, tmp):
    out = os.path.join(tmp, "drive")
    subprocess.run([binary, "drive", "worlds/scenario1.sdf", "--start", "-3,0,0", "--weights", "avoid=1,wander=3",
                    "--duration", "8", "--out", out], cwd=src, check=True, stdout=subprocess.DEVNULL,
                   stderr=subprocess.DEVNULL)
    rows = read_csv(os.path.join(out, "trajectory.csv"))
    server = driver = None
    try:
        server = B.Server(binary, [out, "--port", "0"], cwd=src, command="view")
        index = get_json(server.url, "/folder.json")
        B.check(index["kind"] == "drive" and [r["id"] for r in index["runs"]] == ["."], f"a drive folder: one run ({index['runs']})")
        key = index["runs"][0]["experiment"]
        B.check(key == "world:worlds/scenario1.sdf" and len(index["experiments"][key]["world"]["walls"]) > 0,
                f"its world from trajectory.json's inputs ({key})")
        driver = B.chromium(os.path.join(tmp, "profile-drive"))
        driver.get(server.url)
        B.wait_state(driver, "paused", 30)  # one run and no matrix: chosen at once
        set_time(driver, 4.0)
        pose, t, _ = dom_pose(driver)
        r = row_at(rows, t)
        B.check(pose == [float(r["x_m"]), float(r["y_m"]), float(r["yaw_rad"])], f"a drive at {t} s: its trajectory row")
        B.check(not B.page_errors(driver), f"no page errors ({B.page_errors(driver)})")
    finally:
        B.shut_down(server, driver)


def polyline_distance(p, pts):
    best = math.inf
    for a, b in zip(pts, pts[1:]):
        dx, dy = b[0] - a[0], b[1] - a[1]
        L = dx * dx + dy * dy
        u = 0 if L == 0 else max(0, min(1, ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / L))
        best = min(best, math.hypot(p[0] - a[0] - u * dx, p[1] - a[1] - u * dy))
    return best


def paper_part(binary, src, tmp, shots):
    out = os.path.join(tmp, "paper")
    subprocess.run([binary, "paper", "--reps", "1", "--jobs", "2", "--no-snapshots", "--out", out], cwd=src, check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    manifest = json.load(open(os.path.join(out, "manifest.json")))
    default = {e["name"]: e["default_method"] for e in manifest["experiments"]}
    val = read_csv(os.path.join(out, "validation.csv"))
    server = driver = None
    try:
        server = B.Server(binary, [out, "--port", "0"], cwd=src, command="view")
        print(f"view pid {server.pid}: {server.url}", flush=True)
        check_rules(server.url)
        driver = B.chromium(os.path.join(tmp, "profile-paper"))
        driver.get(server.url)
        B.wait_state(driver, "ready", 30)
        cells = driver.execute_script("return document.querySelectorAll('#matrix td[data-start]').length")
        B.check(cells == len(val), f"#matrix has a cell per validation.csv row ({cells} of {len(val)})")
        texts = driver.execute_script("return [...document.querySelectorAll('#runs [data-run]')].map(e => e.textContent)")
        B.check("scenario2 avoid rep 1" in texts and not any("undefined" in t for t in texts), f"the recordings' items ({texts})")
        runs = len(texts)
        recs = [n for n in os.listdir(os.path.join(out, "recordings")) if n.endswith(".csv") and "_joystick" not in n]
        B.check(runs == len(recs), f"#runs lists the {len(recs)} demonstrations ({runs})")
        # a cell of the default method plays its unit's path_m
        row = next(r for r in val if r["scenario"] == "scenario1" and r["demo"] == "medium" and r["start"] == "wide"
                   and r["method"] == default["scenario1"])
        unit = json.load(open(os.path.join(out, "units", f"{row['scenario']}_{row['demo']}_rep{row['rep']}.json")))
        v = next(x for x in unit["validations"] if x["method"] == row["method"] and x["start"] == row["start"])
        path = v["path_m"]
        sel = (f'#matrix td[data-scenario="{row["scenario"]}"][data-demo="{row["demo"]}"][data-rep="{row["rep"]}"]'
               f'[data-method="{row["method"]}"][data-start="{row["start"]}"]')
        driver.find_element("css selector", sel).click()
        B.wait_state(driver, "paused", 30)
        pose, t, view = dom_pose(driver)
        B.check(t == 0 and pose[:2] == path[0], f"the cell's run at 0 s: {pose[:2]} is path_m[0] {path[0]}")
        for i in range(0, len(path) - 1, 3):
            set_time(driver, i * 0.5)
            pose, _, _ = dom_pose(driver)
            B.check(abs(pose[0] - path[i][0]) < 1e-9 and abs(pose[1] - path[i][1]) < 1e-9,
                    f"slider at {i * 0.5} s: {pose[:2]} is path_m[{i}] {path[i]}")
        set_time(driver, 0)
        driver.execute_script("document.getElementById('speed').value = '8'")
        driver.find_element("id", "play").click()
        B.wait_state(driver, "playing", 5)
        samples = []
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            pose, t, view = dom_pose(driver)
            samples.append(pose)
            if driver.execute_script("return document.body.dataset.state") == "paused":
                break
            time.sleep(0.05)
        B.check(len(samples) > 5, f"the run played ({len(samples)} samples)")
        worst = max(polyline_distance(p, path) for p in samples)
        B.check(worst < 1e-6, f"every drawn pose lies on path_m (largest distance {worst} m)")
        pose, t, view = dom_pose(driver)
        B.check(pose[:2] == path[-1], f"at the end the pose {pose[:2]} is path_m's last point {path[-1]}")
        B.check(abs(t - v["outcome"]["duration_s"]) < 1e-9, f"the end is the run's duration ({t} s)")
        screenshot(driver, shots, "view_paper.png")
        # a goal start of scenario 2: its goal disc comes with the world
        index = get_json(server.url, "/folder.json")
        B.check(sorted(index["experiments"]) == sorted(default), f"folder.json's worlds: the run's experiments ({sorted(index['experiments'])})")
        goals = index["experiments"]["scenario2"]["goals"]
        B.check(len(goals) > 0, f"scenario2's goal starts have their goals ({sorted(goals)})")
        row2 = next(r for r in val if r["scenario"] == "scenario2" and r["method"] == default["scenario2"] and r["start"] in goals)
        sel2 = (f'#matrix td[data-scenario="scenario2"][data-demo="{row2["demo"]}"][data-rep="{row2["rep"]}"]'
                f'[data-method="{row2["method"]}"][data-start="{row2["start"]}"]')
        driver.find_element("css selector", sel2).click()
        B.wait_for(driver, "window.fuselabView.run && window.fuselabView.run.startsWith('scenario2/')", 30, "scenario2's run")
        set_time(driver, 1e6)
        unit2 = json.load(open(os.path.join(out, "units", f"scenario2_{row2['demo']}_rep{row2['rep']}.json")))
        v2 = next(x for x in unit2["validations"] if x["method"] == row2["method"] and x["start"] == row2["start"])
        B.check(dom_pose(driver)[0][:2] == v2["path_m"][-1], "the slider's end: scenario2's run at its last point")
        screenshot(driver, shots, "view_paper_goal.png")
        # another method's cell keeps no path: the page says so
        other = next(r for r in val if r["method"] != default[r["scenario"]])
        sel = (f'#matrix td[data-scenario="{other["scenario"]}"][data-demo="{other["demo"]}"][data-rep="{other["rep"]}"]'
               f'[data-method="{other["method"]}"][data-start="{other["start"]}"]')
        driver.find_element("css selector", sel).click()
        msg = B.wait_for(driver, "document.getElementById('message').textContent", 10, "the message")
        B.check("default method" in msg, f"a non-default cell says only the default method keeps a path ({msg!r})")
        # a demonstration of the paper run: its recording's poses
        rec = read_csv(os.path.join(out, "recordings", "scenario2_avoid_rep1.csv"))
        driver.find_element("css selector", '#runs [data-run="recordings/scenario2_avoid_rep1"]').click()
        B.wait_for(driver, "window.fuselabView.run === 'recordings/scenario2_avoid_rep1'", 30, "the recording loaded")
        set_time(driver, 4.2)
        pose, t, _ = dom_pose(driver)
        r = row_at(rec, t)
        B.check(pose == [float(r["x_m"]), float(r["y_m"]), float(r["yaw_rad"])], f"a recording at {t} s: its row's pose")
        screenshot(driver, shots, "view_paper_demo.png")
        B.check(not B.page_errors(driver), f"no page errors ({B.page_errors(driver)})")
    finally:
        B.shut_down(server, driver)


def main(argv):
    if len(argv) < 2:
        raise B.Failure("usage: view_test.py FUSELAB_BINARY SOURCE_DIR [SCREENSHOT_DIR]")
    binary, src = argv[0], argv[1]
    shots = argv[2] if len(argv) > 2 else None
    B.require_browser()
    B.in_own_netns()
    tmp = tempfile.mkdtemp(prefix="fuselab-view-test-")
    try:
        demo_part(binary, src, tmp, shots)
        drive_part(binary, src, tmp)
        paper_part(binary, src, tmp, shots)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    B.run_main(main)
