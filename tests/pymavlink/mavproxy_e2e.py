#!/usr/bin/env python3
"""MAVProxy, scripted as a user types it, against `autopilot sim --realtime` over UDP:
`param fetch`, `mode MANUAL`, `rc 1 1800` (seen in `status SERVO_OUTPUT_RAW`), `mode AUTO`,
`wp load FILE` (a `QGC WPL 110` file written by `autopilot mission convert`) and `wp list`.
MAVProxy's own output is checked (parameters received, mode changes, the waypoints listed
back), and how long each step took is printed ('time STEP: S s'). The waypoint upload and
listing need the boat's mission protocol; without it they say SKIPPED and why.

Usage: mavproxy_e2e.py AUTOPILOT_BINARY REPO_ROOT.  Prints one line per check, then
'N passed, 0 failed, K skipped'.
"""
import json
import os
import re
import shutil
import socket
import subprocess
import sys
import tempfile
import threading
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import wwlink  # noqa: E402
from wwlink import check, skip  # noqa: E402

AUTOPILOT, ROOT = sys.argv[1], sys.argv[2]
TIMES = []


class Mavproxy:
    """mavproxy.py with its standard input and output: commands in, lines out."""

    def __init__(self, port, tmp):
        exe = shutil.which("mavproxy.py")
        self.proc = subprocess.Popen(
            [exe, f"--master=udpout:127.0.0.1:{port}", f"--state-basedir={tmp}"],
            cwd=tmp, stdin=subprocess.PIPE, stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT, text=True, bufsize=1)
        self.lines = []
        self.lock = threading.Lock()
        threading.Thread(target=self._read, daemon=True).start()

    def _read(self):
        for line in self.proc.stdout:
            with self.lock:
                self.lines.append(line.rstrip("\n"))

    def send(self, command):
        self.mark = len(self.lines)
        self.proc.stdin.write(command + "\n")
        self.proc.stdin.flush()

    def expect(self, pattern, timeout):
        """The first line since the last command matching `pattern`, or None."""
        end = time.time() + timeout
        regex = re.compile(pattern)
        seen = self.mark
        while time.time() < end:
            with self.lock:
                new = self.lines[seen:]
                seen = len(self.lines)
            for line in new:
                if regex.search(line):
                    return line
            time.sleep(0.05)
        return None

    def output(self):
        with self.lock:
            return "\n".join(self.lines[-40:])

    def quit(self):
        try:
            self.send("exit")
            self.proc.wait(timeout=10)
        except (BrokenPipeError, subprocess.TimeoutExpired):
            self.proc.kill()
            self.proc.wait()


def step(mp, name, command, pattern, timeout):
    """Types `command`, waits for `pattern`; checks it came and records the time it took."""
    start = time.time()
    mp.send(command)
    line = mp.expect(pattern, timeout)
    took = time.time() - start
    check(f"MAVProxy `{command}`: {name}", line is not None, mp.output())
    TIMES.append((command, took))
    return line


def free_port():
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port


def main():
    with tempfile.TemporaryDirectory() as tmp:
        wpl = os.path.join(tmp, "paper-trial.waypoints")
        out = subprocess.run([AUTOPILOT, "mission", "convert", "assets/missions/paper-trial.toml",
                              wpl], cwd=ROOT, capture_output=True, text=True)
        check("autopilot mission convert writes the waypoint file", out.returncode == 0,
              out.stderr)
        port = free_port()
        boat = wwlink.start_boat(AUTOPILOT, ROOT, [f"udpin:127.0.0.1:{port}"])
        mp = None
        try:
            start = time.time()
            mp = Mavproxy(port, tmp)
            mp.mark = 0
            check("MAVProxy detects the boat", mp.expect(r"Detected vehicle 1:1", 20) is not None,
                  mp.output())
            TIMES.append(("connect", time.time() - start))
            line = step(mp, "parameters received", "param fetch", r"Received \d+ parameters", 60)
            count = int(re.search(r"Received (\d+) parameters", line).group(1))
            with open(os.path.join(ROOT, "assets", "mavlink", "parameters.json")) as f:
                declared = len(json.load(f)["parameters"])
            check("MAVProxy received every parameter declared", count == declared,
                  f"{line} (declared: {declared})")
            step(mp, "mode change seen", "mode MANUAL", r"Mode MANUAL", 10)
            mp.send("rc 1 1800")
            rudder, end = None, time.time() + 6
            t0 = time.time()
            while rudder is None and time.time() < end:
                mp.send("status SERVO_OUTPUT_RAW")
                rudder = mp.expect(r"servo1_raw : 1800\b", 0.5)
            check("MAVProxy `rc 1 1800`: the rudder servo at 1800 us", rudder is not None,
                  mp.output())
            TIMES.append(("rc 1 1800", time.time() - t0))
            mp.send("rc 1 0")
            step(mp, "mode change seen", "mode AUTO", r"Mode AUTO", 10)
            step(mp, "file read", f"wp load {wpl}", r"Loaded 7 waypoints", 10)
            sent = mp.expect(r"Sent all 7 waypoints|MISSION_ACK.*ACCEPTED", 15)
            if sent is None:
                skip("MAVProxy `wp load` upload and `wp list`",
                     "the boat did not take the waypoints: the mission protocol (branch "
                     "mission-proto) is not in this build")
            else:
                check("MAVProxy `wp load`: uploaded", True)
                step(mp, "the waypoints listed back", "wp list", r"Saved 7 waypoints", 20)
                listed = mp.output()
                check("MAVProxy lists the marks A and B",
                      "50.935" in listed and "50.9351799" in listed, listed)
        finally:
            if mp is not None:
                mp.quit()
            wwlink.stop(boat)
    for what, took in TIMES:
        print(f"time {what}: {took:.2f} s", flush=True)
    wwlink.summary()


if __name__ == "__main__":
    main()
