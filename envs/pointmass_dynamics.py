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

A field of thermals (:mod:`thermalsoar.envs.thermal_field`) reaches the kernels as each
glider's rows of the thermals alive over the advance (``fld[i, :nfld[i]]``, all gliders
padded to one width); ``nfld[i] = 0`` is the single thermal of ``th``.

Everything here is scalar arithmetic on floats and tuples, compiled by
:mod:`thermalsoar.envs.jit`; :class:`~thermalsoar.envs.pointmass_batch.PointMassBatch`
runs :func:`advance_gliders` over N gliders and the single plant is a batch of one.
"""

from __future__ import annotations

import math

from thermalsoar.envs.aero import G_MPS2, coefficients
from thermalsoar.envs.atmosphere_kernels import field_wind_at, profile_at, wind_at
from thermalsoar.envs.jit import jit
from thermalsoar.envs.thermal_shape import base_drift as _drift

DYNAMICS = ("paper", "air")
PAPER, AIR = 0, 1
MIN_COS_GAMMA = 1e-4
MIN_SPEED_MPS = 0.5  # "air": below this airspeed the course is undefined: the flight model diverged
TWO_PI = 2.0 * math.pi
#: status codes of :func:`advance_gliders`
FLYING, ENDED, DIVERGED = 0, 1, 2
#: columns of :func:`glider_outputs`
OUTPUTS = (
    "airspeed_mps",
    "climb_mps",
    "heading_rad",
    "flight_path_rad",
    "pitch_rad",
    "vel_north_mps",
    "vel_east_mps",
    "aero_alpha_rad",
    "wind_north_mps",
    "updraft_mps",
)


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


@jit
def _wind(th, lean, u_ref, drift, rate, t, atm, n, e, h, air_n, air_e, air_up):
    """wind_at of the single thermal, or field_wind_at of the glider's field rows."""
    if atm[8] > 0:
        return field_wind_at(th, atm[7], atm[8], atm[9], u_ref, drift, rate, t, n, e, h, air_n, air_e, air_up)
    return wind_at(th, lean, u_ref, drift, rate, n, e, h, air_n, air_e, air_up)


@jit
def derivatives(dyn, x, t, cmd, coef, gp, th, lean, u_ref, atm):
    """d/dt of the state ``x`` (a 6-tuple) at time t under the held commands.

    ``coef`` are (C_L, C_D, C_C) at the commands (used by "air"), ``gp`` the glider's
    kernel parameters, ``th`` the thermal's, ``atm`` = (drift code, drift speed,
    gusty, gust period, segment winds, segment drifts, segment count, field rows,
    field row count, field size).
    """
    n, e, h, v, gamma, chi = x
    drift, rate = _drift(t, atm[0], atm[1], atm[2], atm[3], atm[4], atm[5], atm[6])
    cg, sg = math.cos(gamma), math.sin(gamma)
    cc, sc = math.cos(chi), math.sin(chi)
    if dyn == AIR:
        air_n, air_e, air_up = v * cg * cc, v * cg * sc, v * sg
        u, w, du_dt, dw_dt = _wind(th, lean, u_ref, drift, rate, t, atm, n, e, h, air_n, air_e, air_up)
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
    u, w, _, _ = _wind(th, lean, u_ref, drift, rate, t, atm, n, e, h, 0.0, 0.0, 0.0)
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


@jit
def _axpy(x, a, k):
    return (x[0] + a * k[0], x[1] + a * k[1], x[2] + a * k[2], x[3] + a * k[3], x[4] + a * k[4], x[5] + a * k[5])


@jit
def rk4_step(dyn, x, t, h, cmd, coef, gp, th, lean, u_ref, atm):
    """One classical Runge-Kutta step of the state."""
    h2 = 0.5 * h
    a = derivatives(dyn, x, t, cmd, coef, gp, th, lean, u_ref, atm)
    b = derivatives(dyn, _axpy(x, h2, a), t + h2, cmd, coef, gp, th, lean, u_ref, atm)
    c = derivatives(dyn, _axpy(x, h2, b), t + h2, cmd, coef, gp, th, lean, u_ref, atm)
    d = derivatives(dyn, _axpy(x, h, c), t + h, cmd, coef, gp, th, lean, u_ref, atm)
    h6 = h / 6.0
    return (
        x[0] + h6 * (a[0] + 2.0 * (b[0] + c[0]) + d[0]),
        x[1] + h6 * (a[1] + 2.0 * (b[1] + c[1]) + d[1]),
        x[2] + h6 * (a[2] + 2.0 * (b[2] + c[2]) + d[2]),
        x[3] + h6 * (a[3] + 2.0 * (b[3] + c[3]) + d[3]),
        x[4] + h6 * (a[4] + 2.0 * (b[4] + c[4]) + d[4]),
        x[5] + h6 * (a[5] + 2.0 * (b[5] + c[5]) + d[5]),
    )


# Dormand-Prince 5(4) (Dormand & Prince 1980, the pair of MATLAB's ode45 and scipy's RK45):
# nodes, the stage weights, and the fifth-order solution's weights minus the embedded
# fourth-order's (the error estimate); the seventh stage is the next step's first (FSAL).
_C2, _C3, _C4, _C5 = 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0
_A21 = 1.0 / 5.0
_A31, _A32 = 3.0 / 40.0, 9.0 / 40.0
_A41, _A42, _A43 = 44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0
_A51, _A52, _A53, _A54 = 19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0
_A61, _A62, _A63, _A64, _A65 = 9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0
_B1, _B3, _B4, _B5, _B6 = 35.0 / 384.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0
_E1, _E3, _E4, _E5, _E6, _E7 = (
    71.0 / 57600.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
)
#: the smallest adaptive step, s: below it the flight model is taken to have diverged
MIN_ADAPTIVE_STEP_S = 1e-6


@jit
def _comb(x, h, c1, k1, c2, k2, c3, k3, c4, k4, c5, k5, c6, k6):
    """x + h * sum(c_j k_j), component by component (6-tuples)."""
    return (
        x[0] + h * (c1 * k1[0] + c2 * k2[0] + c3 * k3[0] + c4 * k4[0] + c5 * k5[0] + c6 * k6[0]),
        x[1] + h * (c1 * k1[1] + c2 * k2[1] + c3 * k3[1] + c4 * k4[1] + c5 * k5[1] + c6 * k6[1]),
        x[2] + h * (c1 * k1[2] + c2 * k2[2] + c3 * k3[2] + c4 * k4[2] + c5 * k5[2] + c6 * k6[2]),
        x[3] + h * (c1 * k1[3] + c2 * k2[3] + c3 * k3[3] + c4 * k4[3] + c5 * k5[3] + c6 * k6[3]),
        x[4] + h * (c1 * k1[4] + c2 * k2[4] + c3 * k3[4] + c4 * k4[4] + c5 * k5[4] + c6 * k6[4]),
        x[5] + h * (c1 * k1[5] + c2 * k2[5] + c3 * k3[5] + c4 * k4[5] + c5 * k5[5] + c6 * k6[5]),
    )


@jit
def dopri_step(dyn, x, t, h, k1, cmd, coef, gp, th, lean, u_ref, atm, tol):
    """One Dormand-Prince 5(4) step of the state from (t, x) with x's derivative ``k1``.

    Returns (new state, its derivative, error norm): the error is the RMS over the six
    components of the embedded estimate scaled by ``tol * (1 + max(|x|, |x_new|))`` for
    position and speed (one tolerance as both relative and absolute) and by ``tol`` for
    the two angles (absolute: gamma and chi are unwrapped, and a circling glider's chi
    grows by tens of radians), so a step is good when it is <= 1.
    """
    k2 = derivatives(
        dyn,
        _comb(x, h, _A21, k1, 0.0, k1, 0.0, k1, 0.0, k1, 0.0, k1, 0.0, k1),
        t + _C2 * h,
        cmd,
        coef,
        gp,
        th,
        lean,
        u_ref,
        atm,
    )
    k3 = derivatives(
        dyn,
        _comb(x, h, _A31, k1, _A32, k2, 0.0, k1, 0.0, k1, 0.0, k1, 0.0, k1),
        t + _C3 * h,
        cmd,
        coef,
        gp,
        th,
        lean,
        u_ref,
        atm,
    )
    k4 = derivatives(
        dyn,
        _comb(x, h, _A41, k1, _A42, k2, _A43, k3, 0.0, k1, 0.0, k1, 0.0, k1),
        t + _C4 * h,
        cmd,
        coef,
        gp,
        th,
        lean,
        u_ref,
        atm,
    )
    k5 = derivatives(
        dyn,
        _comb(x, h, _A51, k1, _A52, k2, _A53, k3, _A54, k4, 0.0, k1, 0.0, k1),
        t + _C5 * h,
        cmd,
        coef,
        gp,
        th,
        lean,
        u_ref,
        atm,
    )
    k6 = derivatives(
        dyn,
        _comb(x, h, _A61, k1, _A62, k2, _A63, k3, _A64, k4, _A65, k5, 0.0, k1),
        t + h,
        cmd,
        coef,
        gp,
        th,
        lean,
        u_ref,
        atm,
    )
    xn = _comb(x, h, _B1, k1, 0.0, k2, _B3, k3, _B4, k4, _B5, k5, _B6, k6)
    k7 = derivatives(dyn, xn, t + h, cmd, coef, gp, th, lean, u_ref, atm)
    acc = 0.0
    for j in range(6):
        e = h * (_E1 * k1[j] + _E3 * k3[j] + _E4 * k4[j] + _E5 * k5[j] + _E6 * k6[j] + _E7 * k7[j])
        scale = tol if j >= 4 else tol * (1.0 + max(abs(x[j]), abs(xn[j])))
        acc += (e / scale) ** 2
    return xn, k7, math.sqrt(acc / 6.0)


@jit
def wind_jump(x, delta_u):
    """ "air": re-express the air-relative velocity after the horizontal wind jumps by
    ``delta_u`` (the ground velocity is continuous)."""
    n, e, h, v, gamma, chi = x
    wrapped = math.atan2(math.sin(gamma), math.cos(gamma))
    turns = gamma - wrapped
    cg = math.cos(gamma)
    air_n = v * cg * math.cos(chi) - delta_u
    air_e = v * cg * math.sin(chi)
    air_up = v * math.sin(gamma)
    horiz = math.sqrt(air_n * air_n + air_e * air_e)
    sign = 1.0 if cg >= 0.0 else -1.0  # over the top of a loop the course points backwards
    chi_new = math.atan2(sign * air_e, sign * air_n)
    gamma_new = math.atan2(air_up, sign * horiz)
    return (n, e, h, math.sqrt(horiz * horiz + air_up * air_up), gamma_new + turns, chi_new)


@jit
def _commands(sigma, alpha, beta):
    return (
        sigma,
        alpha,
        beta,
        math.cos(sigma),
        math.sin(sigma),
        math.cos(alpha),
        math.sin(alpha),
        math.cos(beta),
        math.sin(beta),
    )


@jit
def _stop(dyn, xi, gamma0):
    """FLYING, ENDED (ground; in "air" a completed loop) or DIVERGED for a new state."""
    for j in range(6):
        if not math.isfinite(xi[j]):
            return DIVERGED
    if dyn == AIR and xi[3] < MIN_SPEED_MPS:
        return DIVERGED
    if xi[2] <= 0.0 or (dyn == AIR and abs(xi[4] - gamma0) >= TWO_PI):
        return ENDED
    return FLYING


@jit
def _gust(dyn, xi, ti, ui, th, period, seg_u_i, nseg_i):
    """(state, u) after the gust schedule's segment at ``ti``: in "air" the state is
    re-expressed in the new air when the wind at the glider's height jumps."""
    kk = min(max(int((ti + 1e-9) // period), 0), nseg_i - 1)
    u_now = seg_u_i[kk]
    if u_now != ui:
        if dyn == AIR:
            f, _ = profile_at(int(th[4]), th[5], th[6], th[7], xi[2])
            xi = wind_jump(xi, (u_now - ui) * f)
        ui = u_now
    return xi, ui


@jit
def _adaptive_glider(
    dyn, xi, t0, duration, h0, gamma0, c, coef, gp, th, lean_i, ui, atm, tol, gusty_i, period, seg_u_i, nseg_i
):
    """Fly one glider ``duration`` s with adaptive Dormand-Prince steps (first try ``h0``);
    returns (state, time, u, status, the step to try next)."""
    t_end = t0 + duration
    ti = t0
    h = min(h0, duration)
    k1 = derivatives(dyn, xi, ti, c, coef, gp, th, lean_i, ui, atm)
    status = FLYING
    while ti < t_end - 1e-12:
        last = h >= t_end - ti - 1e-12
        step = t_end - ti if last else h
        xn, k7, err = dopri_step(dyn, xi, ti, step, k1, c, coef, gp, th, lean_i, ui, atm, tol)
        if not math.isfinite(err):
            err = 1e10
        if err > 1.0:  # rejected: shrink (at most tenfold) and try again
            h = step * max(0.1, 0.9 * err**-0.2)
            if h < MIN_ADAPTIVE_STEP_S:
                return xi, ti, ui, DIVERGED, h0
            continue
        xi, k1 = xn, k7
        ti = t_end if last else ti + step
        grow = 5.0 if err < 1e-10 else min(5.0, 0.9 * err**-0.2)
        if not last or step * grow > h:  # after a short remainder keep the step that worked
            h = step * grow
        if gusty_i:
            u_before = ui
            xi, ui = _gust(dyn, xi, ti, ui, th, period, seg_u_i, nseg_i)
            if ui != u_before:
                k1 = derivatives(dyn, xi, ti, c, coef, gp, th, lean_i, ui, atm)
        status = _stop(dyn, xi, gamma0)
        if status != FLYING:
            break
    return xi, ti, ui, status, max(h, MIN_ADAPTIVE_STEP_S)


@jit
def _advance_glider(
    i,
    x,
    t,
    gamma0,
    u_ref,
    lean,
    cmd,
    active,
    status,
    n_steps,
    h,
    dyn,
    gp,
    th,
    drift_code,
    drift_speed,
    gusty,
    period,
    seg_u,
    seg_d,
    nseg,
    fld,
    nfld,
    size,
    tol,
    h_next,
):
    """:func:`advance_gliders` for glider i."""
    status[i] = FLYING
    if not active[i]:
        return
    c = _commands(cmd[i, 0], cmd[i, 1], cmd[i, 2])
    coef = coefficients(gp, cmd[i, 1], cmd[i, 2])
    atm = (drift_code, drift_speed, gusty[i], period, seg_u[i], seg_d[i], nseg[i], fld[i], nfld[i], size)
    xi = (x[i, 0], x[i, 1], x[i, 2], x[i, 3], x[i, 4], x[i, 5])
    t0 = t[i]
    ti = t0
    ui = u_ref[i]
    if tol > 0.0:
        xi, ti, ui, status[i], h_next[i] = _adaptive_glider(
            dyn,
            xi,
            t0,
            n_steps * h,
            h_next[i],
            gamma0[i],
            c,
            coef,
            gp,
            th,
            lean[i],
            ui,
            atm,
            tol,
            gusty[i],
            period,
            seg_u[i],
            nseg[i],
        )
    else:
        for k in range(n_steps):
            xi = rk4_step(dyn, xi, ti, h, c, coef, gp, th, lean[i], ui, atm)
            ti = t0 + (k + 1) * h
            if gusty[i]:  # the wind at the glider's height jumps
                xi, ui = _gust(dyn, xi, ti, ui, th, period, seg_u[i], nseg[i])
            status[i] = _stop(dyn, xi, gamma0[i])
            if status[i] != FLYING:
                break
    if status[i] == DIVERGED:
        return
    for j in range(6):
        x[i, j] = xi[j]
    t[i] = ti
    u_ref[i] = ui


@jit
def advance_gliders(
    x,
    t,
    gamma0,
    u_ref,
    lean,
    cmd,
    active,
    status,
    n_steps,
    h,
    dyn,
    gp,
    th,
    drift_code,
    drift_speed,
    gusty,
    period,
    seg_u,
    seg_d,
    nseg,
    fld,
    nfld,
    size,
    tol,
    h_next,
):
    """Fly every active glider ``n_steps`` RK4 steps of ``h`` seconds, in place; with
    ``tol`` > 0 the same ``n_steps * h`` seconds in adaptive Dormand-Prince 5(4) steps at
    that tolerance, each glider's first try ``h_next[i]`` (updated: the next try).

    Arrays: x (n, 6), t, gamma0, u_ref, lean (n,), cmd (n, 3), active and status (n,),
    seg_u, seg_d (n, K) and nseg (n,): each glider's gust schedule, drawn far enough;
    fld (n, M, 8) and nfld (n,): each glider's field rows (nfld 0: the single thermal)
    on a square of side ``size``.
    A glider that reaches the ground, or in "air" completes a loop in pitch, stops at
    that step (status ENDED); one whose state leaves the valid domain (non-finite, or in
    "air" slower than MIN_SPEED_MPS) keeps its starting state (status DIVERGED). In
    "paper" the glider flies on through loops and low ground speed, as the published
    simulator does.
    """
    for i in range(x.shape[0]):
        _advance_glider(
            i,
            x,
            t,
            gamma0,
            u_ref,
            lean,
            cmd,
            active,
            status,
            n_steps,
            h,
            dyn,
            gp,
            th,
            drift_code,
            drift_speed,
            gusty,
            period,
            seg_u,
            seg_d,
            nseg,
            fld,
            nfld,
            size,
            tol,
            h_next,
        )


@jit
def glider_outputs(
    x,
    t,
    u_ref,
    lean,
    cmd,
    dyn,
    th,
    drift_code,
    drift_speed,
    gusty,
    period,
    seg_u,
    seg_d,
    nseg,
    fld,
    nfld,
    size,
    out,
    rows,
):
    """The plant-state figures of the gliders ``rows`` (indices) into ``out`` (n, len(OUTPUTS)).

    Whatever the formulation, airspeed, heading (course of the air-relative velocity)
    and flight path are air-relative, the velocities ground-relative, and the
    aerodynamic AoA is the one the wing meets.
    """
    for r in range(rows.shape[0]):
        i = rows[r]
        n, e, h, v, gamma, chi = x[i, 0], x[i, 1], x[i, 2], x[i, 3], x[i, 4], x[i, 5]
        drift, rate = _drift(t[i], drift_code, drift_speed, gusty[i], period, seg_u[i], seg_d[i], nseg[i])
        atm = (drift_code, drift_speed, gusty[i], period, seg_u[i], seg_d[i], nseg[i], fld[i], nfld[i], size)
        u, w, _, _ = _wind(th, lean[i], u_ref[i], drift, rate, t[i], atm, n, e, h, 0.0, 0.0, 0.0)
        cg, sg = math.cos(gamma), math.sin(gamma)
        vn, ve, vup = v * cg * math.cos(chi), v * cg * math.sin(chi), v * sg
        c = _commands(cmd[i, 0], cmd[i, 1], cmd[i, 2])
        if dyn == AIR:
            airspeed, heading, flight_path, aero_alpha = v, chi, gamma, cmd[i, 1]
            vn = vn + u
            climb = vup + w
        else:
            va_n, va_up = vn - u, vup - w
            ub, vb, wb = air_velocity_body(v, gamma, chi, u, w, c)
            airspeed, aero_alpha, _ = aerodynamic_angles(ub, vb, wb)
            heading = math.atan2(ve, va_n)
            flight_path = math.atan2(va_up, math.sqrt(va_n * va_n + ve * ve))
            climb = vup
        out[i, 0] = airspeed
        out[i, 1] = climb
        out[i, 2] = heading % TWO_PI
        out[i, 3] = flight_path
        out[i, 4] = gamma + cmd[i, 1] * c[3]
        out[i, 5] = vn
        out[i, 6] = ve
        out[i, 7] = aero_alpha
        out[i, 8] = u
        out[i, 9] = w
