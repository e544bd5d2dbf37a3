#!/usr/bin/env python3
"""End-to-end check of Windward's link with a real MAVLink peer: pymavlink.

Drives `autopilot sim --realtime` over UDP on loopback, with the Windward dialect generated
from assets/mavlink/windward.xml by pymavlink's own mavgen:
  1. heartbeat (surface boat, Auto = ArduPilot Rover mode 10);
  2. the parameter protocol: list, set and read back, a refused value answered with the old one;
  3. manual takeover, then an RC override that moves SERVO_OUTPUT_RAW;
  4. back to Auto, a tack command, and the tack events it produces;
  5. with signing on: a station that does not sign hears nothing; an unsigned and a replayed
     command are refused, a signed one obeyed;
  6. pymavlink reads the .tlog the boat wrote of everything it sent and received;
  7. the mission protocol, with pymavlink's mission tools (mavwp): the boat's mission, fence
     and rally lists downloaded, saved and loaded as a QGC WPL 110 file by mavwp, a mark moved,
     uploaded as MAVProxy's `wp load` does, downloaded again and read back identical; a mission
     the boat refuses is answered with its MAV_MISSION_RESULT and a STATUSTEXT naming the item.

Usage: e2e.py AUTOPILOT_BINARY REPO_ROOT.  Prints one line per check, then 'N passed, 0 failed'.
"""
import os
import socket
import struct
import subprocess
import sys
import tempfile
import threading
import time

AUTOPILOT, ROOT = sys.argv[1], sys.argv[2]
os.environ["MAVLINK20"] = "1"

from pymavlink import mavutil  # noqa: E402
from pymavlink import mavwp  # noqa: E402
from pymavlink.generator import mavgen  # noqa: E402

PASSED = []


def check(name, ok, detail=""):
    if not ok:
        print(f"FAIL {name}: {detail}", flush=True)
        print(f"{len(PASSED)} passed, 1 failed", flush=True)
        sys.exit(1)
    PASSED.append(name)
    print(f"ok   {name}", flush=True)


def generate_dialect(out_dir):
    xml = os.path.join(ROOT, "assets", "mavlink", "windward.xml")
    opts = mavgen.Opts(out_dir + "/windward.py", wire_protocol="2.0", language="Python3",
                       validate=False, strict_units=False)
    mavgen.mavgen(opts, [xml])
    sys.path.insert(0, out_dir)
    import windward  # noqa: F401
    mavutil.mavlink = windward
    mavutil.current_dialect = "windward"
    return windward


def free_port():
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port


def read_tlog(path):
    log = mavutil.mavlink_connection(path)
    counts = {}
    while True:
        m = log.recv_match()
        if m is None:
            break
        counts[m.get_type()] = counts.get(m.get_type(), 0) + 1
    check("pymavlink reads the boat's .tlog",
          counts.get("HEARTBEAT", 0) >= 5 and counts.get("WINDWARD_SAILING_STATE", 0) >= 5
          and counts.get("COMMAND_LONG", 0) >= 1 and counts.get("BAD_DATA", 0) == 0, counts)


def start(port, extra=()):
    cmd = [AUTOPILOT, "sim", "--realtime", "--duration", "300",
           "--scenario", "assets/scenarios/medium-flat.toml",
           "--mission", "assets/missions/paper-trial.toml",
           "--link", f"udpin:127.0.0.1:{port}", *extra]
    return subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)


def connect(port):
    conn = mavutil.mavlink_connection(f"udpout:127.0.0.1:{port}", source_system=255,
                                      source_component=190)
    stop = threading.Event()

    def beat():
        while not stop.is_set():
            conn.mav.heartbeat_send(mavutil.mavlink.MAV_TYPE_GCS,
                                    mavutil.mavlink.MAV_AUTOPILOT_INVALID, 0, 0, 0)
            time.sleep(0.5)

    threading.Thread(target=beat, daemon=True).start()
    return conn, stop


def wait(conn, mtype, cond=lambda m: True, timeout=10.0):
    end = time.time() + timeout
    while time.time() < end:
        m = conn.recv_match(type=mtype, blocking=True, timeout=0.5)
        if m is not None and m.get_srcSystem() == 1 and cond(m):
            return m
    return None


def set_mode(conn, mode):
    conn.mav.command_long_send(1, 1, mavutil.mavlink.MAV_CMD_DO_SET_MODE, 0,
                               mavutil.mavlink.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED, mode,
                               0, 0, 0, 0, 0)


def unsigned_session(port):
    conn, stop = connect(port)
    hb = wait(conn, "HEARTBEAT", timeout=15)
    check("heartbeat seen", hb is not None, "no HEARTBEAT from system 1")
    check("surface boat", hb.type == mavutil.mavlink.MAV_TYPE_SURFACE_BOAT, hb)
    check("mode Auto (10)", hb.custom_mode == 10, hb.custom_mode)

    conn.mav.param_request_list_send(1, 1)
    names, count, end = set(), None, time.time() + 15
    while time.time() < end and (count is None or len(names) < count):
        m = wait(conn, "PARAM_VALUE", timeout=2)
        if m is not None:
            names.add(m.param_id)
            count = m.param_count
    check("parameters listed", count is not None and len(names) == count and "TACK_TIMEOUT" in names,
          f"{len(names)} of {count}")
    conn.mav.param_set_send(1, 1, b"TACK_TIMEOUT", 20.0, mavutil.mavlink.MAV_PARAM_TYPE_REAL32)
    m = wait(conn, "PARAM_VALUE", lambda m: m.param_id == "TACK_TIMEOUT")
    check("parameter set", m is not None and abs(m.param_value - 20.0) < 1e-6, m)
    conn.mav.param_request_read_send(1, 1, b"TACK_TIMEOUT", -1)
    m = wait(conn, "PARAM_VALUE", lambda m: m.param_id == "TACK_TIMEOUT")
    check("parameter read back", m is not None and abs(m.param_value - 20.0) < 1e-6, m)
    conn.mav.param_set_send(1, 1, b"TACK_EXPLORE", 5.0, mavutil.mavlink.MAV_PARAM_TYPE_REAL32)
    m = wait(conn, "PARAM_VALUE", lambda m: m.param_id == "TACK_EXPLORE")
    check("invalid value refused, old value sent back",
          m is not None and abs(m.param_value - 0.3) < 1e-6, m)

    set_mode(conn, 0)
    ack = wait(conn, "COMMAND_ACK", lambda m: m.command == mavutil.mavlink.MAV_CMD_DO_SET_MODE)
    check("takeover acknowledged", ack is not None and ack.result == 0, ack)
    hb = wait(conn, "HEARTBEAT", lambda m: m.custom_mode == 0, timeout=5)
    check("autopilot reports Manual", hb is not None)
    moved = None
    end = time.time() + 6
    while time.time() < end and moved is None:
        conn.mav.rc_channels_override_send(1, 1, 2000, 65535, 1200, 65535, 65535, 65535, 65535, 65535)
        m = conn.recv_match(type="SERVO_OUTPUT_RAW", blocking=True, timeout=0.1)
        if m is not None and m.servo1_raw >= 1990:
            moved = m
    check("RC override moves SERVO_OUTPUT_RAW", moved is not None, "rudder never at 2000 us")

    set_mode(conn, 10)
    hb = wait(conn, "HEARTBEAT", lambda m: m.custom_mode == 10, timeout=5)
    check("back in Auto", hb is not None)
    event = None
    end = time.time() + 40
    while time.time() < end and event is None:
        conn.mav.command_long_send(1, 1, 44100, 0, 0, 0, 0, 0, 0, 0, 0)
        m = wait(conn, "WINDWARD_TACK_EVENT", timeout=2)
        if m is not None:
            event = m
    check("tack command produces tack events", event is not None, "no WINDWARD_TACK_EVENT")
    stop.set()
    conn.close()


def signed_session(port, key):
    conn, stop = connect(port)
    # A station that does not sign is no peer of a signing boat: it hears nothing.
    hb = wait(conn, "HEARTBEAT", timeout=4)
    check("unsigned station not a peer", hb is None, hb)
    conn.setup_signing(key, sign_outgoing=True, link_id=1)
    check("signed boat heard once the station signs",
          wait(conn, "HEARTBEAT", timeout=15) is not None)
    conn.mav.signing.sign_outgoing = False
    set_mode(conn, 4)  # unsigned: must be refused
    # Refused means no heartbeat in Hold for a while (buffered older ones would say Auto anyway).
    hb = wait(conn, "HEARTBEAT", lambda m: m.custom_mode == 4, timeout=4)
    check("unsigned command refused", hb is None, hb)
    conn.mav.signing.sign_outgoing = True

    hold = conn.mav.command_long_encode(1, 1, mavutil.mavlink.MAV_CMD_DO_SET_MODE, 0,
                                        mavutil.mavlink.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED, 4,
                                        0, 0, 0, 0, 0)
    hold_bytes = hold.pack(conn.mav)
    conn.write(hold_bytes)
    hb = wait(conn, "HEARTBEAT", lambda m: m.custom_mode == 4, timeout=5)
    check("signed command obeyed", hb is not None)
    set_mode(conn, 10)
    hb = wait(conn, "HEARTBEAT", lambda m: m.custom_mode == 10, timeout=5)
    check("signed return to Auto", hb is not None)
    conn.write(hold_bytes)  # the same signed frame again: a replay
    hb = wait(conn, "HEARTBEAT", lambda m: m.custom_mode == 4, timeout=4)
    check("replayed command refused", hb is None, hb)
    stop.set()
    conn.close()


GLOBAL_FRAMES = (0, 3, 5, 6, 10, 11)  # MAV_FRAME_GLOBAL*: x and y are degrees


def download(conn, mission_type, timeout=15.0):
    """The boat's items of `mission_type`, as a ground station downloads them (None on failure)."""
    conn.mav.mission_request_list_send(1, 1, mission_type)
    count = wait(conn, "MISSION_COUNT", lambda m: m.mission_type == mission_type, timeout=5)
    if count is None:
        return None
    items, end = [], time.time() + timeout
    while len(items) < count.count and time.time() < end:
        conn.mav.mission_request_int_send(1, 1, len(items), mission_type)
        m = wait(conn, "MISSION_ITEM_INT",
                 lambda m: m.seq == len(items) and m.mission_type == mission_type, timeout=1.5)
        if m is not None:
            items.append(m)
    conn.mav.mission_ack_send(1, 1, mavutil.mavlink.MAV_MISSION_ACCEPTED, mission_type)
    return items if len(items) == count.count else None


def to_int(w):
    """A mavwp item (MISSION_ITEM, degrees) as a MISSION_ITEM_INT, as MAVProxy sends it."""
    scale = 1e7 if w.frame in GLOBAL_FRAMES else 1
    return mavutil.mavlink.MAVLink_mission_item_int_message(
        1, 1, w.seq, w.frame, w.command, w.current, w.autocontinue, w.param1, w.param2,
        w.param3, w.param4, int(round(w.x * scale)), int(round(w.y * scale)), w.z,
        w.mission_type)


def upload(conn, loader, timeout=20.0):
    """Uploads mavwp's items as MAVProxy's `wp load` does: the boat's MISSION_ACK (or None)
    and the texts it said meanwhile."""
    conn.mav.mission_count_send(1, 1, loader.count(), mavutil.mavlink.MAV_MISSION_TYPE_MISSION)
    said, end = "", time.time() + timeout
    while time.time() < end:
        m = conn.recv_match(type=["MISSION_REQUEST_INT", "MISSION_REQUEST", "MISSION_ACK",
                                  "STATUSTEXT"], blocking=True, timeout=0.5)
        if m is None or m.get_srcSystem() != 1:
            continue
        if m.get_type() == "STATUSTEXT":
            said += m.text
        elif m.get_type() == "MISSION_ACK":
            return m, said
        else:
            conn.mav.send(to_int(loader.wp(m.seq)))
    return None, said


def same(a, b):
    """Two items the same as the wire carries them, field by field (floats as float32, a NaN
    param equal to a NaN)."""
    def f32(v):
        return struct.unpack("<f", struct.pack("<f", v))[0] if isinstance(v, float) else v

    def eq(x, y):
        x, y = f32(x), f32(y)
        return x == y or (x != x and y != y)
    fields = ("seq", "frame", "command", "current", "autocontinue", "param1", "param2",
              "param3", "param4", "x", "y", "z", "mission_type")
    return all(eq(getattr(a, f), getattr(b, f)) for f in fields)


def mission_session(port, tmp):
    conn, stop = connect(port)
    check("boat heard for the mission protocol", wait(conn, "HEARTBEAT", timeout=15) is not None)
    items = download(conn, mavutil.mavlink.MAV_MISSION_TYPE_MISSION)
    check("wp list: the mission downloaded", items is not None and len(items) >= 3, items)
    current = wait(conn, "MISSION_CURRENT", timeout=5)
    check("MISSION_CURRENT counts the items downloaded",
          current is not None and current.total == len(items), current)
    for t, name in ((mavutil.mavlink.MAV_MISSION_TYPE_FENCE, "fence"),
                    (mavutil.mavlink.MAV_MISSION_TYPE_RALLY, "rally")):
        check(f"{name} list answered", download(conn, t) == [], t)

    # Saved and loaded by mavwp as a QGC WPL 110 file, mark B moved about 10 m east.
    loader = mavwp.MAVWPLoader(target_system=1, target_component=1)
    for m in items:
        scale = 1e-7 if m.frame in GLOBAL_FRAMES else 1
        loader.add(mavutil.mavlink.MAVLink_mission_item_message(
            1, 1, m.seq, m.frame, m.command, m.current, m.autocontinue, m.param1, m.param2,
            m.param3, m.param4, m.x * scale, m.y * scale, m.z, m.mission_type))
    path = os.path.join(tmp, "mission.waypoints")
    loader.save(path)
    loaded = mavwp.MAVWPLoader(target_system=1, target_component=1)
    check("mavwp loads the saved mission", loaded.load(path) == len(items), loaded.count())
    waypoints = [w for w in loaded.wpoints if w.command == mavutil.mavlink.MAV_CMD_NAV_WAYPOINT]
    waypoints[2].y += 0.000142
    ack, _ = upload(conn, loaded)
    check("wp load: uploaded and accepted",
          ack is not None and ack.type == mavutil.mavlink.MAV_MISSION_ACCEPTED, ack)
    back = download(conn, mavutil.mavlink.MAV_MISSION_TYPE_MISSION)
    sent = [to_int(w) for w in loaded.wpoints]
    check("read back identical", back is not None and len(back) == len(sent)
          and all(same(a, b) for a, b in zip(back, sent)),
          [(str(a), str(b)) for a, b in zip(back or [], sent) if not same(a, b)][:2])

    # An acceptance radius of 5 km on item 1: refused with INVALID_PARAM2, the item named.
    loaded.wp(1).param2 = 5000.0
    ack, said = upload(conn, loaded)
    check("refused mission: its code", ack is not None
          and ack.type == mavutil.mavlink.MAV_MISSION_INVALID_PARAM2, ack)
    check("refused mission: the item named", "MISSION item 1" in said, said)
    after = download(conn, mavutil.mavlink.MAV_MISSION_TYPE_MISSION)
    check("refused mission: the accepted one still in force", after is not None
          and all(same(a, b) for a, b in zip(after, sent)), after)
    stop.set()
    conn.close()


def main():
    with tempfile.TemporaryDirectory() as tmp:
        generate_dialect(tmp)
        port = free_port()
        tlog = os.path.join(tmp, "flight.tlog")
        p = start(port, ["--tlog", tlog])
        try:
            unsigned_session(port)
        finally:
            p.terminate()
            p.wait(timeout=10)
        read_tlog(tlog)
        port = free_port()
        p = start(port)
        try:
            mission_session(port, tmp)
        finally:
            p.terminate()
            p.wait(timeout=10)
        key = os.urandom(32)
        key_path = os.path.join(tmp, "signing.key")
        fd = os.open(key_path, os.O_WRONLY | os.O_CREAT, 0o600)
        os.write(fd, key)
        os.close(fd)
        port = free_port()
        p = start(port, ["--signing-key", key_path])
        try:
            signed_session(port, key)
        finally:
            p.terminate()
            p.wait(timeout=10)
    print(f"{len(PASSED)} passed, 0 failed", flush=True)


if __name__ == "__main__":
    main()
