"""The point-mass glider's equations of motion (paper Eq. 2), in two formulations.

Both integrate a state ``x = (north, east, height, V, gamma, chi)`` (metres, m/s, rad;
chi is the course from north, clockwise) under the commanded bank sigma, angle of attack
alpha and sideslip beta, with lift L, drag D and side force C from the air-relative
velocity ``V_a = V_ground - W``, ``W = (u(z), 0, w)`` (north, east, up). They differ in
what the state and the attitude are referenced to, and that decides whether the wind
matters.

**"air"**: V, gamma, chi are the air-relative velocity and sigma, alpha act about it,
which is what an aircraft's aerodynamic angles are and what JSBSim's attitude loop
holds. The air accelerates along the path (the updraft changes with r and z, a wind
profile with z), so the equations pick up the apparent force -m dW/dt::

    dV/dt     = -D/m - (g + dw/dt) sin(gamma) - du/dt cos(gamma) cos(chi)
    dgamma/dt = ((L cos(sigma) + C sin(sigma))/m - (g + dw/dt) cos(gamma) + du/dt sin(gamma) cos(chi)) / V
    dchi/dt   = ((L sin(sigma) - C cos(sigma))/m + du/dt sin(chi)) / (V cos(gamma))
    d(n, e, h)/dt = V (cos(gamma) cos(chi), cos(gamma) sin(chi), sin(gamma)) + (u, 0, w)

with (C_L, C_D, C_C) at the commanded (alpha, beta). In a uniform wind with a thermal
that drifts with it, every u is the same flight seen from the moving air: u and theta
carry no information. Only a thermal whose drift differs from the wind at the glider's
height (anchored, leaning, a wind profile) makes them matter.

**"paper"** (the paper's published simulator): V, gamma, chi are the *ground*-relative
velocity and the attitude is built about it. In NED frame rotations the body axes are
``R_z(-beta) R_y(alpha) R_x(sigma) R_y(gamma) R_z(chi)`` (sideslip applied last). The
aerodynamic angles are those of that body against V_a, read back with the same sequence
(``alpha_a = asin(w_b / |V_a|)``, ``beta_a = atan2(v_b, u_b)``, (u_b, v_b, w_b) = V_a in
body axes); D, C = q S C_C(beta_a) and L act along -x, -y, -z of the air-velocity axes
``R_y(alpha_a)^T R_z(-beta_a)^T body``, q = rho |V_a|^2 / 2. Projected onto the
unbanked ground-velocity axes (x along V, y horizontal to the right, z below x in the
vertical plane) the forces per unit mass F give Eq. 2 as::

    dV/dt = F_x - g sin(gamma),   dgamma/dt = -(F_z + g cos(gamma)) / V,
    dchi/dt = F_y / (V cos(gamma)),   d(n, e, h)/dt = V (cos(gamma) cos(chi), cos(gamma) sin(chi), sin(gamma))

with no apparent force (the state is inertial). A tailwind raises the aerodynamic AoA, a
headwind lowers it, an updraft w adds about w cos(sigma) / V_a to it, and a circle at
constant commands is a circle over the ground: it does not stay in a thermal that
drifts with the wind. The paper's wind findings come from this formulation. As in the
published code, dchi/dt has no 1/cos(gamma) (Eq. 2 as printed has one) and the glider
flies on through loops in pitch and near-zero ground speed: only a non-finite state
diverges, and the env ends the episode on a completed loop ("instability") or a ground
speed below the wind speed ("movement_error"), as that code's env does. Unlike that
code, a 1 s step integrates 1 s (its solver span stops 0.01 s short). RK4 at 0.1 s
reproduces the code's flights at tight solver tolerance to under 0.5 m over 120 s
(tests/envs/test_paper_formulation.py has the figures).

Everything here is scalar arithmetic on floats and tuples, compiled by
:mod:`thermalsoar.envs.jit`. The integrators are in :mod:`.pointmass_integrators`, the
loops that fly N gliders with them (stops, gusts, outputs) in :mod:`.pointmass_flight`;
:class:`~thermalsoar.envs.pointmass_batch.PointMassBatch` runs those and the single plant
is a batch of one.
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple

from thermalsoar.envs.aero import G_MPS2, coefficients
from thermalsoar.envs.atmosphere_kernels import field_wind_at, wind_at
from thermalsoar.envs.jit import jit
from thermalsoar.envs.thermal_shape import base_drift

DYNAMICS = ("paper", "air")
PAPER, AIR = 0, 1
MIN_COS_GAMMA = 1e-4
MIN_SPEED_MPS = 0.5  # "air": below this airspeed the course is undefined: the flight model diverged
TWO_PI = 2.0 * math.pi


@jit
def _safe_cos(c):
    if abs(c) < MIN_COS_GAMMA:
        return math.copysign(MIN_COS_GAMMA, c)
    return c


@jit
def air_velocity_body(v, gamma, chi, u, w, cmd):
    """ "paper": the air-relative velocity (u_b, v_b, w_b) in body axes, m/s.
    ``cmd`` = (sigma, alpha, beta, cos/sin of each)."""
    cs, ss, ca, sa, cb, sb = cmd[3], cmd[4], cmd[5], cmd[6], cmd[7], cmd[8]
    cg, sg = math.cos(gamma), math.sin(gamma)
    cc, sc = math.cos(chi), math.sin(chi)
    # V_a in the unbanked ground-velocity axes R_y(gamma) R_z(chi): V_g along x minus the wind
    ax = v - cg * cc * u - sg * w
    ay = sc * u
    az = cg * w - sg * cc * u
    # R_x(sigma), then R_y(alpha), then R_z(-beta)
    ay, az = cs * ay + ss * az, cs * az - ss * ay
    ax, az = ca * ax - sa * az, sa * ax + ca * az
    ax, ay = cb * ax - sb * ay, sb * ax + cb * ay
    return ax, ay, az


@jit
def aerodynamic_angles(ub, vb, wb):
    """(|V_a|, alpha_a, beta_a) from the body-axes air velocity."""
    va = max(math.sqrt(ub * ub + vb * vb + wb * wb), 1e-9)
    return va, math.asin(min(max(wb / va, -1.0), 1.0)), math.atan2(vb, ub)


class GliderAir(NamedTuple):
    """One glider's air as the kernels take it, beside the thermal's record: how the thermal's
    base drifts (thermal_shape.base_drift's arguments: the drift mode's code and speed, and
    the glider's gust schedule) and its field rows (``n_field_rows = 0``: the single thermal)."""

    drift_code: int
    drift_speed_mps: float
    gusty: bool
    gust_period_s: float
    seg_wind_mps: Any  # the wind of each gust segment, m/s (an array row)
    seg_drift_m: Any  # the drift at each segment's start, m
    n_segments: int
    field_rows: Any  # thermal_field rows of the thermals alive over the advance
    n_field_rows: int
    field_size_m: float


@jit
def ambient_wind(th, lean, u_ref, drift, rate, t, atm, n, e, h, air_n, air_e, air_up):
    """wind_at of the single thermal, or field_wind_at of the glider's field rows."""
    if atm.n_field_rows > 0:
        rows, m, size = atm.field_rows, atm.n_field_rows, atm.field_size_m
        return field_wind_at(th, rows, m, size, u_ref, drift, rate, t, n, e, h, air_n, air_e, air_up)
    return wind_at(th, lean, u_ref, drift, rate, n, e, h, air_n, air_e, air_up)


@jit
def derivatives(dyn, x, t, cmd, coef, gp, th, lean, u_ref, atm):
    """d/dt of the state ``x`` (a 6-tuple) at time t under the held commands.

    ``coef`` are (C_L, C_D, C_C) at the commands (used by "air"), ``gp`` the glider's
    kernel parameters, ``th`` the thermal's (atmosphere_kernels.ThermalParams), ``atm``
    the glider's air (:class:`GliderAir`).
    """
    n, e, h, v, gamma, chi = x
    a = atm
    drift, rate = base_drift(
        t, a.drift_code, a.drift_speed_mps, a.gusty, a.gust_period_s, a.seg_wind_mps, a.seg_drift_m, a.n_segments
    )
    cg, sg = math.cos(gamma), math.sin(gamma)
    cc, sc = math.cos(chi), math.sin(chi)
    if dyn == AIR:
        air_n, air_e, air_up = v * cg * cc, v * cg * sc, v * sg
        u, w, du_dt, dw_dt = ambient_wind(th, lean, u_ref, drift, rate, t, atm, n, e, h, air_n, air_e, air_up)
        k = gp[0] * v * v
        lift, drag, side = k * coef[0], k * coef[1], k * coef[2]
        cs, ss = cmd[3], cmd[4]
        g_eff = G_MPS2 + dw_dt
        return (
            air_n + u,
            air_e,
            air_up + w,
            -drag - g_eff * sg - du_dt * cg * cc,
            (lift * cs + side * ss - g_eff * cg + du_dt * sg * cc) / v,
            (lift * ss - side * cs + du_dt * sc) / (v * _safe_cos(cg)),
        )
    u, w, _, _ = ambient_wind(th, lean, u_ref, drift, rate, t, atm, n, e, h, 0.0, 0.0, 0.0)
    ub, vb, wb = air_velocity_body(v, gamma, chi, u, w, cmd)
    va, alpha_a, beta_a = aerodynamic_angles(ub, vb, wb)
    cl, cd, cc_side = coefficients(gp, alpha_a, beta_a)
    k = gp[0] * va * va
    fx, fy, fz = -k * cd, -k * cc_side, -k * cl  # per unit mass, air-velocity axes
    # to body axes: R_z(-beta_a) R_y(alpha_a), the sines and cosines straight from the
    # velocity components (alpha_a = asin(w_b / V_a), beta_a = atan2(v_b, u_b))
    horiz = math.sqrt(ub * ub + vb * vb)
    caa, saa = horiz / va, wb / va
    if horiz > 0.0:
        cba, sba = ub / horiz, vb / horiz
    else:
        cba, sba = 1.0, 0.0
    fx, fz = caa * fx - saa * fz, saa * fx + caa * fz
    fx, fy = cba * fx - sba * fy, sba * fx + cba * fy
    # to the unbanked ground-velocity axes: R_x(-sigma) R_y(-alpha) R_z(beta)
    cs, ss, ca, sa, cb, sb = cmd[3], cmd[4], cmd[5], cmd[6], cmd[7], cmd[8]
    fx, fy = cb * fx + sb * fy, cb * fy - sb * fx
    fx, fz = ca * fx + sa * fz, ca * fz - sa * fx
    fy, fz = cs * fy - ss * fz, ss * fy + cs * fz
    # the published code's dchi/dt has no 1/cos(gamma) (Eq. 2 as printed has one)
    return (v * cg * cc, v * cg * sc, v * sg, fx - G_MPS2 * sg, -(fz + G_MPS2 * cg) / v, fy / v)
