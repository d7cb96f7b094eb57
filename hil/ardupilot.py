"""ArduPlane conventions the bridge and the SITL vehicle must agree on.

Pure Python (no pymavlink): flight-mode numbers, the Euler/quaternion convention of
SET_ATTITUDE_TARGET, how ArduPlane reads that message's ``type_mask`` in GUIDED, and
the direction convention of its WIND message.
Keeping them in one place means the bridge (which writes the message) and the SITL
vehicle (which reads it the way ArduPlane does) cannot drift apart.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from thermalsoar.envs.units import deg_to_rad, rad_to_deg

#: ArduPlane custom_mode numbers (Mode::Number in ArduPlane/mode.h).
MANUAL = 0
CIRCLE = 1
FBWA = 5
GUIDED = 15
MODE_NAMES: dict[int, str] = {MANUAL: "MANUAL", CIRCLE: "CIRCLE", FBWA: "FBWA", GUIDED: "GUIDED"}
MODE_NUMBERS: dict[str, int] = {name: number for number, name in MODE_NAMES.items()}

#: ArduPlane drops each externally forced axis this long after its last message.
GUIDED_AXIS_TIMEOUT_S = 3.0

#: The bridge's type_mask: roll and pitch forced, yaw and throttle left to ArduPlane.
#: ArduPlane takes the Euler roll and pitch from the quaternion whenever their axis is
#: forced; with the attitude bit (7) clear it forces *all* three angles, and a forced yaw
#: is not a heading but a rudder deflection (the quaternion's yaw in centidegrees, +-45
#: deg = full rudder) that replaces its turn coordination. So the attitude bit is set
#: and the roll- and pitch-rate bits (0, 1) left clear as per-axis selectors; yaw rate
#: (bit 2) and throttle (bit 6) are ignored: 0xC4.
ROLL_PITCH_TYPE_MASK = 0xC4

_IGNORE_ROLL_RATE = 0x01
_IGNORE_PITCH_RATE = 0x02
_IGNORE_YAW_RATE = 0x04
_IGNORE_THROTTLE = 0x40
_IGNORE_ATTITUDE = 0x80


def mode_name(custom_mode: int) -> str:
    """Human-readable ArduPlane mode, e.g. 'GUIDED' or 'MODE_7' for unknown numbers."""
    return MODE_NAMES.get(int(custom_mode), f"MODE_{int(custom_mode)}")


@dataclass(frozen=True)
class ForcedAxes:
    """Which parts of a SET_ATTITUDE_TARGET ArduPlane takes over in GUIDED."""

    roll: bool
    pitch: bool
    yaw: bool
    throttle: bool


def attitude_target_axes(type_mask: int) -> ForcedAxes:
    """ArduPlane's reading of SET_ATTITUDE_TARGET.type_mask (ArduPlane GCS_Mavlink.cpp).

    ArduPlane inverts the mask and keeps the attitude bit together with the three
    body-rate bits. An axis is forced when the inverted mask has that axis's rate bit
    *or* the attitude bit set, or when only the attitude bit is set. So with the
    attitude in use every angle is taken from the quaternion; with the attitude bit
    set (ignored) the rate bits act as per-axis selectors. Throttle is taken unless
    its ignore bit is set.
    """
    inverted = (~int(type_mask)) & 0xFF
    mask = inverted & (_IGNORE_ATTITUDE | _IGNORE_ROLL_RATE | _IGNORE_PITCH_RATE | _IGNORE_YAW_RATE)
    only_attitude = mask == _IGNORE_ATTITUDE
    return ForcedAxes(
        roll=bool(mask & (_IGNORE_ATTITUDE | _IGNORE_ROLL_RATE)) or only_attitude,
        pitch=bool(mask & (_IGNORE_ATTITUDE | _IGNORE_PITCH_RATE)) or only_attitude,
        yaw=bool(mask & (_IGNORE_ATTITUDE | _IGNORE_YAW_RATE)) or only_attitude,
        throttle=bool(inverted & _IGNORE_THROTTLE),
    )


def euler_to_quaternion(roll_rad: float, pitch_rad: float, yaw_rad: float) -> tuple[float, float, float, float]:
    """Aerospace ZYX Euler angles to a (w, x, y, z) quaternion, as MAVLink expects."""
    cr, sr = math.cos(0.5 * roll_rad), math.sin(0.5 * roll_rad)
    cp, sp = math.cos(0.5 * pitch_rad), math.sin(0.5 * pitch_rad)
    cy, sy = math.cos(0.5 * yaw_rad), math.sin(0.5 * yaw_rad)
    return (
        cr * cp * cy + sr * sp * sy,
        sr * cp * cy - cr * sp * sy,
        cr * sp * cy + sr * cp * sy,
        cr * cp * sy - sr * sp * cy,
    )


def quaternion_to_euler(q: tuple[float, float, float, float] | list[float]) -> tuple[float, float, float]:
    """(w, x, y, z) quaternion to ZYX (roll, pitch, yaw), radians; normalises first."""
    w, x, y, z = (float(c) for c in q)
    norm = math.sqrt(w * w + x * x + y * y + z * z)
    if not math.isfinite(norm) or norm < 1e-9:
        raise ValueError(f"quaternion must be finite and non-zero, got {list(q)}")
    w, x, y, z = w / norm, x / norm, y / norm, z / norm
    roll = math.atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y))
    pitch = math.asin(max(-1.0, min(1.0, 2.0 * (w * y - z * x))))
    yaw = math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
    return roll, pitch, yaw


def wind_from_direction_deg(wind_north_mps: float, wind_east_mps: float) -> float:
    """Direction the wind blows FROM, degrees in [0, 360) (ArduPilot's WIND.direction)."""
    return rad_to_deg(math.atan2(-wind_east_mps, -wind_north_mps)) % 360.0


def wind_ne_from_direction(direction_deg: float, speed_mps: float) -> tuple[float, float]:
    """Inverse of :func:`wind_from_direction_deg`: (north, east) velocity of the air."""
    d = deg_to_rad(direction_deg)
    return -speed_mps * math.cos(d), -speed_mps * math.sin(d)
