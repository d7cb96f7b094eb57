"""The paper's point-mass glider (Eq. 2), with forces from the air-relative velocity.

State: position (north, east, height) and the *air-relative* velocity in flight-path
form (V, gamma, chi): airspeed, flight-path angle and course from north, clockwise.
In still air this is exactly the paper's Eq. 2. In moving air the aerodynamic forces
depend on the air-relative velocity, and since the air itself accelerates along the
path (the updraft changes with r and z) the equations pick up the apparent force
-m dW/dt::

    dV/dt     = -D/m - (g + dw/dt) sin(gamma)
    dgamma/dt = ((L cos(sigma) + C sin(sigma))/m - (g + dw/dt) cos(gamma)) / V
    dchi/dt   = (L sin(sigma) - C cos(sigma)) / (m V cos(gamma))
    d(n, e, h)/dt = V (cos(gamma) cos(chi), cos(gamma) sin(chi), sin(gamma)) + (u, 0, w)

with L, D, C = q S (C_L, C_D, C_C), q = rho V^2 / 2, w the updraft and dw/dt its rate
along the path. The horizontal wind is uniform and piecewise constant (gusts jump every
20 s): at a jump the ground velocity is continuous and the air-relative one is
re-expressed. gamma is not wrapped, so a loop in pitch shows up as |gamma - gamma_0|
reaching 2 pi. Integration is classical RK4 with a fixed step (``step_s``).

The commanded bank, AoA and sideslip act at once (the paper's model has no attitude
dynamics); the JSBSim plant is the one with an inner loop.
"""

from __future__ import annotations

import math

from thermalsoar.envs.aero import G_MPS2, RHO_KGPM3, GliderParams, vulture_glider
from thermalsoar.envs.atmosphere import Atmosphere
from thermalsoar.envs.errors import ConfigError, PlantDivergedError
from thermalsoar.envs.plant import InitialCondition, Plant, PlantState

TWO_PI = 2.0 * math.pi
_MIN_AIRSPEED_MPS = 0.5
_MIN_COS_GAMMA = 1e-4


class PointMassPlant(Plant):
    """Point-mass glider of paper Eq. 2 in a drifting thermal.

    Args:
        glider: mass and geometry (``nominal_glider()`` or ``vulture_glider()``).
        step_s: RK4 step, s. 0.1 s keeps the still-air steady states exact to 1e-6 and
            the turn dynamics (periods of several seconds) well resolved.
    """

    name = "pointmass"

    def __init__(self, glider: GliderParams | None = None, step_s: float = 0.1) -> None:
        if not isinstance(step_s, (int, float)) or not (1e-4 <= step_s <= 1.0):
            raise ConfigError(f"step_s must be in [1e-4, 1.0] s, got {step_s!r}")
        self.glider = glider if glider is not None else vulture_glider()
        self.step_s = float(step_s)
        self._atm: Atmosphere | None = None
        self._x = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)  # n, e, h, V, gamma, chi
        self._t = 0.0
        self._gamma0 = 0.0
        self._u = 0.0
        self._cmd = (0.0, 0.0, 0.0)
        self._aero = (0.0, 0.0, 0.0, 1.0, 0.0)
        self._state: PlantState | None = None
        self._diverged = False
        g = self.glider
        self._qs_over_m = 0.5 * RHO_KGPM3 * g.wing_area_m2 / g.mass_kg

    # -- interface ---------------------------------------------------------------------
    def reset(self, initial: InitialCondition, atmosphere: Atmosphere) -> PlantState:
        self._atm = atmosphere
        self._t = float(initial.time_s)
        self._x = (
            float(initial.north_m),
            float(initial.east_m),
            float(initial.height_m),
            float(initial.airspeed_mps),
            float(initial.flight_path_rad),
            float(initial.heading_rad),
        )
        self._gamma0 = self._x[4]
        self._u = atmosphere.horizontal_wind_mps(self._t + 1e-9)  # wind the state is relative to
        self._cmd = (float(initial.bank_rad), float(initial.alpha_rad), 0.0)
        self._diverged = False
        self._state = self._make_state()
        return self._state

    def set_commands(self, bank_rad: float, alpha_rad: float, sideslip_rad: float = 0.0) -> None:
        self._cmd = self.finite_commands(bank_rad, alpha_rad, sideslip_rad)

    def advance(self, duration_s: float) -> PlantState:
        if self._atm is None or self._diverged:
            raise RuntimeError("reset() the plant before advancing it")
        n_steps = max(1, round(duration_s / self.step_s))
        h = duration_s / n_steps
        atm = self._atm
        sigma, alpha, beta = self._cmd
        self._aero = (*self.glider.coefficients(alpha, beta), math.cos(sigma), math.sin(sigma))
        t0 = self._t
        for i in range(n_steps):
            self._x = self._rk4(self._x, self._t, h)
            self._t = t0 + (i + 1) * h
            u_now = atm.horizontal_wind_mps(self._t + 1e-9)
            if u_now != self._u:
                self._x = self._wind_jump(self._x, u_now - self._u)
                self._u = u_now
            n, e, hh, v, gamma, chi = self._x
            if not all(math.isfinite(c) for c in self._x) or v < _MIN_AIRSPEED_MPS:
                self._diverged = True
                raise PlantDivergedError(
                    f"point-mass state left its domain at t = {self._t:.2f} s: "
                    f"V = {v:.3g} m/s, gamma = {gamma:.3g} rad, h = {hh:.3g} m"
                )
            if hh <= 0.0 or abs(gamma - self._gamma0) >= TWO_PI:
                break
        self._state = self._make_state()
        return self._state

    # -- dynamics ----------------------------------------------------------------------
    def _derivatives(self, x: tuple[float, ...], t: float) -> tuple[float, ...]:
        n, e, hh, v, gamma, chi = x
        cl, cd, cc, cs, ss = self._aero  # fixed over one advance(): commands are held
        k = self._qs_over_m * v * v  # (q S / m) per unit coefficient
        lift, drag, side = k * cl, k * cd, k * cc
        cg, sg = math.cos(gamma), math.sin(gamma)
        air_n, air_e, air_up = v * cg * math.cos(chi), v * cg * math.sin(chi), v * sg
        _, w, dw_dt = self._atm.wind_and_rate(n, e, hh, t, air_n, air_e, air_up)  # type: ignore[union-attr]
        g_eff = G_MPS2 + dw_dt
        if abs(cg) < _MIN_COS_GAMMA:
            cg = math.copysign(_MIN_COS_GAMMA, cg)
        return (
            air_n + self._u,  # the horizontal wind the state is relative to (piecewise constant)
            air_e,
            air_up + w,
            -drag - g_eff * sg,
            (lift * cs + side * ss - g_eff * cg) / v,
            (lift * ss - side * cs) / (v * cg),
        )

    def _rk4(self, x: tuple[float, ...], t: float, h: float) -> tuple[float, ...]:
        f = self._derivatives
        x0, x1, x2, x3, x4, x5 = x
        h2 = 0.5 * h
        a0, a1, a2, a3, a4, a5 = f(x, t)
        b0, b1, b2, b3, b4, b5 = f(
            (x0 + h2 * a0, x1 + h2 * a1, x2 + h2 * a2, x3 + h2 * a3, x4 + h2 * a4, x5 + h2 * a5), t + h2
        )
        c0, c1, c2, c3, c4, c5 = f(
            (x0 + h2 * b0, x1 + h2 * b1, x2 + h2 * b2, x3 + h2 * b3, x4 + h2 * b4, x5 + h2 * b5), t + h2
        )
        d0, d1, d2, d3, d4, d5 = f(
            (x0 + h * c0, x1 + h * c1, x2 + h * c2, x3 + h * c3, x4 + h * c4, x5 + h * c5), t + h
        )
        h6 = h / 6.0
        return (
            x0 + h6 * (a0 + 2.0 * (b0 + c0) + d0),
            x1 + h6 * (a1 + 2.0 * (b1 + c1) + d1),
            x2 + h6 * (a2 + 2.0 * (b2 + c2) + d2),
            x3 + h6 * (a3 + 2.0 * (b3 + c3) + d3),
            x4 + h6 * (a4 + 2.0 * (b4 + c4) + d4),
            x5 + h6 * (a5 + 2.0 * (b5 + c5) + d5),
        )

    def _wind_jump(self, x: tuple[float, ...], delta_u: float) -> tuple[float, ...]:
        """Re-express the air-relative velocity after the horizontal wind jumps."""
        n, e, hh, v, gamma, chi = x
        wrapped = math.atan2(math.sin(gamma), math.cos(gamma))
        turns = gamma - wrapped
        cg = math.cos(gamma)
        air_n = v * cg * math.cos(chi) - delta_u
        air_e = v * cg * math.sin(chi)
        air_up = v * math.sin(gamma)
        horiz = math.hypot(air_n, air_e)
        if cg >= 0.0:
            chi_new = math.atan2(air_e, air_n)
            gamma_new = math.atan2(air_up, horiz)
        else:  # over the top of a loop: the course points backwards
            chi_new = math.atan2(-air_e, -air_n)
            gamma_new = math.atan2(air_up, -horiz)
        v_new = math.sqrt(horiz * horiz + air_up * air_up)
        return (n, e, hh, v_new, gamma_new + turns, chi_new)

    def _make_state(self) -> PlantState:
        n, e, hh, v, gamma, chi = self._x
        sigma, alpha, beta = self._cmd
        _, w, _ = self._atm.wind_and_rate(n, e, hh, self._t)  # type: ignore[union-attr]
        u = self._u
        cg = math.cos(gamma)
        return PlantState(
            time_s=self._t,
            airspeed_mps=v,
            climb_mps=v * math.sin(gamma) + w,
            bank_rad=sigma,
            alpha_rad=alpha,
            beta_rad=beta,
            pitch_rad=gamma + alpha * math.cos(sigma),
            heading_rad=chi % TWO_PI,
            flight_path_rad=gamma,
            north_m=n,
            east_m=e,
            height_m=hh,
            vel_north_mps=v * cg * math.cos(chi) + u,
            vel_east_mps=v * cg * math.sin(chi),
            wind_north_mps=u,
            wind_east_mps=0.0,
            wind_down_mps=-w,
            ground_contact=hh <= 0.0,
            pitch_loop=abs(gamma - self._gamma0) >= TWO_PI,
        )
