"""The one place pymavlink is set up: MAVLink 2, ArduPilot dialect, raw tlog writing.

MAVLink 2 is required because AOA_SSA (id 11020) does not fit a MAVLink 1 frame;
pymavlink picks the wire version from the MAVLINK20 environment variable when the
dialect is loaded, so it is set here, before anything else imports mavutil.
"""

from __future__ import annotations

import os
import struct
import time
from pathlib import Path
from typing import Any

from thermalsoar.envs.errors import ConfigError

os.environ.setdefault("MAVLINK20", "1")

from pymavlink import mavutil  # must follow the MAVLINK20 switch

mavutil.set_dialect("ardupilotmega")
mavlink: Any = mavutil.mavlink

#: URL schemes the bridge and the vehicle accept (as pymavlink spells them).
URL_SCHEMES = ("udpin:", "udpout:", "udp:", "tcp:", "tcpin:", "serial:", "/dev/", "COM")
_MAX_MESSAGES_PER_DRAIN = 2000


def open_connection(url: str, source_system: int, source_component: int) -> Any:
    """Open a pymavlink connection; 'serial:/dev/ttyX:57600' is accepted as well.

    A malformed URL, bad ids or an endpoint that cannot be opened (unknown host, port
    in use) raise :class:`ConfigError` naming the URL, so the command lines print one
    line instead of a traceback.
    """
    if not isinstance(url, str) or not url.startswith(URL_SCHEMES):
        raise ConfigError(
            f"connection must look like udpin:HOST:PORT, udpout:HOST:PORT, tcp:HOST:PORT, "
            f"tcpin:HOST:PORT or serial:DEVICE[:BAUD], got {url!r}"
        )
    if not (1 <= source_system <= 255 and 0 <= source_component <= 255):
        raise ConfigError(f"source system/component must be 1..255 / 0..255, got {source_system}/{source_component}")
    if url.startswith(("udpin:", "udpout:", "udp:", "tcp:", "tcpin:")):
        port = url.rsplit(":", 1)[-1]
        if url.count(":") < 2 or not port.isdigit() or not 1 <= int(port) <= 65535:
            raise ConfigError(f"connection {url!r} must end in a port number in [1, 65535] (as in udpin:HOST:PORT)")
    baud = 57600
    target = url
    try:
        if url.startswith("serial:"):
            parts = url[len("serial:") :].split(":")
            target = parts[0]
            if len(parts) > 1:
                baud = int(parts[1])
        conn = mavutil.mavlink_connection(
            target,
            baud=baud,
            source_system=source_system,
            source_component=source_component,
            dialect="ardupilotmega",
        )
    except (OSError, ValueError, IndexError) as exc:
        raise ConfigError(f"cannot open MAVLink connection {url!r}: {exc}") from None
    conn.mav.robust_parsing = True
    return conn


def drain(conn: Any, timeout_s: float) -> list[Any]:
    """All complete messages that arrive within ``timeout_s`` (returns after the first batch).

    Malformed bytes are dropped: robust parsing turns them into BAD_DATA, which is
    filtered out, and any parser exception discards the datagram instead of
    propagating into the control loop.
    """
    out: list[Any] = []
    if timeout_s > 0.0:
        conn.select(timeout_s)
    for _ in range(_MAX_MESSAGES_PER_DRAIN):
        try:
            msg = conn.recv_msg()
        except (ConnectionError, ValueError, struct.error, IndexError, KeyError, TypeError):
            continue
        if msg is None:
            break
        if msg.get_type() == "BAD_DATA":
            continue
        out.append(msg)
    return out


class TlogWriter:
    """Writes every message sent and received on a connection in .tlog format.

    A tlog record is an 8-byte big-endian timestamp (microseconds since the Unix epoch)
    followed by the raw MAVLink frame, which is what MAVProxy, Mission Planner and
    ``mavlogdump.py`` read. pymavlink's own ``logfile`` is not used because its UDP
    receive path skips it and it never records outgoing messages.
    """

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._file = open(self.path, "wb")  # noqa: SIM115 - closed in close()
        self.count = 0

    def attach(self, conn: Any) -> None:
        """Record outgoing messages of ``conn`` (incoming ones go through :meth:`write`)."""
        conn.mav.set_send_callback(lambda msg: self.write(msg))

    def write(self, msg: Any) -> None:
        if self._file.closed:
            return
        usec = int(time.time() * 1e6)
        self._file.write(struct.pack(">Q", usec) + bytes(msg.get_msgbuf()))
        self.count += 1

    def close(self) -> None:
        if not self._file.closed:
            self._file.flush()
            self._file.close()
