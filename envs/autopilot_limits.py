"""An autopilot's attitude limits, and the bank and AoA a glider flies within them.

ArduPlane holds Euler roll and pitch, and clips every GUIDED target to its limits
(``ROLL_LIMIT_DEG``, ``PTCH_LIM_MAX_DEG``, ``PTCH_LIM_MIN_DEG``: 45, 20 and -25 deg by
default), so the AoA a policy chose is flown only where the pitch it needs is allowed.
The MAVLink bridge plans its targets within the vehicle's limits
(:mod:`thermalsoar.hil.limits`); the env applies the same rule when its config names
limits (``EnvConfig.autopilot_limits_deg``), so that an agent can be trained on what a
stock autopilot lets it fly, and flies the same over MAVLink as in training.

How ArduPlane applies them (``ArduPlane/ArduPlane.cpp``, ``Plane::ahrs_update``, and
``ArduPlane/mode_guided.cpp``, ``ModeGuided::update``; read for behaviour): each loop the
roll limit in force is ``ROLL_LIMIT_DEG * cos(pitch)`` and the pitch minimum
``PTCH_LIM_MIN_DEG * |cos(roll)|`` of the attitude flown at that moment; the pitch
maximum is not scaled; a forced target is constrained to them.

Pure Python on floats (no numpy), shared by the env, the bridge and the SITL vehicle.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from thermalsoar.envs.attitude import alpha_for_pitch, attitude_target, euler_from_air_path
from thermalsoar.envs.errors import ConfigError
from thermalsoar.envs.units import deg_to_rad, rad_to_deg
from thermalsoar.envs.validation import check_number

_HALF_PI = 0.5 * math.pi


@dataclass(frozen=True)
class AttitudeLimits:
    """The three limits, radians (defaults: ArduPlane's 45, 20 and -25 deg)."""

    roll_limit_rad: float = deg_to_rad(45.0)
    pitch_max_rad: float = deg_to_rad(20.0)
    pitch_min_rad: float = deg_to_rad(-25.0)

    def __post_init__(self) -> None:
        check_number("roll_limit_rad", self.roll_limit_rad, 0.0, _HALF_PI)
        check_number("pitch_max_rad", self.pitch_max_rad, 0.0, _HALF_PI)
        check_number("pitch_min_rad", self.pitch_min_rad, -_HALF_PI, 0.0)

    @classmethod
    def from_degrees(cls, roll_limit_deg: float, pitch_max_deg: float, pitch_min_deg: float) -> AttitudeLimits:
        try:
            return cls(deg_to_rad(roll_limit_deg), deg_to_rad(pitch_max_deg), deg_to_rad(pitch_min_deg))
        except ConfigError as exc:  # name the limits, not the field
            given = f"{roll_limit_deg}, {pitch_max_deg}, {pitch_min_deg}"
            raise ConfigError(f"attitude limits (roll, pitch max, pitch min) {given} deg: {exc}") from None

    def degrees(self) -> tuple[float, float, float]:
        return rad_to_deg(self.roll_limit_rad), rad_to_deg(self.pitch_max_rad), rad_to_deg(self.pitch_min_rad)

    def in_force(self, roll_now_rad: float, pitch_now_rad: float) -> tuple[float, float, float]:
        """(roll limit, pitch minimum, pitch maximum) ArduPlane applies at this attitude."""
        return (
            self.roll_limit_rad * math.cos(pitch_now_rad),
            self.pitch_min_rad * abs(math.cos(roll_now_rad)),
            self.pitch_max_rad,
        )

    def clip(self, roll_rad: float, pitch_rad: float, roll_now_rad: float, pitch_now_rad: float) -> tuple[float, float]:
        """The target ArduPlane holds for a forced (roll, pitch) at the attitude flown now."""
        roll_lim, pmin, pmax = self.in_force(roll_now_rad, pitch_now_rad)
        return min(max(roll_rad, -roll_lim), roll_lim), min(max(pitch_rad, pmin), pmax)


def euler_roll(bank_rad: float, alpha_rad: float, gamma_rad: float, bank_axis: str) -> float:
    """The Euler roll of a commanded bank: itself for a "body" bank (JSBSim's attitude
    loop), the roll of the wind-axis bank ``mu`` at this AoA and air path otherwise."""
    if bank_axis == "body":
        return bank_rad
    return euler_from_air_path(0.0, gamma_rad, bank_rad, alpha_rad)[0]


def fly_within(
    limits: AttitudeLimits,
    bank_rad: float,
    alpha_rad: float,
    gamma_rad: float,
    bank_axis: str,
    roll_now_rad: float,
    pitch_now_rad: float,
    alpha_limit_rad: float = _HALF_PI,
) -> tuple[float, float, bool]:
    """The (bank, AoA) an autopilot with these limits flies for the commanded ones, and
    whether the limits changed them.

    The commands become the Euler target the bridge sends (:func:`attitude_target`, the
    pitch for the AoA at the roll flown now, on the air-relative path ``gamma_rad``); the
    target is clipped as ArduPlane clips it at the attitude flown now; a clipped pitch
    flies the AoA :func:`alpha_for_pitch` gives at that roll, and a clipped roll the bank
    with that Euler roll (wind axes, no sideslip: sin(mu) cos(gamma) = sin(phi) cos(theta)).
    The flown AoA stays within +-``alpha_limit_rad`` (the env's own AoA limit): a pitch
    minimum met in a steep dive would otherwise ask for more AoA than the wing may fly.
    """
    roll_w, pitch_w = attitude_target(bank_rad, alpha_rad, gamma_rad, bank_axis, roll_now_rad)
    roll, pitch = limits.clip(roll_w, pitch_w, roll_now_rad, pitch_now_rad)
    if roll == roll_w and pitch == pitch_w:
        return bank_rad, alpha_rad, False
    alpha = alpha_rad
    if pitch != pitch_w:
        alpha = min(max(alpha_for_pitch(roll_now_rad, pitch, gamma_rad), -alpha_limit_rad), alpha_limit_rad)
    bank = bank_rad
    if roll != roll_w:
        if bank_axis == "body":
            bank = roll
        else:
            s = math.sin(roll) * math.cos(pitch) / max(math.cos(gamma_rad), 1e-6)
            bank = math.asin(min(max(s, -1.0), 1.0))
    return bank, alpha, True


def fly_state_within(
    limits: AttitudeLimits,
    bank_axis: str,
    bank_rad: float,
    alpha_rad: float,
    state_bank_rad: float,
    state_alpha_rad: float,
    state_gamma_rad: float,
    state_pitch_rad: float,
    alpha_limit_rad: float = _HALF_PI,
) -> tuple[float, float, bool]:
    """:func:`fly_within` at a plant's state (its bank, AoA, flight path and Euler pitch,
    as PlantState or a row of BatchState holds them): what both envs fly each decision."""
    roll_now = euler_roll(state_bank_rad, state_alpha_rad, state_gamma_rad, bank_axis)
    return fly_within(
        limits, bank_rad, alpha_rad, state_gamma_rad, bank_axis, roll_now, state_pitch_rad, alpha_limit_rad
    )
