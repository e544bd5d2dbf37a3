#!/usr/bin/env python3
"""MAVProxy, scripted as a user types it, against `autopilot sim --realtime` over UDP:
`param fetch`, `mode MANUAL`, `rc 1 1800` (seen in `status SERVO_OUTPUT_RAW`), `mode AUTO`,
`wp load FILE` (a `QGC WPL 110` file written by `autopilot mission convert`) and `wp list`.
MAVProxy's own output is checked (parameters received, mode changes, the waypoints listed
back), and how long each step took is printed ('time STEP: S s').

Usage: mavproxy_e2e.py AUTOPILOT_BINARY REPO_ROOT.  Prints one line per check, then
'N passed, 0 failed'.
"""
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import threading
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import wwlink  # noqa: E402
from wwlink import check  # noqa: E402

AUTOPILOT, ROOT = sys.argv[1], sys.argv[2]
TIMES = []


class Mavproxy:
    """mavproxy.py with its standard input and output: commands in, lines out."""

    def __init__(self, port, tmp):
        exe = shutil.which("mavproxy.py")
        self.proc = subprocess.Popen(
            [exe, f"--master=udpout:127.0.0.1:{port}", f"--state-basedir={tmp}",
             "--dialect=windward"],
            cwd=tmp, stdin=subprocess.PIPE, stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT, text=True, bufsize=1, env=windward_dialect(tmp))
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


def windward_dialect(tmp):
    """The environment of a MAVProxy that knows Windward's dialect (`--dialect=windward`), as
    a user gets by generating it into pymavlink's dialects (assets/mavlink/README.md): here
    generated into `tmp` and added to `pymavlink.dialects.v20` by a sitecustomize, leaving
    the installed pymavlink untouched. Without it MAVProxy sends the position of a command
    its dialect lacks as whole degrees (MAVProxy's wp_to_mission_item_int)."""
    dialect = os.path.join(tmp, "dialect")
    hook = os.path.join(tmp, "hook")
    os.makedirs(dialect)
    os.makedirs(hook)
    wwlink.generate_dialect(ROOT, dialect)
    with open(os.path.join(hook, "sitecustomize.py"), "w") as f:
        f.write("import pymavlink.dialects.v20 as v20\n"
                f"v20.__path__.append({dialect!r})\n")
    env = dict(os.environ)
    env["PYTHONPATH"] = hook + os.pathsep + env.get("PYTHONPATH", "")
    env["MAVLINK20"] = "1"
    return env


def step(mp, name, command, pattern, timeout):
    """Types `command`, waits for `pattern`; checks it came and records the time it took."""
    start = time.time()
    mp.send(command)
    line = mp.expect(pattern, timeout)
    took = time.time() - start
    check(f"MAVProxy `{command}`: {name}", line is not None, mp.output())
    TIMES.append((command, took))
    return line


def main():
    with tempfile.TemporaryDirectory() as tmp:
        wpl = os.path.join(tmp, "paper-trial.waypoints")
        out = subprocess.run([AUTOPILOT, "mission", "convert", "assets/missions/paper-trial.toml",
                              wpl], cwd=ROOT, capture_output=True, text=True)
        check("autopilot mission convert writes the waypoint file", out.returncode == 0,
              out.stderr)
        port = wwlink.free_port()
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
            with open(wpl) as f:
                count = sum(1 for line in f if line.strip()) - 1
            step(mp, "file read", f"wp load {wpl}", rf"Loaded {count} waypoints", 10)
            t0 = time.time()
            sent = mp.expect(rf"Sent all {count} waypoints", 15)
            check("MAVProxy `wp load`: the waypoints sent", sent is not None, mp.output())
            accepted = mp.expect(r"MISSION_ACK: TYPE_MISSION: ACCEPTED", 15)
            check("MAVProxy `wp load`: the boat accepts the mission", accepted is not None,
                  mp.output())
            TIMES.append(("wp load (upload)", time.time() - t0))
            time.sleep(1)
            step(mp, "the waypoints listed back", "wp list", rf"Saved {count} waypoints", 20)
            listed = mp.output()
            check("MAVProxy lists the marks A and B",
                  "50.9350000000 -1.3960000000" in listed
                  and "50.9351799000 -1.3960000000" in listed, listed)
        finally:
            if mp is not None:
                mp.quit()
            wwlink.stop(boat)
    for what, took in TIMES:
        print(f"time {what}: {took:.2f} s", flush=True)
    wwlink.summary()


if __name__ == "__main__":
    main()
