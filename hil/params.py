"""A small parameter table for the SITL vehicle, enough for a ground station.

Ground stations download the whole list on connect and refuse to call a link healthy
until PARAM_VALUE messages arrive with consistent ``param_count``/``param_index``. The
vehicle exposes a few read-only facts about the simulation and its tunables: the AoA
it holds when no attitude target is in force and ArduPlane's attitude limits
(:mod:`thermalsoar.hil.limits`). A PARAM_SET on a read-only or out-of-range value is
answered, as ArduPilot does, with the unchanged value, and with a PARAM_ERROR saying why
for clients that read it; :func:`answer` does the PARAM_* exchange for the vehicle.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from thermalsoar.hil.mav import mavlink

_ID_LEN = 16


@dataclass
class Param:
    """One parameter; all are REAL32 on the wire."""

    name: str
    value: float
    writable: bool = False
    low: float = -math.inf
    high: float = math.inf

    def __post_init__(self) -> None:
        if not self.name or len(self.name) > _ID_LEN or not self.name.isascii():
            raise ValueError(f"parameter names are 1..16 ASCII characters, got {self.name!r}")


class ParamTable:
    """Ordered parameters with the PARAM_* request handling of a MAVLink vehicle."""

    def __init__(self, params: list[Param]) -> None:
        self._params = list(params)
        self._index = {p.name: i for i, p in enumerate(self._params)}
        if len(self._index) != len(self._params):
            raise ValueError("parameter names must be unique")

    def __len__(self) -> int:
        return len(self._params)

    def __getitem__(self, name: str) -> float:
        return self._params[self._index[name]].value

    def names(self) -> list[str]:
        return [p.name for p in self._params]

    def value_message(self, mav: Any, index: int) -> Any:
        p = self._params[index]
        return mav.param_value_encode(
            p.name.encode("ascii"), float(p.value), mavlink.MAV_PARAM_TYPE_REAL32, len(self._params), index
        )

    def all_messages(self, mav: Any) -> list[Any]:
        """PARAM_REQUEST_LIST: every parameter, in index order."""
        return [self.value_message(mav, i) for i in range(len(self._params))]

    def read(self, mav: Any, param_id: str, param_index: int) -> Any | None:
        """PARAM_REQUEST_READ: by index when it is >= 0, else by name; None if unknown."""
        if param_index >= 0:
            return self.value_message(mav, param_index) if param_index < len(self._params) else None
        i = self._index.get(_clean(param_id))
        return self.value_message(mav, i) if i is not None else None

    def set(self, mav: Any, param_id: str, value: float) -> tuple[Any | None, int]:
        """PARAM_SET: change a writable parameter within range.

        Returns the PARAM_VALUE to answer with (the new value, or the unchanged one as
        ArduPilot answers a refused set; None for an unknown name, which ArduPilot
        ignores) and a MAV_PARAM_ERROR code for a PARAM_ERROR (NO_ERROR when applied).
        """
        i = self._index.get(_clean(param_id))
        if i is None:
            return None, mavlink.MAV_PARAM_ERROR_DOES_NOT_EXIST
        p = self._params[i]
        if not p.writable:
            error = mavlink.MAV_PARAM_ERROR_READ_ONLY
        elif not (math.isfinite(value) and p.low <= value <= p.high):
            error = mavlink.MAV_PARAM_ERROR_VALUE_OUT_OF_RANGE
        else:
            p.value = float(value)
            error = mavlink.MAV_PARAM_ERROR_NO_ERROR
        return self.value_message(mav, i), error

    def index_of(self, param_id: str) -> int:
        """Index of a parameter by name, -1 if unknown."""
        return self._index.get(_clean(param_id), -1)


PARAM_MESSAGES = ("PARAM_REQUEST_LIST", "PARAM_REQUEST_READ", "PARAM_SET")


def answer(table: ParamTable, mav: Any, msg: Any) -> bool:
    """Answer one PARAM_* request from ``msg``'s sender; True when a value was changed.

    A read of an unknown name or index gets a PARAM_ERROR at once (ArduPilot stays
    silent; the error spares a client its retries)."""
    name = msg.get_type()
    if name == "PARAM_REQUEST_LIST":
        for m in table.all_messages(mav):
            mav.send(m)
    elif name == "PARAM_REQUEST_READ":
        index = int(msg.param_index)
        reply = table.read(mav, msg.param_id, index)
        if reply is not None:
            mav.send(reply)
        else:
            _error(mav, msg, index, mavlink.MAV_PARAM_ERROR_DOES_NOT_EXIST)
    elif name == "PARAM_SET":
        reply, error = table.set(mav, msg.param_id, float(msg.param_value))
        if reply is not None:
            mav.send(reply)
        if error != mavlink.MAV_PARAM_ERROR_NO_ERROR:
            _error(mav, msg, table.index_of(msg.param_id), error)
        return error == mavlink.MAV_PARAM_ERROR_NO_ERROR
    return False


def _error(mav: Any, msg: Any, index: int, error: int) -> None:
    name = msg.param_id.encode("ascii") if isinstance(msg.param_id, str) else bytes(msg.param_id)
    mav.param_error_send(msg.get_srcSystem(), msg.get_srcComponent(), name, index, error)


def _clean(param_id: Any) -> str:
    if isinstance(param_id, (bytes, bytearray)):
        param_id = param_id.decode("ascii", errors="replace")
    return str(param_id).split("\x00", 1)[0].strip()
