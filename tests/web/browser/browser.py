"""Shared pieces of the browser tests: the network namespace, the teach server, headless Chromium.

Every test runs inside a network namespace of its own (it re-executes itself under
`unshare --net` when it is not in one yet), so the server listens on a loopback nobody else sees.
The server is stopped by the pid this module recorded when it started it, also when the test fails.
"""
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time

CHROMIUM_CANDIDATES = ["/usr/bin/chromium", "/usr/bin/chromium-browser"]
CHROMEDRIVER = "/usr/bin/chromedriver"
WINDOW = (1280, 900)


class Failure(Exception):
    pass


def check(cond, what):
    """Fails the test with `what` when cond is false."""
    if not cond:
        raise Failure(what)
    print(f"ok: {what}", flush=True)


def loopback_up():
    """Sets the namespace's loopback interface up (SIOCGIFFLAGS / SIOCSIFFLAGS: no iproute2 needed)."""
    import fcntl
    import socket
    import struct
    SIOCGIFFLAGS, SIOCSIFFLAGS, IFF_UP = 0x8913, 0x8914, 0x1
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        req = struct.pack("16sH14s", b"lo", 0, b"")
        flags = struct.unpack("16sH14s", fcntl.ioctl(s.fileno(), SIOCGIFFLAGS, req))[1]
        fcntl.ioctl(s.fileno(), SIOCSIFFLAGS, struct.pack("16sH14s", b"lo", flags | IFF_UP, b""))


def in_own_netns():
    """Re-executes this script under `unshare --net` (a network namespace with only loopback), once,
    and sets loopback up there."""
    if os.environ.get("FUSELAB_BROWSER_NETNS") == "1":
        loopback_up()
        return
    if not shutil.which("unshare"):
        sys.exit("fuselab browser test: unshare (util-linux) is needed to run the server in a network namespace")
    env = dict(os.environ, FUSELAB_BROWSER_NETNS="1")
    os.execvpe("unshare", ["unshare", "--net", sys.executable, *sys.argv], env)


def require_browser():
    """The tests need Debian's chromium and chromium-driver and python3-selenium: a clear failure without them."""
    missing = []
    if not any(os.access(p, os.X_OK) for p in CHROMIUM_CANDIDATES):
        missing.append("chromium")
    if not os.access(CHROMEDRIVER, os.X_OK):
        missing.append("chromium-driver")
    try:
        import selenium  # noqa: F401
    except ImportError:
        missing.append("python3-selenium")
    try:
        import yaml  # noqa: F401
    except ImportError:
        missing.append("python3-yaml")
    if missing:
        print(f"FAILED: the browser tests need the Debian packages {' '.join(missing)} (tools/setup installs them)",
              file=sys.stderr, flush=True)
        sys.exit(1)


class Server:
    """`fuselab teach` (or `command`: `view`) started with --port 0; `url` is what it printed on its
    `open ...` line."""

    def __init__(self, binary, args, cwd, timeout_s=60, command="teach"):
        self.log_path = tempfile.mktemp(prefix=f"fuselab-{command}-", suffix=".log")
        self.log = open(self.log_path, "w+")
        self.proc = subprocess.Popen([binary, command, *args], cwd=cwd, stdout=subprocess.PIPE,
                                     stderr=self.log, text=True, bufsize=1)
        self.pid = self.proc.pid
        self.url = None
        self.lines = []
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            line = self.proc.stdout.readline()
            if not line:
                break
            self.lines.append(line.rstrip("\n"))
            m = re.match(r"^open (http://\S+/\?token=\S+)$", line.strip())
            if m:
                self.url = m.group(1)
                break
        if not self.url:
            self.stop()
            raise Failure(f"fuselab {command} printed no 'open http://HOST:PORT/?token=TOKEN' line: "
                          f"{self.lines!r}, stderr: {self.stderr()!r}")
        # keep draining stdout so the server never blocks on a full pipe
        import threading
        threading.Thread(target=self._drain, daemon=True).start()

    def _drain(self):
        for line in self.proc.stdout:
            self.lines.append(line.rstrip("\n"))

    def stderr(self):
        self.log.flush()
        with open(self.log_path) as f:
            return f.read()

    def wait(self, timeout_s):
        try:
            return self.proc.wait(timeout=timeout_s)
        except subprocess.TimeoutExpired:
            return None

    def stop(self):
        """Stops the server by the pid recorded at its start: SIGTERM, then SIGKILL after 5 s."""
        if self.proc.poll() is None:
            os.kill(self.pid, signal.SIGTERM)
            try:
                self.proc.wait(timeout=5)
            except subprocess.TimeoutExpired:
                os.kill(self.pid, signal.SIGKILL)
                self.proc.wait()
        return self.proc.returncode


def chromium(user_data_dir):
    """A headless Chromium (Debian's, through Debian's chromedriver) with a fixed window, device scale 1."""
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service
    binary = next(p for p in CHROMIUM_CANDIDATES if os.access(p, os.X_OK))
    opts = webdriver.ChromeOptions()
    opts.binary_location = binary
    for a in ["--headless=new", "--no-sandbox", f"--window-size={WINDOW[0]},{WINDOW[1]}",
              "--force-device-scale-factor=1", f"--user-data-dir={user_data_dir}", "--disable-gpu",
              "--disable-dev-shm-usage", "--no-first-run", "--disable-background-timer-throttling",
              "--disable-renderer-backgrounding", "--disable-backgrounding-occluded-windows",
              "--disable-extensions", "--disable-component-update", "--disable-sync",
              "--no-default-browser-check", "--disable-features=Translate,MediaRouter,OptimizationHints"]:
        opts.add_argument(a)
    opts.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    # the driver's path given: Selenium never looks for (or downloads) one of its own
    service = Service(executable_path=CHROMEDRIVER, log_path=os.devnull)
    return webdriver.Chrome(service=service, options=opts)


def wait_for(driver, js, timeout_s, what, poll_s=0.05):
    """Polls the JavaScript expression `js` until it is truthy; returns its value."""
    deadline = time.monotonic() + timeout_s
    last = None
    while time.monotonic() < deadline:
        last = driver.execute_script("return " + js)
        if last:
            return last
        time.sleep(poll_s)
    state = driver.execute_script("return document.body.dataset.state")
    error = driver.execute_script("return document.getElementById('error').textContent")
    raise Failure(f"timed out after {timeout_s} s waiting for {what} ({js} = {last!r}); "
                  f"page state {state!r}, error {error!r}")


def wait_state(driver, state, timeout_s):
    return wait_for(driver, f"document.body.dataset.state === {json.dumps(state)}", timeout_s, f"data-state={state}")


def browser_log(driver):
    try:
        return [e["message"] for e in driver.get_log("browser")]
    except Exception:
        return []


def page_errors(driver):
    """Console errors and uncaught exceptions of the page (a page that throws fails the test)."""
    return [m for m in browser_log(driver) if "SEVERE" in m or "Uncaught" in m]


def decode_png(data):
    """8-bit RGB or RGBA PNG bytes (what Chromium's screenshots are) → (width, height, rows of [r, g, b])."""
    import struct
    import zlib
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise Failure("not a PNG")
    pos, idat, w = 8, b"", None
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        pos += 12 + n
        if kind == b"IHDR":
            w, h, depth, ctype, _, _, interlace = struct.unpack(">IIBBBBB", body)
            if depth != 8 or ctype not in (2, 6) or interlace:
                raise Failure(f"PNG kind not decoded here (depth {depth}, colour type {ctype}, interlace {interlace})")
            bpp = 3 if ctype == 2 else 4
        elif kind == b"IDAT":
            idat += body
        elif kind == b"IEND":
            break
    raw = zlib.decompress(idat)
    stride = w * bpp
    rows, prev = [], bytearray(stride)
    for y in range(h):
        f = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b = prev[i]
            c = prev[i - bpp] if i >= bpp else 0
            if f == 1:
                line[i] = (line[i] + a) & 255
            elif f == 2:
                line[i] = (line[i] + b) & 255
            elif f == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else (b if pb <= pc else c))) & 255
        rows.append(bytes(line))
        prev = line
    return w, h, [[row[x * bpp:x * bpp + 3] for x in range(w)] for row in rows]


def hex_rgb(colour):
    """'#rrggbb' → (r, g, b)."""
    c = colour.lstrip("#")
    return tuple(int(c[i:i + 2], 16) for i in (0, 2, 4))


def run_main(main):
    """Runs main(args) and exits 0 on success, 1 with the reason on a Failure."""
    try:
        main(sys.argv[1:])
    except Failure as e:
        print(f"FAILED: {e}", file=sys.stderr, flush=True)
        sys.exit(1)
    print("PASSED", flush=True)


def shut_down(server, *drivers):
    """The end of every browser test, also after a failure: each browser quit (a browser that already
    died is no error), then the server stopped by its recorded pid. The server's exit code, or None."""
    for d in drivers:
        if d:
            try:
                d.quit()
            except Exception:
                pass
    return server.stop() if server else None

