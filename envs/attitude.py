"""Attitude geometry: Euler attitude, aerodynamic angles and the air-relative flight path.

ArduPlane holds *Euler* roll and pitch; the policies command bank and angle of attack
(AoA). The two meet through the rotation between the body axes and the wind axes (x
along the air-relative velocity). Everything here is that rotation, done exactly, in
NED with aerospace ZYX Euler angles (roll phi, pitch theta, yaw psi), AoA alpha and
sideslip beta (JSBSim's definitions: tan(alpha) = w/u, sin(beta) = v/V in body axes).

The air-relative velocity in body axes is V (cos a cos b, sin b, sin a cos b); its down
component in NED gives the air-relative flight-path angle gamma_a::

    sin(gamma_a) = cos(b) (sin(theta) cos(a) - cos(theta) cos(phi) sin(a)) - sin(b) sin(phi) cos(theta)

(wings level and b = 0: gamma_a = theta - a). The wind-axis bank mu (the bank of the
point-mass model) is the roll of the wind axes about the velocity, and with b = 0 the
body y axis is the wind y axis, so sin(mu) cos(gamma_a) = sin(phi) cos(theta).

Three solutions of that relation are used:

* :func:`air_path` (the bridge): course, gamma_a and mu of the air-relative velocity from
  the measured attitude (ATTITUDE) and aerodynamic angles (AOA_SSA): no climb rate, so
  an updraft does not enter it.
* :func:`pitch_for_alpha` (the bridge): the Euler pitch that puts the air path gamma_a at
  AoA a for a given Euler roll: with A = cos(b) cos(a), B = cos(b) cos(phi) sin(a) +
  sin(b) sin(phi), theta = atan2(B, A) + asin(sin(gamma_a) / hypot(A, B)).
* :func:`alpha_for_pitch` (the SITL's autopilot model): the AoA an aircraft at Euler
  (phi, theta) meets on the air path gamma_a: with R = hypot(sin(theta), cos(theta) cos(phi))
  and e = atan2(cos(theta) cos(phi), sin(theta)), a = acos((sin(gamma_a) / cos(b) +
  tan(b) sin(phi) cos(theta)) / R) - e (of the two roots +-acos, the one nearer theta - gamma_a).

Pure Python (no pymavlink, no numpy), so the JSBSim plant, the bridge, the SITL and the
tests share it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

Vec = tuple[float, float, float]

#: bank axes a commanded bank can be about: the body's Euler roll (what ArduPlane and
#: JSBSim's attitude loop hold) or the wind axes (the point-mass model's sigma)
BANK_AXES = ("body", "wind")


@dataclass(frozen=True)
class AirPath:
    """The air-relative velocity's direction and the wind-axis bank, radians."""

    course_rad: float  # from north, clockwise, in [0, 2 pi)
    gamma_rad: float  # flight-path angle, positive up
    bank_rad: float  # wind-axis bank mu, positive right wing down


def _clip1(x: float) -> float:
    return -1.0 if x < -1.0 else (1.0 if x > 1.0 else x)


def _comb(a: float, u: Vec, b: float, v: Vec, c: float = 0.0, w: Vec = (0.0, 0.0, 0.0)) -> Vec:
    return (a * u[0] + b * v[0] + c * w[0], a * u[1] + b * v[1] + c * w[1], a * u[2] + b * v[2] + c * w[2])


def body_axes(roll_rad: float, pitch_rad: float, yaw_rad: float) -> tuple[Vec, Vec, Vec]:
    """Body x, y, z axes in NED of a ZYX Euler attitude (the columns of body-to-NED)."""
    cr, sr = math.cos(roll_rad), math.sin(roll_rad)
    cp, sp = math.cos(pitch_rad), math.sin(pitch_rad)
    cy, sy = math.cos(yaw_rad), math.sin(yaw_rad)
    x = (cp * cy, cp * sy, -sp)
    y = (sr * sp * cy - cr * sy, sr * sp * sy + cr * cy, sr * cp)
    z = (cr * sp * cy + sr * sy, cr * sp * sy - sr * cy, cr * cp)
    return x, y, z


def euler_of_axes(x: Vec, y: Vec, z: Vec) -> tuple[float, float, float]:
    """ZYX (roll, pitch, yaw) of body axes given in NED; yaw in (-pi, pi]."""
    return math.atan2(y[2], z[2]), -math.asin(_clip1(x[2])), math.atan2(x[1], x[0])


def air_path(roll_rad: float, pitch_rad: float, yaw_rad: float, alpha_rad: float, beta_rad: float = 0.0) -> AirPath:
    """Course, flight-path angle and wind-axis bank of the air-relative velocity of an
    aircraft at the given Euler attitude and aerodynamic angles."""
    xb, yb, zb = body_axes(roll_rad, pitch_rad, yaw_rad)
    ca, sa, cb, sb = math.cos(alpha_rad), math.sin(alpha_rad), math.cos(beta_rad), math.sin(beta_rad)
    xw = _comb(ca * cb, xb, sb, yb, sa * cb, zb)
    yw = _comb(-ca * sb, xb, cb, yb, -sa * sb, zb)
    zw = _comb(-sa, xb, ca, zb)
    return AirPath(
        course_rad=math.atan2(xw[1], xw[0]) % (2.0 * math.pi),
        gamma_rad=-math.asin(_clip1(xw[2])),
        bank_rad=math.atan2(yw[2], zw[2]),
    )


def euler_from_air_path(
    course_rad: float, gamma_rad: float, bank_rad: float, alpha_rad: float, beta_rad: float = 0.0
) -> tuple[float, float, float]:
    """Euler (roll, pitch, yaw) of an aircraft whose air-relative velocity has the given
    course and flight-path angle, banked by ``bank_rad`` about it (wind-axis bank), at
    the given AoA and sideslip: the inverse of :func:`air_path`."""
    return euler_of_axes(*axes_from_air_path(course_rad, gamma_rad, bank_rad, alpha_rad, beta_rad))


def axes_from_air_path(
    course_rad: float, gamma_rad: float, bank_rad: float, alpha_rad: float, beta_rad: float = 0.0
) -> tuple[Vec, Vec, Vec]:
    """Body x, y, z axes in NED of the aircraft of :func:`euler_from_air_path`."""
    cg, sg = math.cos(gamma_rad), math.sin(gamma_rad)
    cx, sx = math.cos(course_rad), math.sin(course_rad)
    cm, sm = math.cos(bank_rad), math.sin(bank_rad)
    xw = (cg * cx, cg * sx, -sg)
    y0 = (-sx, cx, 0.0)
    z0 = (sg * cx, sg * sx, cg)  # xw cross y0
    yw = _comb(cm, y0, sm, z0)
    zw = _comb(-sm, y0, cm, z0)
    ca, sa, cb, sb = math.cos(alpha_rad), math.sin(alpha_rad), math.cos(beta_rad), math.sin(beta_rad)
    xb = _comb(ca * cb, xw, -ca * sb, yw, -sa, zw)
    yb = _comb(sb, xw, cb, yw)
    zb = _comb(sa * cb, xw, -sa * sb, yw, ca, zw)
    return xb, yb, zb


def pitch_for_alpha(roll_rad: float, alpha_rad: float, gamma_rad: float, beta_rad: float = 0.0) -> float:
    """Euler pitch at which an aircraft at Euler roll ``roll_rad`` meets the air path
    ``gamma_rad`` at AoA ``alpha_rad`` (and sideslip ``beta_rad``); upright branch."""
    cb, sb = math.cos(beta_rad), math.sin(beta_rad)
    a = cb * math.cos(alpha_rad)
    b = cb * math.cos(roll_rad) * math.sin(alpha_rad) + sb * math.sin(roll_rad)
    r = math.hypot(a, b)
    if r < 1e-9:
        return 0.0
    return math.atan2(b, a) + math.asin(_clip1(math.sin(gamma_rad) / r))


def alpha_for_pitch(roll_rad: float, pitch_rad: float, gamma_rad: float, beta_rad: float = 0.0) -> float:
    """AoA of an aircraft at Euler (roll, pitch) on the air path ``gamma_rad`` with
    sideslip ``beta_rad``: the inverse of :func:`pitch_for_alpha` for the AoA."""
    cp, sp = math.cos(pitch_rad), math.sin(pitch_rad)
    cb = max(math.cos(beta_rad), 1e-6)
    c = cp * math.cos(roll_rad)
    r = math.hypot(sp, c)
    if r < 1e-9:  # nose vertical in a knife edge: any AoA fits
        return 0.0
    k = (math.sin(gamma_rad) + math.sin(beta_rad) * math.sin(roll_rad) * cp) / cb
    root, e = math.acos(_clip1(k / r)), math.atan2(c, sp)
    # two roots; the upright one is nearer the wings-level answer pitch - gamma
    guess = pitch_rad - gamma_rad
    return min(
        (math.remainder(root - e, 2.0 * math.pi), math.remainder(-root - e, 2.0 * math.pi)),
        key=lambda x: abs(math.remainder(x - guess, 2.0 * math.pi)),
    )


def yaw_for_course(roll_rad: float, pitch_rad: float, alpha_rad: float, beta_rad: float, course_rad: float) -> float:
    """Euler yaw (heading of the body x axis) of an aircraft at Euler roll and pitch and
    the given aerodynamic angles whose air-relative velocity has course ``course_rad``.

    A rotation about the vertical turns the course and the yaw alike, so the yaw is the
    course less the course the velocity would have at yaw 0; in (-pi, pi]."""
    offset = air_path(roll_rad, pitch_rad, 0.0, alpha_rad, beta_rad).course_rad
    return math.remainder(course_rad - offset, 2.0 * math.pi)


def attitude_target(
    bank_rad: float, alpha_rad: float, gamma_rad: float, bank_axis: str = "body", roll_now_rad: float | None = None
) -> tuple[float, float]:
    """Euler (roll, pitch) that flies the commanded bank at AoA ``alpha_rad`` with no
    sideslip on the air path ``gamma_rad``.

    ``bank_axis`` says what the commanded bank is: "body" (Euler roll, as JSBSim's
    attitude loop and ArduPlane hold it) or "wind" (the wind-axis bank mu of the
    point-mass model, whose body roll follows from the rotation). With ``roll_now_rad``
    (the measured roll) the pitch is the one that gives the AoA at the roll the aircraft
    has now: while it rolls towards the target, a pitch set for the final roll flies
    another AoA (the JSBSim agent over MAVLink: up to 5 deg off, 3 deg with the roll
    flown now); once the roll is reached the two agree."""
    if bank_axis == "body":
        roll = bank_rad
    elif bank_axis == "wind":
        roll = euler_from_air_path(0.0, gamma_rad, bank_rad, alpha_rad)[0]
    else:
        raise ValueError(f"bank_axis must be one of {list(BANK_AXES)}, got {bank_axis!r}")
    return roll, pitch_for_alpha(roll if roll_now_rad is None else roll_now_rad, alpha_rad, gamma_rad)


def body_rates(
    roll_rad: float, pitch_rad: float, roll_dot: float, pitch_dot: float, yaw_dot: float
) -> tuple[float, float, float]:
    """Body rates (p, q, r) from Euler angle rates (what ATTITUDE's *speed fields carry)."""
    cr, sr = math.cos(roll_rad), math.sin(roll_rad)
    cp, sp = math.cos(pitch_rad), math.sin(pitch_rad)
    return (
        roll_dot - yaw_dot * sp,
        pitch_dot * cr + yaw_dot * sr * cp,
        -pitch_dot * sr + yaw_dot * cr * cp,
    )
