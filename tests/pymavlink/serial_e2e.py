#!/usr/bin/env python3
"""The serial radio link end to end, with software no one here wrote: the boat
(`autopilot sim --realtime`, its link on `serial:PTY:57600`) on one end of a socat
pseudo-terminal pair at 57,600 baud, pymavlink on the other:
  1. heartbeat, parameters (list and set), mode change, RC override moving the rudder;
  2. a mission converted by `autopilot mission convert` to a `QGC WPL 110` file, read by
     pymavlink's own mavwp, uploaded and read back identical;
  3. a `.plan` written as QGroundControl writes one: converted to TOML by `autopilot mission
     convert`, then its mission and fence uploaded as QGroundControl uploads them and read back;
     an item Windward cannot sail refused with its MAV_MISSION_RESULT.
Usage: serial_e2e.py AUTOPILOT_BINARY REPO_ROOT.  Prints one line per check, then
'N passed, 0 failed'.
"""
import json
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import wwlink  # noqa: E402
from wwlink import check, mavutil  # noqa: E402
from pymavlink import mavwp  # noqa: E402

AUTOPILOT, ROOT = sys.argv[1], sys.argv[2]
MISSION, FENCE = 0, 1


def convert(src, dst):
    out = subprocess.run([AUTOPILOT, "mission", "convert", src, dst], cwd=ROOT,
                         capture_output=True, text=True)
    check(f"autopilot mission convert {os.path.basename(src)} -> {os.path.basename(dst)}",
          out.returncode == 0, out.stderr)
    return out.stdout


def wpl_mission(conn, tmp):
    wpl = os.path.join(tmp, "paper-trial.waypoints")
    convert("assets/missions/paper-trial.toml", wpl)
    loader = mavwp.MAVWPLoader()
    n = loader.load(wpl)
    # Every line after the `QGC WPL 110` header is an item: home, the marks, the settings.
    with open(wpl) as f:
        listed = sum(1 for line in f if line.strip()) - 1
    check("pymavlink's mavwp reads the waypoint file", n == listed and n >= 5, (n, listed))
    items = []
    for i in range(loader.count()):
        w = loader.wp(i)
        items.append(wwlink.item(w.seq, w.frame, w.command,
                                 [w.param1, w.param2, w.param3, w.param4, w.x, w.y, w.z],
                                 MISSION, w.autocontinue))
    ack = wwlink.upload(conn, items, MISSION)
    check("mission uploaded over the radio", ack is not None and ack.type == 0, ack)
    back = wwlink.download(conn, MISSION)
    check("mission read back identical", wwlink.same_items(items, back),
          [(m.seq, m.command, m.x, m.y) for m in back or []])


def plan_items(plan):
    """The plan's items as QGroundControl uploads them (home first, then the items; the fence
    polygon's vertices with their count)."""
    home = plan["mission"]["plannedHomePosition"]
    mission = [wwlink.item(0, 0, 16, [0, 0, 0, 0, home[0], home[1], home[2]], MISSION)]
    for i, it in enumerate(plan["mission"]["items"]):
        params = [float("nan") if p is None else p for p in it["params"]]
        mission.append(wwlink.item(i + 1, it["frame"], it["command"], params, MISSION,
                                   1 if it["autoContinue"] else 0))
    fence = []
    for polygon in plan["geoFence"]["polygons"]:
        command = 5001 if polygon["inclusion"] else 5002
        for lat, lon in polygon["polygon"]:
            fence.append(wwlink.item(len(fence), 3, command,
                                     [len(polygon["polygon"]), 0, 0, 0, lat, lon, 0], FENCE))
    return mission, fence


def qgc_plan(conn, tmp):
    path = os.path.join(ROOT, "tests", "data", "qgc", "three-marks.plan")
    said = convert(path, os.path.join(tmp, "three-marks.toml"))
    check("the .plan converts with its tasks and fence",
          "3 tasks, 3 marks, a safety zone of 4 corners" in said, said)
    with open(path) as f:
        plan = json.load(f)
    mission, fence = plan_items(plan)
    ack = wwlink.upload(conn, fence, FENCE)
    check(".plan fence uploaded", ack is not None and ack.type == 0, ack)
    ack = wwlink.upload(conn, mission, MISSION)
    check(".plan mission uploaded", ack is not None and ack.type == 0, ack)
    back = wwlink.download(conn, FENCE)
    check(".plan fence read back identical", wwlink.same_items(fence, back), back)
    back = wwlink.download(conn, MISSION) or []
    sailed = [(m.command, m.x, m.y, m.param1, m.param2, m.param3) for m in back[1:4]]
    sent = [(m.command, m.x, m.y, m.param1, m.param2, m.param3) for m in mission[1:4]]
    check(".plan mission read back: the same tasks", sailed == sent, (sailed, sent))
    hold = list(mission)
    hold[1] = wwlink.item(1, 3, 16, [5, 0, 0, 0, 50.935, -1.396, 0], MISSION)
    ack = wwlink.upload(conn, hold, MISSION)
    check("an item Windward cannot sail is refused INVALID_PARAM1",
          ack is not None and ack.type == mavutil.mavlink.MAV_MISSION_INVALID_PARAM1, ack)


def main():
    with tempfile.TemporaryDirectory() as tmp:
        wwlink.generate_dialect(ROOT, tmp)
        socat, boat_end, gcs_end = wwlink.socat_pair(tmp, 57600)
        boat = wwlink.start_boat(AUTOPILOT, ROOT, [f"serial:{boat_end}:57600"])
        try:
            conn = mavutil.mavlink_connection(gcs_end, baud=57600, source_system=255,
                                              source_component=190)
            done = wwlink.heartbeats(conn)
            wwlink.session_checks(conn, "serial 57600")
            check("the boat answers MISSION_REQUEST_LIST", wwlink.protocol_present(conn))
            wpl_mission(conn, tmp)
            qgc_plan(conn, tmp)
            done.set()
            conn.close()
        finally:
            wwlink.stop(boat)
            wwlink.stop(socat)
    wwlink.summary()


if __name__ == "__main__":
    main()
