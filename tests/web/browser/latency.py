#!/usr/bin/python3
"""Measures the teach page's input latency and frame rate in headless Chromium (a script, not a test).

Usage: latency.py FUSELAB_BINARY SOURCE_DIR [--presses N] [--json]

Starts `fuselab teach config/scenario1.yaml --demo medium --port 0` in a network namespace of its
own, opens the page, presses Start, then N times: ArrowLeft (even presses) or ArrowRight (odd) down
for 0.3 s, up, 0.7 s pause. For each press and each release, the latency is from the page's key
handler (window.fuselab.lastKeyTime, performance.now()) to the receipt of the first state message
whose applied stick (`stick`, the axes its tick used) the page sent after the key: the wait for the
page's next send, the tick that used it, and the message's way back to the page. Which send a state's
axes came from is read from the page's send log (window.fuselab.sendLog): the latest send of exactly
those axes before the state arrived. Prints the median, p95 and
max of those latencies, the control period they are to be compared with, and the page's frame rate
(drawn animation frames in the last second, window.fuselab.fps, sampled every 0.1 s while driving):
its median and 5th percentile. `fuselab bench --teach` runs this script (installed as
share/fuselab/bench/latency.py beside browser.py) and reads its --json report.
"""
import json
import os
import statistics
import sys
import tempfile
import time
import shutil

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import browser as B  # noqa: E402


def pct(xs, p):
    xs = sorted(xs)
    k = (len(xs) - 1) * p / 100.0
    lo = int(k)
    hi = min(lo + 1, len(xs) - 1)
    return xs[lo] + (xs[hi] - xs[lo]) * (k - lo)


def main(argv):
    args = [a for a in argv if not a.startswith("--")]
    if len(args) < 2:
        raise B.Failure("usage: latency.py FUSELAB_BINARY SOURCE_DIR [--presses N] [--json]")
    presses = 30
    if "--presses" in argv:
        presses = int(argv[argv.index("--presses") + 1])
        args = [a for a in args if a != str(presses)]
    binary, src = os.path.abspath(args[0]), os.path.abspath(args[1])
    B.require_browser()
    B.in_own_netns()
    from selenium.webdriver.common.action_chains import ActionChains
    from selenium.webdriver.common.keys import Keys
    tmp = tempfile.mkdtemp(prefix="fuselab-latency-")
    server = driver = None
    lat, fps = [], []
    try:
        server = B.Server(binary, ["config/scenario1.yaml", "--demo", "medium", "--port", "0", "--out",
                                   os.path.join(tmp, "out")], cwd=src)
        driver = B.chromium(os.path.join(tmp, "profile"))
        driver.get(server.url)
        B.wait_state(driver, "ready", 60)
        driver.find_element("id", "start").click()
        B.wait_state(driver, "driving", 20)
        B.wait_for(driver, "window.fuselab.lastState", 10, "the first state")
        period = driver.execute_script("return window.fuselab.hello.control_period_s / window.fuselab.hello.speed")
        # turn on the spot, left and right in turns, so the robot stays in the start area
        for i in range(presses):
            key = Keys.ARROW_LEFT if i % 2 == 0 else Keys.ARROW_RIGHT
            for down in (True, False):
                a = ActionChains(driver)
                (a.key_down if down else a.key_up)(key)
                a.perform()
                t_key = driver.execute_script("return window.fuselab.lastKeyTime")
                # the first state after the key whose applied stick was sent after the key: each state
                # echoes the axes its tick used, and the page's send log says when the page sent them
                # (the latest send of exactly those axes before the state arrived; values are JSON
                # doubles, which round-trip exactly)
                js = ("const t = arguments[0]; const sends = window.fuselab.sendLog; "
                      "for (const e of window.fuselab.stateLog) { if (e.at <= t || e.validation !== undefined) continue; "
                      "let sent = null; for (const s of sends) { if (s.at >= e.at) break; "
                      "if (s.linear === e.stick[0] && s.angular === e.stick[1]) sent = s.at; } "
                      "if (sent !== null && sent > t) return e.at - t; } return null;")
                got = None
                deadline = time.monotonic() + 2.0
                while got is None and time.monotonic() < deadline:
                    time.sleep(0.05)
                    got = driver.execute_script(js, t_key)
                if got is not None:
                    lat.append(got)
                # the frame rate through the pause: a sample every 0.1 s
                until = time.monotonic() + (0.3 if down else 0.7)
                while time.monotonic() < until:
                    fps.append(driver.execute_script("return window.fuselab.fps"))
                    time.sleep(0.1)
        driver.find_element("id", "discard").click()
    finally:
        B.shut_down(server, driver)
        shutil.rmtree(tmp, ignore_errors=True)
    if not lat:
        raise B.Failure("no latency measured")
    report = {"events": len(lat), "control_period_ms": period * 1000,
              "latency_ms": {"median": statistics.median(lat), "p95": pct(lat, 95), "max": max(lat), "min": min(lat)},
              "fps": {"median": statistics.median(fps), "p5": pct(fps, 5), "min": min(fps), "samples": len(fps)}}
    if "--json" in argv:
        print(json.dumps(report, indent=2))
    else:
        l = report["latency_ms"]
        print(f"key event → first state applying it: median {l['median']:.1f} ms, p95 {l['p95']:.1f} ms, "
              f"max {l['max']:.1f} ms over {len(lat)} events (control period {period * 1000:.0f} ms); "
              f"page {report['fps']['median']} frames/s (p5 {report['fps']['p5']:.0f}, min {report['fps']['min']})")


if __name__ == "__main__":
    try:
        main(sys.argv[1:])
    except B.Failure as e:
        print(f"FAILED: {e}", file=sys.stderr)
        sys.exit(1)
