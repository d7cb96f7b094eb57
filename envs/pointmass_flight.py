"""Flying N point-mass gliders: the compiled loops the batch runs
(:class:`~thermalsoar.envs.pointmass_batch.PointMassBatch`; the single plant is a batch of
one).

:func:`advance_gliders` flies each glider for a duration, by RK4 at a fixed step or by
adaptive Dormand-Prince steps (:mod:`.pointmass_integrators`), follows its gust schedule
(an "air" state is re-expressed when the wind at its height jumps) and stops it at ground
contact, a completed loop in pitch ("air") or divergence (the status codes below);
:func:`glider_outputs` gives the figures the env reads (:data:`OUTPUTS`).

A field of thermals (:mod:`thermalsoar.envs.thermal_field`) reaches the kernels as each
glider's rows of the thermals alive over the advance (``fld[i, :nfld[i]]``, all gliders
padded to one width); ``nfld[i] = 0`` is the single thermal of ``th``.
"""

from __future__ import annotations

import math

from thermalsoar.envs.aero import coefficients
from thermalsoar.envs.atmosphere_kernels import thermal_wind_profile
from thermalsoar.envs.jit import jit
from thermalsoar.envs.pointmass_dynamics import (
    AIR,
    MIN_SPEED_MPS,
    TWO_PI,
    GliderAir,
    aerodynamic_angles,
    air_velocity_body,
    ambient_wind,
    derivatives,
)
from thermalsoar.envs.pointmass_integrators import MIN_ADAPTIVE_STEP_S, dopri_step, rk4_step
from thermalsoar.envs.thermal_shape import base_drift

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
            f, _ = thermal_wind_profile(th, xi[2])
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
    atm = GliderAir(drift_code, drift_speed, gusty[i], period, seg_u[i], seg_d[i], nseg[i], fld[i], nfld[i], size)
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
        drift, rate = base_drift(t[i], drift_code, drift_speed, gusty[i], period, seg_u[i], seg_d[i], nseg[i])
        atm = GliderAir(drift_code, drift_speed, gusty[i], period, seg_u[i], seg_d[i], nseg[i], fld[i], nfld[i], size)
        u, w, _, _ = ambient_wind(th, lean[i], u_ref[i], drift, rate, t[i], atm, n, e, h, 0.0, 0.0, 0.0)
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
