"""Integrators of the point-mass equations (:func:`.pointmass_dynamics.derivatives`):
classical RK4 at a fixed step, and Dormand-Prince 5(4) with its embedded error estimate
for the adaptive stepping of :mod:`.pointmass_flight`.

Both take the equations' own arguments (formulation, state, time, commands, coefficients,
glider, thermal, lean, wind, atmosphere tuple) and return the new state as a tuple;
compiled by :mod:`thermalsoar.envs.jit`.
"""

from __future__ import annotations

import math

from thermalsoar.envs.jit import jit
from thermalsoar.envs.pointmass_dynamics import derivatives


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
