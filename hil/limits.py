"""ArduPlane's attitude limits: its parameters, and how GUIDED applies them to targets.

ArduPlane clips a GUIDED SET_ATTITUDE_TARGET to its own limits, so a companion that
sends more than they allow flies something else than it asked for: the AoA the wing
meets is not the policy's. Both sides of the project's link use this module: the SITL
vehicle clips as ArduPlane does, the bridge plans its targets so that nothing is left to
clip. What was followed (ArduPilot's source, read for behaviour):

* ``ArduPlane/Parameters.cpp``: ``ROLL_LIMIT_DEG`` (deg, range 0..90),
  ``PTCH_LIM_MAX_DEG`` (deg, 0..90) and ``PTCH_LIM_MIN_DEG`` (deg, -90..0), "in modes with
  stabilized limits". Firmware before the rename (ArduPlane 4.4 and older) has
  ``LIM_ROLL_CD``, ``LIM_PITCH_MAX`` and ``LIM_PITCH_MIN`` in centidegrees (0..9000,
  0..9000, -9000..0) instead (renamed in 4.5: ArduPilot/MissionPlanner pull request
  3345); newer firmware converts them once and no longer has them.
  Here the degree names are read first and the centidegree ones only when a vehicle has
  none of those; both are converted by :mod:`thermalsoar.envs.units` at this edge.
* ``ArduPlane/config.h``: the defaults, ``ROLL_LIMIT_DEG`` 45, ``PITCH_MAX`` 20,
  ``PITCH_MIN`` -25 (degrees).
* ``ArduPlane/ArduPlane.cpp``, ``Plane::ahrs_update``: every loop the limits in force are
  rescaled by the attitude flown *now*: the roll limit by cos(pitch), the pitch minimum
  by |cos(roll)|; the pitch maximum is not scaled.
* ``ArduPlane/mode_guided.cpp``, ``ModeGuided::update``: while an axis is forced (3 s
  after its last SET_ATTITUDE_TARGET) the forced roll is constrained to +-(scaled roll
  limit) and the forced pitch to [scaled pitch minimum, pitch maximum], each loop.

Not modelled: ArduPlane's centidegree integer rounding of targets and limits (at most
0.01 deg) and its stall prevention (``STALL_PREVENTION``, which lowers the roll limit
when the airspeed is too low for the load factor of the bank).

Pure Python (no pymavlink); radians inside, degrees only in the parameter values.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

from thermalsoar.envs.attitude import alpha_for_pitch, attitude_target
from thermalsoar.envs.autopilot_limits import AttitudeLimits as EnvAttitudeLimits
from thermalsoar.envs.units import cdeg_to_rad, rad_to_deg

#: ArduPlane's limit parameters (degrees) and their centidegree names on older firmware
ROLL_LIMIT = "ROLL_LIMIT_DEG"
PITCH_MAX = "PTCH_LIM_MAX_DEG"
PITCH_MIN = "PTCH_LIM_MIN_DEG"
LIMIT_PARAMS = (ROLL_LIMIT, PITCH_MAX, PITCH_MIN)
LEGACY_LIMIT_PARAMS = ("LIM_ROLL_CD", "LIM_PITCH_MAX", "LIM_PITCH_MIN")
#: documented ranges, in each name's own unit
PARAM_RANGES = {
    ROLL_LIMIT: (0.0, 90.0),
    PITCH_MAX: (0.0, 90.0),
    PITCH_MIN: (-90.0, 0.0),
    "LIM_ROLL_CD": (0.0, 9000.0),
    "LIM_PITCH_MAX": (0.0, 9000.0),
    "LIM_PITCH_MIN": (-9000.0, 0.0),
}
_HALF_PI = 0.5 * math.pi


@dataclass(frozen=True)
class AttitudeLimits(EnvAttitudeLimits):
    """The three limits, radians (defaults: ArduPlane's 45, 20 and -25 deg), with the
    vehicle's parameter names: the env's limits (:mod:`thermalsoar.envs.autopilot_limits`,
    where the clipping rule lives) read from and shown as ArduPlane's parameters."""

    @classmethod
    def from_params(cls, values: Mapping[str, float]) -> AttitudeLimits | None:
        """The limits from a vehicle's parameters: the degree names, else the centidegree
        ones of older firmware; None when neither set is complete."""
        if all(n in values for n in LIMIT_PARAMS):
            return cls.from_degrees(*(float(values[n]) for n in LIMIT_PARAMS))
        if all(n in values for n in LEGACY_LIMIT_PARAMS):
            roll, pmax, pmin = (cdeg_to_rad(float(values[n])) for n in LEGACY_LIMIT_PARAMS)
            return cls(roll, pmax, pmin)
        return None

    def describe(self) -> str:
        roll, pmax, pmin = self.degrees()
        return f"{ROLL_LIMIT} {roll:g}, {PITCH_MAX} {pmax:g}, {PITCH_MIN} {pmin:g}"

    def clip_forced(
        self, roll_rad: float | None, pitch_rad: float | None, roll_now_rad: float, pitch_now_rad: float
    ) -> tuple[float | None, float | None]:
        """:meth:`clip` for the axes that are forced (None: not forced, left None)."""
        roll, pitch = self.clip(
            0.0 if roll_rad is None else roll_rad, 0.0 if pitch_rad is None else pitch_rad, roll_now_rad, pitch_now_rad
        )
        return (None if roll_rad is None else roll), (None if pitch_rad is None else pitch)


@dataclass(frozen=True)
class PlannedTarget:
    """An Euler target planned within the vehicle's limits, and what that leaves."""

    roll_rad: float  # sent
    pitch_rad: float  # sent
    wanted_roll_rad: float  # what the commands asked for, before the limits
    wanted_pitch_rad: float
    roll_limit_rad: float  # the roll limit planned to (ArduPlane's, less the margin)
    alpha_min_rad: float  # the AoA range the pitch limits leave at this roll and air path
    alpha_max_rad: float
    roll_now_rad: float = math.nan  # the attitude measured when it was planned
    pitch_now_rad: float = math.nan

    @property
    def roll_clipped(self) -> bool:
        return self.roll_rad != self.wanted_roll_rad

    @property
    def pitch_clipped(self) -> bool:
        return self.pitch_rad != self.wanted_pitch_rad

    @property
    def clipped(self) -> bool:
        return self.roll_clipped or self.pitch_clipped

    def explain(self, bank_rad: float, alpha_rad: float, limits: AttitudeLimits) -> str:
        """The operator's warning for a target the limits changed."""
        d = rad_to_deg
        return (
            f"the policy asks for more than the vehicle's limits ({limits.describe()}): bank {d(bank_rad):.1f} deg, "
            f"AoA {d(alpha_rad):.1f} deg need roll {d(self.wanted_roll_rad):.1f}, pitch {d(self.wanted_pitch_rad):.1f}"
            f" deg; sending roll {d(self.roll_rad):.1f}, pitch {d(self.pitch_rad):.1f} deg, which leaves AoA "
            f"{d(self.alpha_min_rad):.1f}..{d(self.alpha_max_rad):.1f} deg at this bank and flight path (clipped "
            f"decisions are counted, not repeated; raise the limits to fly the policy as trained)"
        )


def plan_target(
    bank_rad: float,
    alpha_rad: float,
    gamma_rad: float,
    bank_axis: str,
    roll_now_rad: float,
    pitch_now_rad: float,
    limits: AttitudeLimits,
    margin_rad: float = 0.0,
) -> PlannedTarget:
    """The Euler target for commanded bank and AoA on air path ``gamma_rad`` (see
    :func:`~thermalsoar.envs.attitude.attitude_target`), within the limits ArduPlane
    applies at the measured attitude, drawn in by ``margin_rad`` so that the attitude
    changing before the target arrives leaves the vehicle nothing to clip.

    The pitch is the one for the AoA at the roll flown now; a pitch limit therefore
    caps the AoA: ``alpha_max_rad`` is the largest AoA the vehicle can still be made to
    fly at this roll and air-relative flight path (``alpha_min_rad`` the smallest)."""
    wanted_roll, wanted_pitch = attitude_target(bank_rad, alpha_rad, gamma_rad, bank_axis, roll_now_rad)
    roll_lim, pmin, pmax = limits.in_force(roll_now_rad, pitch_now_rad)
    roll_lim = max(roll_lim - margin_rad, 0.0)
    pmax = max(pmax - margin_rad, 0.0)
    pmin = min(pmin + margin_rad, 0.0)
    roll = min(max(wanted_roll, -roll_lim), roll_lim)
    pitch = min(max(wanted_pitch, pmin), pmax)
    return PlannedTarget(
        roll_rad=roll,
        pitch_rad=pitch,
        wanted_roll_rad=wanted_roll,
        wanted_pitch_rad=wanted_pitch,
        roll_limit_rad=roll_lim,
        alpha_min_rad=alpha_for_pitch(roll_now_rad, pmin, gamma_rad),
        alpha_max_rad=alpha_for_pitch(roll_now_rad, pmax, gamma_rad),
        roll_now_rad=roll_now_rad,
        pitch_now_rad=pitch_now_rad,
    )
