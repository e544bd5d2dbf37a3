"""Prints the golden frames of link/tests/golden.rs, computed by pymavlink.

Not run by the tests (pymavlink is not a test dependency); rerun by hand after a dialect change:
    pip install pymavlink
    python3 -m pymavlink.tools.mavgen --lang=Python3 --wire-protocol=2.0 \
        --output=/tmp/wwgen/windward.py assets/mavlink/windward.xml
    PYTHONPATH=/tmp/wwgen python3 link/tests/golden/gen_golden.py
"""
import hashlib

import windward as w
from pymavlink.dialects.v10 import common as v1


class Sink:
    def write(self, b):
        pass


def mav(sysid, compid):
    m = w.MAVLink(Sink(), srcSystem=sysid, srcComponent=compid)
    return m


def show(name, b):
    print(f"pub const {name}: &[u8] = &{list(bytes(b))};")


m = mav(1, 1)
show("HEARTBEAT_V2", m.heartbeat_encode(11, 3, 0x81, 10, 4, 3).pack(m))

m1 = v1.MAVLink(Sink(), srcSystem=1, srcComponent=1)
show("HEARTBEAT_V1", m1.heartbeat_encode(11, 3, 0x81, 10, 4, 3).pack(m1))

m = mav(1, 1)
m.seq = 7
show(
    "SAILING_STATE_V2",
    m.windward_sailing_state_encode(
        123456, 35.5, 4.25, 270.0, 3.5, -12.5, 0.4, 30.0, 0.3, 2, 3, 1, 0, 2
    ).pack(m),
)
show(
    "TACK_EVENT_V2",
    m.windward_tack_event_encode(99000, 9.5, 1, 1, b"TackSheetOut", 1, 1).pack(m),
)
show(
    "PROCEDURE_V2",
    m.windward_procedure_encode(
        0, 4, b"BasicJibe", 19.0, 19.0, [19.0] + [0.0] * 9, 1, 1, 1, 0, 3, 0
    ).pack(m),
)

g = mav(255, 190)
show(
    "RC_OVERRIDE_V2",
    g.rc_channels_override_encode(
        1, 1, 1600, 65535, 1400, 0, 65535, 65535, 65535, 65535, 1700, 65534, 0, 0, 0, 0, 0, 0, 0, 0
    ).pack(g),
)
show("PARAM_SET_V2", g.param_set_encode(1, 1, b"SEL_TIMEOUT", 30.0, 9).pack(g))

key = hashlib.sha256(b"windward sails").digest()
s = mav(255, 190)
s.signing.secret_key = key
s.signing.link_id = 1
s.signing.timestamp = 300_000_000_000
s.signing.sign_outgoing = True
show(
    "SIGNED_TACK_NOW_V2",
    s.command_long_encode(1, 1, w.MAV_CMD_WINDWARD_TACK_NOW, 0, 0, 0, 0, 0, 0, 0, 0).pack(s),
)
show(
    "SIGNED_SET_MODE_V2",
    s.command_long_encode(1, 1, 176, 0, 1, 0, 0, 0, 0, 0, 0).pack(s),
)
show(
    "TACK_EVENT_IN_IRONS_V2",
    mav(1, 1).windward_tack_event_encode(
        41500, 5.2, w.WINDWARD_TACK_EVENT_IN_IRONS, 0, b"BasicTack", 2, 1
    ).pack(m),
)
