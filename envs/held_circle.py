"""The best climb of a circle held over the ground around a thermal that stands still.

v_opt (:func:`~thermalsoar.envs.metrics.best_circle`) is the best steady circle in air
that rises at w(r, z): in a thermal that drifts with the wind every u gives the same
figure. Where the thermal's core stands still over the ground while the air blows
through it (the "mountain" drift of the windy-plume scenario, a ground-anchored
column), a glider that is to stay in the updraft must fly a circle over the ground, and
that costs: upwind it crawls over the ground and downwind it races, so it banks harder
on the downwind side to turn the same ground circle, and a harder bank sinks faster.
This module computes the best such circle, the scenario's own bound (issue "Which of the
paper's principles are physical", item 3).

The glider flies a ground circle of radius R centred on the core at constant airspeed V
in a uniform horizontal wind W = (u, 0) at that height (quasi-steady: the flight path
angle is small, as in a thermalling circle). At ground bearing psi the track direction
is t(psi); the ground speed V_g solves |V_g t - W| = V,
``V_g = t.W + sqrt((t.W)^2 - u^2 + V^2)`` (so V > u). The air frame moves at W without
accelerating, so the glider's acceleration there equals its ground acceleration,
``a = dV_g/dt t + V_g^2 / R n`` (n towards the centre), which stays perpendicular to the
air velocity because |V_g t - W| is constant; the lift holds it and the weight across
the path, ``L / m = sqrt(|a|^2 + (g cos gamma)^2)``, ``tan(sigma) = |a| / (g cos gamma)``,
``C_L = 2 L / (rho S V^2)`` (the AoA from the linear lift curve), and the drag is the
weight's component along the path, ``sin(gamma) = (L / m) (C_D / C_L) / g``, the sink
``V sin(gamma)``, with the horizontal air speed ``V cos(gamma)`` (a fixed point in gamma).
The climb averaged over time (``dt = R dpsi / V_g``) is ``w(R, z)`` minus the mean sink;
R and V are optimised within the bank and AoA limits. At u = 0 this is the steady circle
of v_opt (tested).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from thermalsoar.envs.aero import G_MPS2, RHO_KGPM3, GliderParams, glider_preset
from thermalsoar.envs.atmosphere import Atmosphere, ThermalConfig
from thermalsoar.envs.errors import ConfigError

_PSI = np.linspace(0.0, 2.0 * math.pi, 145)[:-1]  # ground bearings around the circle, every 2.5 deg


@dataclass(frozen=True)
class HeldCircle:
    """The best ground-held circle: its climb and how it is flown."""

    wind_mps: float  # the wind at the circle's height
    climb_mps: float  # mean climb over the circle (time-weighted)
    drift_mps: float  # how fast the circle moves downwind, following a leaning core as it climbs
    radius_m: float
    airspeed_mps: float
    max_bank_rad: float  # on the downwind side
    min_bank_rad: float  # on the upwind side
    max_alpha_rad: float


def circle_climb(
    glider: GliderParams,
    updraft_mps: np.ndarray,
    wind_mps: float,
    radius_m: np.ndarray,
    airspeed_mps: np.ndarray,
    bank_limit_rad: float,
    alpha_limit_rad: float,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(mean climb, largest and smallest bank, largest AoA) of ground circles of the given
    radii and airspeeds (broadcast arrays) in updrafts ``updraft_mps`` (of each radius);
    NaN where the circle cannot be flown (airspeed not above the wind, a bank or AoA
    beyond its limit)."""
    r = np.asarray(radius_m, float)[..., None]
    v = np.asarray(airspeed_mps, float)[..., None]
    u = abs(float(wind_mps))
    along = -np.sin(_PSI) * u  # t . W for a counter-clockwise circle, t = (-sin psi, cos psi)
    cl0, _, _ = glider.coefficients(0.0)
    q_s_per_m = 0.5 * RHO_KGPM3 * glider.wing_area_m2 / glider.mass_kg * v * v
    sin_g = np.zeros(np.broadcast_shapes(r.shape, v.shape, _PSI.shape))
    with np.errstate(invalid="ignore", divide="ignore"):
        change = np.ones_like(sin_g)
        for _ in range(8):  # the flight path's sink angle, to a fixed point (it moves |a| by cos gamma)
            cos_g = np.sqrt(1.0 - sin_g * sin_g)
            vh = v * cos_g  # the horizontal air speed
            vg = along + np.sqrt(along * along - u * u + vh * vh)
            acc = np.hypot(np.gradient(vg, _PSI, axis=-1) * vg / r, vg * vg / r)
            lift = np.hypot(acc, G_MPS2 * cos_g)  # per unit mass: holds the turn and the weight across the path
            bank = np.arctan2(acc, G_MPS2 * cos_g)
            cl = lift / q_s_per_m
            alpha = (cl - cl0) / glider.cl_alpha_per_rad
            _, cd, _ = glider.coefficients(alpha)
            new = np.minimum(lift * cd / cl / G_MPS2, 0.99)  # drag = weight's component along the path
            change, sin_g = np.abs(new - sin_g), new
        sink = v * sin_g
        dt = r / vg
        mean_sink = (sink * dt).sum(axis=-1) / dt.sum(axis=-1)
    climb = np.asarray(updraft_mps, float) - mean_sink
    # a glide, not a dive: the fixed point found and the path under 30 deg everywhere
    steady = (change.max(axis=-1) < 1e-6) & (sin_g.max(axis=-1) < 0.5)
    ok = (
        (v[..., 0] > u + 0.1)
        & (bank.max(axis=-1) <= bank_limit_rad)
        & (alpha.max(axis=-1) <= alpha_limit_rad)
        & np.isfinite(climb)
        & steady
    )
    nan = np.full(climb.shape, np.nan)
    return (
        np.where(ok, climb, nan),
        np.where(ok, bank.max(axis=-1), nan),
        np.where(ok, bank.min(axis=-1), nan),
        np.where(ok, alpha.max(axis=-1), nan),
    )


def best_held_circle(
    glider: GliderParams,
    thermal: ThermalConfig,
    wind_mps: float,
    height_m: float = 500.0,
    bank_limit_rad: float = math.radians(50.0),
    alpha_limit_rad: float = math.radians(30.0),
    lean_m_per_m: float = 0.0,
) -> HeldCircle:
    """The best circle held over the ground around the core at ``height_m`` with the wind
    ``wind_mps`` at that height (the wind the scenario's profile gives there).

    A core that leans (``lean_m_per_m`` downwind per metre of height, the scenario's
    "mountain" slope) moves downwind under a climbing glider at ``lean * climb``; the
    circle follows it, which in the circle's own (steadily moving) frame is a wind of
    ``u - lean * climb``: solved to a fixed point in the climb.
    """
    if not (math.isfinite(wind_mps) and abs(wind_mps) <= 30.0):
        raise ConfigError(f"wind_mps must be a finite wind speed within 30 m/s, got {wind_mps}")
    if not (math.isfinite(lean_m_per_m) and 0.0 <= lean_m_per_m <= 100.0):
        raise ConfigError(f"lean_m_per_m must be in [0, 100], got {lean_m_per_m}")
    u = abs(float(wind_mps))
    drift = 0.0
    for _ in range(10):
        held = _best_fixed(glider, thermal, u - drift, height_m, bank_limit_rad, alpha_limit_rad)
        new = lean_m_per_m * max(held.climb_mps, 0.0)
        if abs(new - drift) < 1e-4:
            break
        drift = new  # converges at once: the climb changes by millimetres per second with the wind
    return HeldCircle(
        u,
        held.climb_mps,
        drift,
        held.radius_m,
        held.airspeed_mps,
        held.max_bank_rad,
        held.min_bank_rad,
        held.max_alpha_rad,
    )


def _best_fixed(
    glider: GliderParams,
    thermal: ThermalConfig,
    wind_mps: float,
    height_m: float,
    bank_limit_rad: float,
    alpha_limit_rad: float,
) -> HeldCircle:
    """The best circle fixed in a frame in which the wind is ``wind_mps`` (either sign)."""
    atm = Atmosphere(thermal, 0.0)
    u = abs(float(wind_mps))
    r_lo, r_hi, v_lo, v_hi = 5.0, 250.0, u + 0.2, 45.0
    best = None
    for _ in range(5):  # a grid, then four refinements around its best
        radii = np.linspace(r_lo, r_hi, 41)[:, None]
        speeds = np.linspace(v_lo, v_hi, 41)[None, :]
        climbs, _, _, _ = circle_climb(
            glider, atm.updraft_mps(radii, height_m), u, radii, speeds, bank_limit_rad, alpha_limit_rad
        )
        if not np.isfinite(climbs).any():
            break
        i, j = np.unravel_index(np.nanargmax(climbs), climbs.shape)
        best = float(radii[i, 0]), float(speeds[0, j])
        dr, dv = (r_hi - r_lo) / 10.0, (v_hi - v_lo) / 10.0
        r_lo, r_hi = max(best[0] - dr, 5.0), min(best[0] + dr, 250.0)
        v_lo, v_hi = max(best[1] - dv, u + 0.2), min(best[1] + dv, 45.0)
    if best is None:
        raise ConfigError(f"no ground-held circle can be flown in {u:g} m/s of wind within the bank and AoA limits")
    radius, speed = best
    climb, hi, lo, alpha = (
        float(x)
        for x in circle_climb(
            glider,
            atm.updraft_mps(radius, height_m),
            u,
            np.array(radius),
            np.array(speed),
            bank_limit_rad,
            alpha_limit_rad,
        )
    )
    return HeldCircle(u, climb, 0.0, radius, speed, hi, lo, alpha)


def scenario_bounds(config: Any, winds_mps: Sequence[float], height_m: float | None = None) -> list[HeldCircle]:
    """The held-circle bound of an env config's glider and thermal at each u (the wind at
    the reference height; the profile gives it at ``height_m``, default the start height),
    with the lean the thermal has in that wind."""
    glider = glider_preset(config.glider)
    thermal = config.thermal()
    limits = config.action_limits()
    height = config.start_height_m if height_m is None else float(height_m)
    out = []
    for u in winds_mps:
        atm = Atmosphere(thermal, float(u))
        u_here = float(atm.wind_at_height_mps(height, 0.0))
        out.append(
            best_held_circle(glider, thermal, u_here, height, limits.bank_limit_rad, limits.alpha_limit_rad, atm.lean)
        )
    return out
