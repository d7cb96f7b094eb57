"""The SITL vehicle's model of ArduPlane's attitude controller, over any plant.

ArduPlane in GUIDED holds the *Euler* roll and pitch of a SET_ATTITUDE_TARGET with its
elevator and ailerons; the AoA the wing then meets follows from the physics, that is
from where the air-relative velocity points. The plants hold other things: the JSBSim
glider's inner loop holds Euler roll and the aerodynamic AoA, the point-mass model
flies a commanded wind-axis bank and AoA at once. :class:`PlantAttitude` translates
between them, so the vehicle reports true Euler angles and flies Euler targets:

* **Reported attitude** (ATTITUDE, VFR_HUD.heading, GLOBAL_POSITION_INT.hdg): JSBSim's
  Euler roll and pitch, and the yaw (heading of the body x axis) that puts its
  air-relative velocity at the plant's course given its AoA and sideslip; for the point
  mass the Euler angles of its body, built about the air-relative velocity ("air") or
  the ground velocity ("paper", as that model builds its attitude).
* **Pitch hold**: each frame the plant gets the AoA that puts the target Euler pitch on
  the plant's *current true* flight path at the current roll
  (:func:`~thermalsoar.envs.attitude.alpha_for_pitch`), which is what holding a pitch
  attitude does to the AoA; the plant's AoA loop then flies it. The flight path is the
  plant's own air-relative velocity (never the telemetry, and never the climb rate), so
  the vehicle does not undo whatever formula a companion used to pick its pitch.
* **Roll**: JSBSim's loop holds Euler roll itself; the point mass gets the wind-axis
  bank whose body has the target roll.
* **Yaw**: ArduPlane reads a forced yaw as a rudder deflection (the Euler yaw in
  centidegrees, +-4500 = full rudder), not as a heading; here full rudder is modelled as
  :data:`FULL_RUDDER_SIDESLIP_RAD` of sideslip. Unforced, the turn is coordinated.
"""

from __future__ import annotations

import math

from thermalsoar.envs import attitude as att
from thermalsoar.envs.plant import Plant, PlantState

#: sideslip flown at full forced rudder (ArduPlane's forced yaw of 45 deg or more)
FULL_RUDDER_SIDESLIP_RAD = math.radians(10.0)
_FULL_RUDDER_YAW_RAD = math.radians(45.0)


def rudder_sideslip_rad(forced_yaw_rad: float) -> float:
    """Sideslip for a forced yaw read as ArduPlane's rudder command (right rudder, nose
    right of the air path, is negative sideslip)."""
    fraction = max(-1.0, min(1.0, math.remainder(forced_yaw_rad, 2.0 * math.pi) / _FULL_RUDDER_YAW_RAD))
    return -fraction * FULL_RUDDER_SIDESLIP_RAD


class PlantAttitude:
    """Euler attitude of a plant's state, and the plant commands that hold Euler targets.

    Args:
        plant: the flight model; its ``name`` ("jsbsim" or "pointmass") and, for the
            point mass, its ``dynamics`` ("air" or "paper") decide the geometry.
    """

    def __init__(self, plant: Plant) -> None:
        self.body_bank = plant.name == "jsbsim"  # JSBSim's loop holds Euler roll
        self.ground_path = getattr(plant, "dynamics", "air") == "paper"

    # -- the plant's flight path the attitude is built about -------------------------------
    def _path(self, s: PlantState) -> tuple[float, float]:
        """(course, flight-path angle) of the velocity the plant's bank and AoA are about."""
        if self.ground_path:
            return s.ground_course_rad, math.atan2(s.climb_mps, s.ground_speed_mps)
        return s.heading_rad, s.flight_path_rad

    # -- reading -----------------------------------------------------------------------------
    def euler(self, s: PlantState) -> tuple[float, float, float]:
        """Euler (roll, pitch, yaw) of the aircraft, yaw in (-pi, pi]."""
        if self.body_bank:
            return (
                s.bank_rad,
                s.pitch_rad,
                att.yaw_for_course(s.bank_rad, s.pitch_rad, s.alpha_rad, s.beta_rad, s.heading_rad),
            )
        course, gamma = self._path(s)
        return att.euler_from_air_path(course, gamma, s.bank_rad, s.alpha_rad, s.beta_rad)

    def aero_angles(self, s: PlantState) -> tuple[float, float]:
        """(AoA, sideslip) the wing meets, from the body axes and the air-relative velocity."""
        if not self.ground_path:
            return s.alpha_rad, s.beta_rad
        xb, yb, zb = att.body_axes(*self.euler(s))
        va = (s.vel_north_mps - s.wind_north_mps, s.vel_east_mps - s.wind_east_mps, -s.climb_mps - s.wind_down_mps)
        u, v, w = (sum(a * b for a, b in zip(axis, va)) for axis in (xb, yb, zb))
        speed = max(math.sqrt(u * u + v * v + w * w), 1e-9)
        return math.atan2(w, u), math.asin(max(-1.0, min(1.0, v / speed)))

    # -- commanding ----------------------------------------------------------------------------
    def commands(
        self, s: PlantState, roll_rad: float, pitch_rad: float | None, alpha_rad: float, sideslip_rad: float = 0.0
    ) -> tuple[float, float, float]:
        """Plant (bank, AoA, sideslip) that hold Euler roll ``roll_rad`` and Euler pitch
        ``pitch_rad`` (or, with ``pitch_rad`` None, the AoA ``alpha_rad``) from state ``s``."""
        _, gamma = self._path(s)
        if pitch_rad is not None:
            # JSBSim's roll and sideslip lag their targets: the pitch is held at the roll
            # and sideslip it has now (the point mass has its commands at once)
            if self.body_bank:
                alpha_rad = att.alpha_for_pitch(s.bank_rad, pitch_rad, gamma, s.beta_rad)
            else:
                alpha_rad = att.alpha_for_pitch(roll_rad, pitch_rad, gamma, sideslip_rad)
        else:
            pitch_rad = att.pitch_for_alpha(roll_rad, alpha_rad, gamma, sideslip_rad)
        if self.body_bank:
            bank = roll_rad
        else:
            bank = att.air_path(roll_rad, pitch_rad, 0.0, alpha_rad, sideslip_rad).bank_rad
        return bank, alpha_rad, sideslip_rad
