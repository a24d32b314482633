#!/usr/bin/python3
"""`fuselab bench --teach` runs in headless Chromium and reports its figures (their shape, not their size).

Usage: bench_teach_test.py FUSELAB_BINARY SOURCE_DIR

`fuselab bench --teach --json --presses 3` exits 0 with a report: 1..6 key events (3 presses and their
releases), the control period config/pioneer3dx.yaml gives (physics.control_period_s), latencies
median ≤ p95 ≤ max, frame rates p5 ≤ median, the targets (period + 30 ms, 30 frames/s) and verdicts
that follow from the figures; the text output (no --json) has its latency, frame-rate and verdict
lines. The bench makes its own network namespace (latency.py's). With /dev/null mounted over chromium (a
user and mount namespace; skipped, saying so, where the kernel refuses one) it exits 1 with one line
naming headless Chromium.
"""
import json
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import browser as B  # noqa: E402


def main(argv):
    if len(argv) < 2:
        raise B.Failure("usage: bench_teach_test.py FUSELAB_BINARY SOURCE_DIR")
    binary, src = os.path.abspath(argv[0]), os.path.abspath(argv[1])
    B.require_browser()
    import yaml
    with open(os.path.join(src, "config/pioneer3dx.yaml")) as f:
        period_ms = 1000.0 * float(yaml.safe_load(f)["physics"]["control_period_s"])
    p = subprocess.run([binary, "bench", "--teach", "--json", "--presses", "3"], cwd=src, capture_output=True, text=True, timeout=300)
    B.check(p.returncode == 0, f"fuselab bench --teach --json exits 0 ({p.returncode}: {p.stderr.strip()!r})")
    j = json.loads(p.stdout)
    t = j["teach"]
    B.check(j["settings"]["presses"] == 3, "settings.presses is 3")
    B.check(1 <= t["events"] <= 6, f"1..6 key events measured ({t['events']})")
    B.check(abs(t["control_period_ms"] - period_ms) < 1e-9, f"the control period {t['control_period_ms']} ms (config: {period_ms})")
    l, fps = t["latency_ms"], t["fps"]
    B.check(0 < l["median"] <= l["p95"] <= l["max"], f"latency median ≤ p95 ≤ max ({l})")
    B.check(0 < fps["p5"] <= fps["median"], f"frame rate p5 ≤ median ({fps})")
    B.check(t["targets"] == {"latency_p95_max_ms": period_ms + 30.0, "fps_median_min": 30.0}, f"the targets ({t['targets']})")
    B.check(t["latency_ok"] == (l["p95"] <= period_ms + 30.0) and t["fps_ok"] == (fps["median"] >= 30.0)
            and t["meets_targets"] == (t["latency_ok"] and t["fps_ok"]), "the verdicts follow from the figures")
    p = subprocess.run([binary, "bench", "--teach", "--presses", "1"], cwd=src, capture_output=True, text=True, timeout=300)
    B.check(p.returncode == 0, f"fuselab bench --teach exits 0 ({p.returncode}: {p.stderr.strip()!r})")
    lines = p.stdout.splitlines()
    B.check(len(lines) == 4 and "key event -> first state applying it: median" in lines[1] and "p95" in lines[1]
            and "page frames/s: median" in lines[2] and lines[3].startswith("  verdict: "), f"the text output ({lines})")

    # without chromium (/dev/null mounted over it in a mount namespace of a user namespace): one line,
    # exit 1, before anything starts
    chromium = next(c for c in B.CHROMIUM_CANDIDATES if os.access(c, os.X_OK))
    hide = " && ".join(f"mount --bind /dev/null {c}" for c in B.CHROMIUM_CANDIDATES if os.path.exists(c))
    probe = subprocess.run(["unshare", "-rm", "sh", "-c", f"{hide} && echo hidden"], capture_output=True, text=True, timeout=60)
    if probe.stdout.strip() != "hidden":
        print(f"skipped the missing-browser case: no user and mount namespace here ({probe.stderr.strip()!r})", flush=True)
        return
    p = subprocess.run(["unshare", "-rm", "sh", "-c", f'{hide} && exec "$0" bench --teach', binary],
                       cwd=src, capture_output=True, text=True, timeout=60)
    lines = p.stderr.strip().splitlines()
    B.check(p.returncode == 1 and len(lines) == 1 and lines[0].startswith("fuselab: ") and "headless Chromium" in lines[0]
            and p.stdout == "", f"without {chromium}: exit 1 and one line naming it ({p.returncode}: {p.stderr.strip()!r})")


if __name__ == "__main__":
    B.run_main(main)
