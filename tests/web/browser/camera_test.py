#!/usr/bin/python3
"""The teach page's camera inset in headless Chromium against `fuselab teach --camera`.

Usage: camera_test.py FUSELAB_BINARY SOURCE_DIR

hello says camera; after Start, camera messages arrive while driving and the inset (#camera) shows
the last one: a decoded PNG of the message's width × height, and a screenshot of the inset is not
one flat colour (the camera sees the world).
"""
import os
import shutil
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import browser as B  # noqa: E402


def main(argv):
    if len(argv) < 2:
        raise B.Failure("usage: camera_test.py FUSELAB_BINARY SOURCE_DIR")
    binary, src = os.path.abspath(argv[0]), os.path.abspath(argv[1])
    B.require_browser()
    B.in_own_netns()
    from selenium.webdriver.common.action_chains import ActionChains
    from selenium.webdriver.common.keys import Keys
    tmp = tempfile.mkdtemp(prefix="fuselab-camera-test-")
    server = driver = None
    try:
        server = B.Server(binary, ["config/scenario1.yaml", "--demo", "medium", "--port", "0", "--camera", "--out",
                                   os.path.join(tmp, "out")], cwd=src)
        driver = B.chromium(os.path.join(tmp, "profile"))
        driver.get(server.url)
        B.wait_state(driver, "ready", 60)
        B.check(driver.execute_script("return window.fuselab.hello.camera") is True, "hello: camera true")
        B.check(driver.execute_script("return !document.getElementById('camera').hidden"), "the camera inset is shown")
        driver.find_element("id", "start").click()
        B.wait_state(driver, "driving", 20)
        ActionChains(driver).key_down(Keys.ARROW_UP).perform()
        time.sleep(2.0)
        ActionChains(driver).key_up(Keys.ARROW_UP).perform()
        cam = B.wait_for(driver, "window.fuselab.camera && window.fuselab.camera.count >= 2 && window.fuselab.camera", 20,
                         "two camera messages")
        B.wait_for(driver, "document.getElementById('camera-img').complete && document.getElementById('camera-img').naturalWidth > 0",
                   5, "the inset's image decoded")
        nat = driver.execute_script("const i = document.getElementById('camera-img'); return [i.naturalWidth, i.naturalHeight]")
        B.check(nat == [cam["width"], cam["height"]], f"the inset shows a {cam['width']}×{cam['height']} PNG ({nat[0]}×{nat[1]})")
        rect = driver.execute_script("const r = document.getElementById('camera-img').getBoundingClientRect(); "
                                     "return [r.left, r.top, r.width, r.height]")
        png = driver.get_screenshot_as_png()
        with open(os.path.join(tmp, "camera.png"), "wb") as f:
            f.write(png)
        w, h, px = B.decode_png(png)
        x0, y0 = int(rect[0]) + 2, int(rect[1]) + 2
        x1, y1 = min(w, int(rect[0] + rect[2]) - 2), min(h, int(rect[1] + rect[3]) - 2)
        colours = {tuple(px[y][x]) for y in range(y0, y1, 4) for x in range(x0, x1, 4)}
        B.check(len(colours) > 8, f"the inset on the screenshot is an image, not a flat colour ({len(colours)} colours)")
        errs = [e for e in B.page_errors(driver) if "favicon" not in e]
        B.check(not errs, f"no errors in the page's console ({errs})")
    finally:
        B.shut_down(server, driver)
        if os.environ.get("FUSELAB_BROWSER_KEEP"):
            print(f"kept {tmp}", flush=True)
        else:
            shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    B.run_main(main)
