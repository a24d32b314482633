#!/usr/bin/python3
"""The teach page's behaviour in headless Chromium against a real `fuselab teach`.

Usage: page_test.py FUSELAB_BINARY SOURCE_DIR

- the keys ramp the stick: 0.5 units/s toward ±0.25 (read window.fuselab.stick 0.25 s and 0.5 s
  after the key went down, and after it came up), ±0.5 at 1.0 units/s with Shift, W A S D like the
  arrows, Space to 0 at once (and a key held through Space does not count until pressed again);
- the on-screen stick follows a held pointer and returns to 0 when let go; a gamepad's left stick
  (navigator.getGamepads faked) gives up = +linear, right = −angular, and within its dead zone the
  keys stay in charge;
- nothing is sent while ready with the stick still, a stick message every animation frame while
  driving; the server applies the page's stick: after Start the state messages echo it;
- the pose drawn at each animation frame lies between the last two ticks' poses and changes from
  frame to frame;
- "follow the robot" puts the drawn pose at the canvas's centre, unticked the world's bounds fit;
- a second browser is a read-only watcher: role watcher, every button disabled, its keys move
  nothing and send nothing, and it follows the driver's state and ticks;
- a control waits for its answer with every button disabled; a try that cannot be written (a file
  where the teacher's folder goes) shows the server's error and the state error, Try again leaves it;
- Discard returns to ready; the driver's page closing mid-drive pauses it (the watcher is told, no
  ticks), a new page becomes the driver and the drive resumes; Quit ends the server with exit 0 and
  the page disables its buttons.
"""
import json
import os
import shutil
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import browser as B  # noqa: E402

BUTTONS = ["start", "finish", "discard", "again", "quit"]


def enabled_buttons(d):
    return d.execute_script(f"return {json.dumps(BUTTONS)}.filter(b => !document.getElementById(b).disabled)")


def stick_at(d):
    """The stick and the page's own time since the last key change (s)."""
    r = d.execute_script(
        "const s = window.fuselab.stick; return [s.linear, s.angular, (performance.now() - window.fuselab.lastKeyTime) / 1000]")
    return r[0], r[1], r[2]


class Late(Exception):
    """The test read the stick too late to see it on its ramp (a loaded machine): press again."""


def ramp_checks(d, keys_down, axis, sign, key_value, rate, what):
    """Holds keys (ActionChains), checks the axis at ~0.25 s and ≥ 0.5 s, releases, checks the way back."""
    for attempt in range(3):
        try:
            return ramp_once(d, keys_down, axis, sign, key_value, rate, what)
        except Late as e:
            print(f"{what}: {e}; again", flush=True)
            time.sleep(0.6)
    raise B.Failure(f"{what}: the stick could not be read on its ramp in three tries (the machine is too slow)")


def ramp_once(d, keys_down, axis, sign, key_value, rate, what):
    from selenium.webdriver.common.action_chains import ActionChains
    idx = 0 if axis == "linear" else 1

    def release():
        a = ActionChains(d)
        for k in reversed(keys_down):
            a.key_up(k)
        a.perform()

    a = ActionChains(d)
    for k in keys_down:
        a.key_down(k)
    t0 = time.monotonic()
    a.perform()
    time.sleep(0.25)
    vals = stick_at(d)
    t_test = time.monotonic() - t0
    v, since = vals[idx], vals[2]
    if since > 0.9 * key_value / rate:
        release()
        raise Late(f"read {since:.3f} s after the key")
    B.check(0.2 <= since <= t_test + 0.05, f"{what}: the page saw the key {since:.3f} s ago (test: {t_test:.3f} s)")
    expect = sign * min(key_value, rate * since)
    B.check(abs(v - expect) <= 0.01 and abs(v) < key_value,
            f"{what}: {axis} {v:.4f} after {since:.3f} s, on the ramp of {rate} units/s (expected {expect:.4f})")
    other = vals[1 - idx]
    B.check(other == 0, f"{what}: the other axis stays 0 ({other})")
    # the page may see the key later than the test sent it (a loaded machine): wait 0.55 s from when the
    # page saw it, by the page's own clock
    seen = t_test - since
    time.sleep(max(0.0, seen + 0.55 - (time.monotonic() - t0)))
    vals = stick_at(d)
    v, since = vals[idx], vals[2]
    B.check(since >= 0.5 and v == sign * key_value,
            f"{what}: {axis} reaches {sign * key_value} in 0.5 s and stays ({v} after {since:.3f} s)")
    time.sleep(0.3)
    v = stick_at(d)[idx]
    B.check(v == sign * key_value, f"{what}: {axis} still {sign * key_value} 0.85 s after the key went down ({v})")
    release()
    time.sleep(0.25)
    vals = stick_at(d)
    v, since = vals[idx], vals[2]
    if since > 0.9 * key_value / rate:
        time.sleep(0.6)
        raise Late(f"read {since:.3f} s after the release")
    expect = sign * max(0.0, key_value - rate * since)
    B.check(abs(v - expect) <= 0.01 and 0 < abs(v) < key_value,
            f"{what}: on release {axis} {v:.4f} after {since:.3f} s, back toward 0 at {rate} units/s (expected {expect:.4f})")
    time.sleep(max(0.0, 0.55 - since))
    vals = stick_at(d)
    v, since = vals[idx], vals[2]
    B.check(since >= 0.5 and v == 0, f"{what}: {axis} back at 0 0.5 s after the release ({v} after {since:.3f} s)")


def main(argv):
    if len(argv) < 2:
        raise B.Failure("usage: page_test.py FUSELAB_BINARY SOURCE_DIR")
    binary, src = argv[0], argv[1]
    B.require_browser()
    B.in_own_netns()
    from selenium.webdriver.common.action_chains import ActionChains
    from selenium.webdriver.common.keys import Keys

    tmp = tempfile.mkdtemp(prefix="fuselab-page-test-")
    server = driver = watcher = None
    try:
        server = B.Server(binary, ["config/scenario1.yaml", "--demo", "medium", "--port", "0", "--out",
                                   os.path.join(tmp, "out")], cwd=src)
        print(f"server pid {server.pid}: {server.url}", flush=True)
        driver = B.chromium(os.path.join(tmp, "profile-driver"))
        driver.get(server.url)
        B.wait_state(driver, "ready", 60)
        B.check(driver.execute_script("return document.body.dataset.role") == "driver", "the first page is the driver")
        B.check(enabled_buttons(driver) == ["start", "quit"], f"ready: Start and Quit enabled ({enabled_buttons(driver)})")
        B.wait_for(driver, "window.fuselab.geometry && window.fuselab.geometry.walls.length > 0", 10, "the geometry")

        # the ramps, before Start (the page steers in every state; the server ignores it until driving)
        ramp_checks(driver, [Keys.ARROW_UP], "linear", +1, 0.25, 0.5, "ArrowUp")
        ramp_checks(driver, [Keys.ARROW_DOWN], "linear", -1, 0.25, 0.5, "ArrowDown")
        ramp_checks(driver, [Keys.ARROW_LEFT], "angular", +1, 0.25, 0.5, "ArrowLeft (left = counter-clockwise, positive)")
        ramp_checks(driver, [Keys.ARROW_RIGHT], "angular", -1, 0.25, 0.5, "ArrowRight")
        ramp_checks(driver, ["w"], "linear", +1, 0.25, 0.5, "W")
        ramp_checks(driver, ["d"], "angular", -1, 0.25, 0.5, "D")
        ramp_checks(driver, [Keys.SHIFT, Keys.ARROW_LEFT], "angular", +1, 0.5, 1.0, "Shift+ArrowLeft")

        # Space: both axes to 0 at once, and the key held through it does not count again
        ActionChains(driver).key_down(Keys.ARROW_UP).key_down(Keys.ARROW_LEFT).perform()
        time.sleep(0.6)
        lin, ang, _ = stick_at(driver)
        B.check(lin == 0.25 and ang == 0.25, f"ArrowUp+ArrowLeft: both axes at 0.25 ({lin}, {ang})")
        ActionChains(driver).key_down(Keys.SPACE).perform()
        lin, ang, _ = stick_at(driver)
        B.check(lin == 0 and ang == 0, f"Space: both axes 0 at once ({lin}, {ang})")
        time.sleep(0.3)
        lin, ang, _ = stick_at(driver)
        B.check(lin == 0 and ang == 0, f"Space: still 0 with the arrows held ({lin}, {ang})")
        ActionChains(driver).key_up(Keys.SPACE).key_up(Keys.ARROW_LEFT).key_up(Keys.ARROW_UP).perform()
        time.sleep(0.1)

        # the on-screen stick: a pointer held half a radius up and a quarter left of the pad's centre
        pad = driver.find_element("id", "touch")
        r = pad.size["width"] / 2
        ActionChains(driver).move_to_element(pad).move_by_offset(-r / 4, -r / 2).click_and_hold().perform()
        time.sleep(0.1)
        s = driver.execute_script("return window.fuselab.stick")
        B.check(s["source"] == "touch" and abs(s["linear"] - 0.5) < 0.03 and abs(s["angular"] - 0.25) < 0.03,
                f"on-screen stick up and left: linear 0.5, angular 0.25 ({s})")
        ActionChains(driver).release().perform()
        time.sleep(0.1)
        s = driver.execute_script("return window.fuselab.stick")
        B.check(s["source"] == "keys" and s["linear"] == 0 and s["angular"] == 0, f"on-screen stick let go: 0 ({s})")

        # a gamepad (the Gamepad API, faked): the left stick pushed forward and right
        driver.execute_script(
            "Object.defineProperty(navigator, 'getGamepads', {configurable: true, value: () => "
            "[{connected: true, axes: [0.4, -0.6, 0, 0], buttons: []}]})")
        time.sleep(0.1)
        s = driver.execute_script("return window.fuselab.stick")
        B.check(s["source"] == "gamepad" and s["linear"] == 0.6 and s["angular"] == -0.4,
                f"gamepad axes (0.4, -0.6): linear 0.6 (up = forward), angular -0.4 (right = clockwise) ({s})")
        driver.execute_script(
            "Object.defineProperty(navigator, 'getGamepads', {configurable: true, value: () => "
            "[{connected: true, axes: [0.03, -0.05, 0, 0], buttons: []}]})")
        time.sleep(0.1)
        s = driver.execute_script("return window.fuselab.stick")
        B.check(s["source"] == "keys" and s["linear"] == 0, f"a gamepad within its dead zone leaves the keys in charge ({s})")

        # ready, the stick still: nothing sent
        n0 = driver.execute_script("return window.fuselab.sentCount")
        time.sleep(0.5)
        n1 = driver.execute_script("return window.fuselab.sentCount")
        B.check(n1 == n0, f"ready with the stick still: no stick messages ({n1 - n0} in 0.5 s)")

        # a second browser: the watcher
        watcher = B.chromium(os.path.join(tmp, "profile-watcher"))
        watcher.get(server.url)
        B.wait_state(watcher, "ready", 30)
        B.check(watcher.execute_script("return document.body.dataset.role") == "watcher", "the second page is a watcher")
        B.check(enabled_buttons(watcher) == [], f"watcher: every button disabled ({enabled_buttons(watcher)})")
        ActionChains(watcher).key_down(Keys.ARROW_UP).perform()
        time.sleep(0.4)
        s = watcher.execute_script("return [window.fuselab.stick.linear, window.fuselab.sentCount]")
        ActionChains(watcher).key_up(Keys.ARROW_UP).perform()
        B.check(s == [0, 0], f"watcher: its keys move no stick and send nothing (stick, sent = {s})")
        B.check(driver.execute_script("return document.body.dataset.role") == "driver", "the driver stays the driver")

        # Start: the server applies the driver's stick, the watcher follows
        driver.find_element("id", "start").click()
        B.wait_state(driver, "driving", 30)
        B.wait_state(watcher, "driving", 10)
        B.check(set(enabled_buttons(driver)) >= {"finish", "quit"} and "start" not in enabled_buttons(driver),
                f"driving: Finish and Quit enabled, Start not ({enabled_buttons(driver)})")
        B.check(enabled_buttons(watcher) == [], "watcher while driving: every button disabled")
        n0, f0 = driver.execute_script("return [window.fuselab.sentCount, performance.now()]")
        time.sleep(1.0)
        n1, f1, fps = driver.execute_script("return [window.fuselab.sentCount, performance.now(), window.fuselab.fps]")
        rate = (n1 - n0) / ((f1 - f0) / 1000)
        B.check(rate >= 0.9 * fps - 2 and rate >= 20,
                f"driving: a stick message every animation frame ({rate:.1f}/s at {fps} frames/s), the stick still")
        ActionChains(driver).key_down("w").perform()
        time.sleep(0.7)
        B.wait_for(driver, "window.fuselab.lastState && window.fuselab.lastState.stick[0] === 0.25", 3,
                   "a state message applying the page's stick 0.25")
        # the pose drawn between the last two ticks, moving smoothly within a tick
        samples = driver.execute_async_script(
            "const done = arguments[arguments.length - 1], out = []; "
            "function f() { const a = window.fuselab.prevState, b = window.fuselab.lastState, p = window.fuselab.drawnPose; "
            "if (a && b && p) out.push([a.tick, b.tick, a.pose, b.pose, p]); "
            "if (out.length < 30) requestAnimationFrame(f); else done(out); } requestAnimationFrame(f);")
        drawn_x = set()
        for ta, tb, pa, pb, p in samples:
            dx, dy = pb[0] - pa[0], pb[1] - pa[1]
            n2 = dx * dx + dy * dy
            if tb != ta + 1 or not n2 > 0:
                raise B.Failure(f"interpolation between ticks {ta} and {tb}, poses {pa} and {pb}: not consecutive or not moving")
            u = ((p[0] - pa[0]) * dx + (p[1] - pa[1]) * dy) / n2
            off = abs((p[0] - pa[0]) * dy - (p[1] - pa[1]) * dx) / n2 ** 0.5
            if not (-1e-9 <= u <= 1 + 1e-9 and off < 1e-6):
                raise B.Failure(f"the drawn pose {p} is not between the ticks' poses {pa} and {pb} (u {u}, off {off})")
            drawn_x.add(round(p[0], 9))
        print(f"ok: {len(samples)} frames: the drawn pose between the last two ticks' poses", flush=True)
        B.check(len(drawn_x) >= 0.6 * len({s[1] for s in samples}) * 3,
                f"the drawn pose changes from frame to frame, not once a tick ({len(drawn_x)} poses in "
                f"{len(samples)} frames over {len({s[1] for s in samples})} ticks)")
        ActionChains(driver).key_up("w").perform()
        B.wait_for(driver, "window.fuselab.lastState && window.fuselab.lastState.stick[0] === 0", 3,
                   "a state message applying the stick back at 0")
        t_driver = driver.execute_script("return window.fuselab.lastState.tick")
        B.wait_for(watcher, f"window.fuselab.lastState && window.fuselab.lastState.tick >= {t_driver}", 3,
                   "the watcher receiving the same ticks")
        wp = watcher.execute_script("return window.fuselab.lastState.pose")
        B.check(wp[0] > -3.0 + 0.01, f"the watcher sees the robot moved forward (x = {wp[0]:.3f})")
        # follow the robot: the drawn pose at the canvas's centre; unticked: the whole world in view
        driver.find_element("id", "follow").click()
        time.sleep(0.2)
        f = driver.execute_script(
            "const p = window.fuselab.drawnPose, c = window.fuselab.worldToClient(p[0], p[1]), "
            "r = document.getElementById('world').getBoundingClientRect(); "
            "return [window.fuselab.follow, c[0] - (r.left + r.width / 2), c[1] - (r.top + r.height / 2)]")
        B.check(f[0] is True and abs(f[1]) < 1 and abs(f[2]) < 1, f"follow: the robot at the canvas's centre (offset {f[1:]})")
        driver.find_element("id", "follow").click()
        time.sleep(0.2)
        corners = driver.execute_script(
            "const b = window.fuselab.geometry.bounds, r = document.getElementById('world').getBoundingClientRect(); "
            "return [window.fuselab.follow, r.left, r.top, r.right, r.bottom, ...window.fuselab.worldToClient(b[0], b[1]), "
            "...window.fuselab.worldToClient(b[2], b[3])]")
        fol, l, t, rr, bb, x0, y0, x1, y1 = corners
        B.check(fol is False and l <= x0 < x1 <= rr and t <= y1 < y0 <= bb,
                f"whole world: the bounds inside the canvas ({corners[5:]} in {corners[1:5]})")

        errs = B.page_errors(driver) + B.page_errors(watcher)
        errs = [e for e in errs if "favicon" not in e]
        B.check(not errs, f"no errors in the pages' consoles ({errs})")

        # a try that cannot be written: the server's error is shown, the page in state error, Try again
        out = os.path.join(tmp, "out")
        os.makedirs(out, exist_ok=True)
        with open(os.path.join(out, "anonymous"), "w") as f:
            f.write("a file where the teacher's folder goes\n")
        # the click and the look at the buttons in one script: before any answer can arrive
        right_after = driver.execute_script(
            f"document.getElementById('finish').click(); return {json.dumps(BUTTONS)}.filter(b => !document.getElementById(b).disabled)")
        B.check(right_after == [], f"a control sent: every button waits for the answer ({right_after})")
        B.wait_state(driver, "error", 30)
        msg = driver.execute_script("const e = document.getElementById('error'); return e.hidden ? null : e.textContent")
        B.check(bool(msg) and "anonymous" in msg, f"the server's error is shown ({msg!r})")
        B.check(enabled_buttons(driver) == ["again", "quit"], f"error: Try again and Quit enabled ({enabled_buttons(driver)})")
        B.wait_state(watcher, "error", 10)
        os.remove(os.path.join(out, "anonymous"))
        driver.find_element("id", "again").click()
        B.wait_state(driver, "ready", 20)
        B.check(driver.execute_script("return document.getElementById('error').hidden"), "ready again: the error is cleared")
        driver.find_element("id", "start").click()
        B.wait_state(driver, "driving", 20)
        B.wait_for(driver, "window.fuselab.lastState", 10, "the new drive's first state")

        # Discard: back to ready, the drive's trail gone; Quit: the server ends (exit 0), the page says so
        driver.find_element("id", "discard").click()
        B.wait_state(driver, "ready", 20)
        B.check(enabled_buttons(driver) == ["start", "quit"], f"discarded: ready again ({enabled_buttons(driver)})")
        B.check(driver.execute_script("return window.fuselab.lastState") is None, "discarded: the drive's states are gone")
        B.wait_state(watcher, "ready", 10)

        # the driver's page closes mid-drive: the watcher is told, a new page drives on where it stopped
        driver.find_element("id", "start").click()
        B.wait_state(driver, "driving", 20)
        B.wait_for(driver, "window.fuselab.lastState && window.fuselab.lastState.tick >= 5", 10, "five ticks")
        driver.quit()
        driver = None
        B.wait_for(watcher, "document.getElementById('message').textContent.includes('paused')", 10,
                   "the watcher told the drive is paused")
        paused_tick = watcher.execute_script("return window.fuselab.lastState.tick")
        time.sleep(0.5)
        B.check(watcher.execute_script("return window.fuselab.lastState.tick") == paused_tick,
                f"paused: no ticks without a driver (tick {paused_tick})")
        driver = B.chromium(os.path.join(tmp, "profile-driver-2"))
        driver.get(server.url)
        B.wait_state(driver, "driving", 30)
        B.check(driver.execute_script("return document.body.dataset.role") == "driver", "a new page becomes the driver")
        B.check(enabled_buttons(driver) == ["finish", "discard", "quit"], f"the new driver may finish ({enabled_buttons(driver)})")
        t = B.wait_for(driver, "window.fuselab.lastState && window.fuselab.lastState.tick", 10, "the resumed drive's states")
        B.check(t > paused_tick, f"the drive resumed where it stopped (tick {t} after {paused_tick})")
        B.check(watcher.execute_script("return document.body.dataset.role") == "watcher", "the watcher stays a watcher")
        driver.find_element("id", "quit").click()
        rc = server.wait(20)
        B.check(rc == 0, f"Quit: fuselab teach exits 0 ({rc})")
        B.wait_for(driver, "document.getElementById('message').textContent.includes('closed')", 10, "the page saying the server closed")
        B.check(enabled_buttons(driver) == [], f"after Quit: every button disabled ({enabled_buttons(driver)})")
        B.check(driver.execute_script("return document.body.dataset.state") in ("done", "ready"),
                f"after Quit: data-state {driver.execute_script('return document.body.dataset.state')}")
    finally:
        rc = B.shut_down(server, watcher, driver)
        if server:
            print(f"server stopped (exit {rc})", flush=True)
            if os.environ.get("FUSELAB_BROWSER_KEEP"):
                print(f"kept {tmp}; server log {server.log_path}")
        if not os.environ.get("FUSELAB_BROWSER_KEEP"):
            shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    B.run_main(main)
