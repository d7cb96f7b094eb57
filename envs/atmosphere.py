"""The drifting thermal and the horizontal wind (paper Eq. 3-4).

Frame: local NED with its origin on the ground where the thermal's centre line starts.
The mean horizontal wind blows along +north (the paper's +x), so a wind of ``u`` m/s is
``wind_ned_mps = (u, 0, -w)`` where ``w`` is the updraft (positive up). Heights are
``height_m = -down_m``.

Updraft around the centre line, in cylindrical coordinates (Bencatel's combination of
Gedeon's radial shape and Lenschow's core profile, as used by the paper)::

    w(r, z)   = w_core(z) exp(-(r/R)^2) (1 - (r/R)^2)
    w_core(z) = w* (z/z*)^(1/3) (1 - 1.1 z/z*)
    R(z)      = 0.08 (z/z*)^(1/3) (1 - 0.25 z/z*) z*

The centre drifts with the wind: at time t it is at north = n0 + X(t) + k z, east = e0,
where X(t) is the integral of the horizontal wind (u t without gusts) and k the optional
chimney lean (metres downwind per metre of height). Gusts redraw u from a Gaussian
around its mean every ``gust_period_s`` seconds; the thermal drifts with the gusty wind.

Each formula is written once, with plain arithmetic and an injected ``exp``/``cbrt``,
so the same code serves NumPy arrays (the public, vectorised calls) and Python floats
(the per-step call of the point-mass plant, where NumPy's per-call cost would dominate).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from thermalsoar.envs.errors import ConfigError
from thermalsoar.envs.validation import check_number

ArrayLike = Any


@dataclass(frozen=True)
class ThermalConfig:
    """Parameters of the thermal and the wind it drifts in.

    Attributes:
        w_star_mps: characteristic updraft velocity w* (paper: 5 m/s; Fig. 6a: 3..9).
        z_star_m: characteristic thermal height z* (paper: 2000 m).
        centre_start_ne_m: (north, east) of the centre line at the ground at t = 0.
        lean_m_per_m: chimney lean, metres the centre line shifts downwind per metre of
            height (0 = vertical centre line, as in the paper's main results).
        gust_std_mps: standard deviation of the gusts; 0 disables them.
        gust_period_s: how often the horizontal wind is redrawn when gusts are on.
    """

    w_star_mps: float = 5.0
    z_star_m: float = 2000.0
    centre_start_ne_m: tuple[float, float] = (0.0, 0.0)
    lean_m_per_m: float = 0.0
    gust_std_mps: float = 0.0
    gust_period_s: float = 20.0

    def __post_init__(self) -> None:
        check_number("w_star_mps", self.w_star_mps, 0.0, 30.0)
        check_number("z_star_m", self.z_star_m, 100.0, 10000.0)
        if len(self.centre_start_ne_m) != 2:
            raise ConfigError("centre_start_ne_m must be a (north, east) pair in metres")
        for i, c in enumerate(self.centre_start_ne_m):
            check_number(f"centre_start_ne_m[{i}]", c, -1e6, 1e6)
        check_number("lean_m_per_m", self.lean_m_per_m, -2.0, 2.0)
        check_number("gust_std_mps", self.gust_std_mps, 0.0, 10.0)
        check_number("gust_period_s", self.gust_period_s, 0.1, 3600.0)
        object.__setattr__(
            self, "centre_start_ne_m", tuple(float(c) for c in self.centre_start_ne_m)
        )


def _cbrt_scalar(x: float) -> float:
    return x ** (1.0 / 3.0)


def _profile(zeta: Any, w_star: float, z_star: float, cbrt: Any) -> tuple[Any, Any, Any, Any]:
    """w_core, R and their height derivatives at zeta = z/z* > 0."""
    c = cbrt(zeta)
    w_core = w_star * c * (1.0 - 1.1 * zeta)
    radius = 0.08 * z_star * c * (1.0 - 0.25 * zeta)
    dc_dz = c / (3.0 * zeta * z_star)
    dw_core_dz = w_star * (dc_dz * (1.0 - 1.1 * zeta) - 1.1 * c / z_star)
    dradius_dz = 0.08 * z_star * (dc_dz * (1.0 - 0.25 * zeta) - 0.25 * c / z_star)
    return w_core, radius, dw_core_dz, dradius_dz


def _updraft(r2: Any, w_core: Any, radius: Any, exp: Any) -> tuple[Any, Any]:
    """Updraft w and the factor f = exp(-q)(q - 2) w_core / R^2 with dw/dr = 2 r f."""
    q = r2 / (radius * radius)
    eq = exp(-q)
    w = w_core * eq * (1.0 - q)
    return w, w_core * eq * (q - 2.0) / (radius * radius)


class Atmosphere:
    """A drifting thermal in a uniform horizontal wind along +north.

    Args:
        config: the thermal's parameters.
        wind_mps: mean horizontal wind speed u (m/s, along +north).
        rng: generator for the gusts; only used when ``config.gust_std_mps > 0``.
    """

    def __init__(
        self,
        config: ThermalConfig | None = None,
        wind_mps: float = 0.0,
        rng: np.random.Generator | None = None,
    ) -> None:
        self.config = config if config is not None else ThermalConfig()
        check_number("wind_mps", wind_mps, -30.0, 30.0)
        self.mean_wind_mps = float(wind_mps)
        self._rng = rng if rng is not None else np.random.default_rng()
        # Gust schedule: u in segment k and the drift X at the segment's start.
        self._seg_wind: list[float] = []
        self._seg_drift: list[float] = [0.0]
        if self.config.gust_std_mps == 0.0:
            self._seg_wind.append(self.mean_wind_mps)

    # -- wind schedule ---------------------------------------------------------------
    def _segment(self, t_s: float) -> int:
        if self.config.gust_std_mps == 0.0:
            return 0
        k = max(int(t_s // self.config.gust_period_s), 0)
        while len(self._seg_wind) <= k:
            u = float(self._rng.normal(self.mean_wind_mps, self.config.gust_std_mps))
            self._seg_wind.append(u)
            self._seg_drift.append(self._seg_drift[-1] + u * self.config.gust_period_s)
        return k

    def horizontal_wind_mps(self, t_s: float) -> float:
        """Horizontal wind speed u(t) along +north, m/s (gusty if gusts are on)."""
        if self.config.gust_std_mps == 0.0:
            return self.mean_wind_mps
        return self._seg_wind[self._segment(t_s)]

    def drift_m(self, t_s: float) -> float:
        """How far the thermal's base has drifted downwind by time t, m."""
        if self.config.gust_std_mps == 0.0:
            return self.mean_wind_mps * t_s
        k = self._segment(t_s)
        t0 = k * self.config.gust_period_s if self.config.gust_std_mps > 0.0 else 0.0
        return self._seg_drift[k] + self._seg_wind[k] * (t_s - t0)

    def centre_ne_m(self, height_m: float, t_s: float) -> tuple[float, float]:
        """(north, east) of the thermal's centre line at a height and time, m."""
        n0, e0 = self.config.centre_start_ne_m
        return n0 + self.drift_m(t_s) + self.config.lean_m_per_m * height_m, e0

    # -- public, vectorised ----------------------------------------------------------
    def updraft_mps(self, r_m: ArrayLike, height_m: ArrayLike) -> np.ndarray:
        """Updraft w(r, z), m/s positive up; zero at and below the ground."""
        r = np.asarray(r_m, dtype=float)
        z = np.asarray(height_m, dtype=float)
        cfg = self.config
        zeta = np.maximum(z, 1e-9) / cfg.z_star_m
        w_core, radius, _, _ = _profile(zeta, cfg.w_star_mps, cfg.z_star_m, np.cbrt)
        w, _ = _updraft(r * r, w_core, radius, np.exp)
        return np.where(z > 0.0, w, 0.0)

    def core_updraft_mps(self, height_m: ArrayLike) -> np.ndarray:
        """w_core(z): the updraft on the centre line, m/s."""
        return self.updraft_mps(0.0, height_m)

    def thermal_radius_m(self, height_m: ArrayLike) -> np.ndarray:
        """R(z): the radius at which the updraft changes sign, m."""
        z = np.asarray(height_m, dtype=float)
        zeta = np.maximum(z, 1e-9) / self.config.z_star_m
        _, radius, _, _ = _profile(zeta, self.config.w_star_mps, self.config.z_star_m, np.cbrt)
        return np.where(z > 0.0, radius, 0.0)

    def distance_to_centre_m(
        self, north_m: ArrayLike, east_m: ArrayLike, height_m: ArrayLike, t_s: float
    ) -> np.ndarray:
        """Horizontal distance from the (moving) centre line, m."""
        n0, e0 = self.config.centre_start_ne_m
        dn = np.asarray(north_m, float) - (
            n0 + self.drift_m(t_s) + self.config.lean_m_per_m * np.asarray(height_m, float)
        )
        de = np.asarray(east_m, float) - e0
        return np.hypot(dn, de)

    def wind_ned_mps(
        self, north_m: ArrayLike, east_m: ArrayLike, height_m: ArrayLike, t_s: float
    ) -> np.ndarray:
        """Wind velocity (north, east, down) in m/s at points and one time.

        Inputs broadcast against each other; the result has their shape plus a last axis
        of 3. This is the call the plants use to drive their atmosphere.
        """
        r = self.distance_to_centre_m(north_m, east_m, height_m, t_s)
        w = self.updraft_mps(r, height_m)
        out = np.empty((*w.shape, 3))
        out[..., 0] = self.horizontal_wind_mps(t_s)
        out[..., 1] = 0.0
        out[..., 2] = -w
        return out

    # -- per-step fast path -----------------------------------------------------------
    def wind_and_rate(
        self,
        north_m: float,
        east_m: float,
        height_m: float,
        t_s: float,
        air_north_mps: float = 0.0,
        air_east_mps: float = 0.0,
        air_up_mps: float = 0.0,
    ) -> tuple[float, float, float]:
        """Wind (north, up) at one point and the rate of change of the updraft seen by a
        body moving with the given *air-relative* velocity (dw/dt along its path).

        Returns (u, w, dw_dt). The east wind is always zero. The horizontal wind is
        piecewise constant in time, so its rate is zero between gust changes; the plant
        handles the jumps itself.
        """
        u = self.horizontal_wind_mps(t_s)
        if height_m <= 0.0:
            return u, 0.0, 0.0
        cfg = self.config
        n0, e0 = cfg.centre_start_ne_m
        k = cfg.lean_m_per_m
        dn = north_m - (n0 + self.drift_m(t_s) + k * height_m)
        de = east_m - e0
        zeta = height_m / cfg.z_star_m
        w_core, radius, dwc_dz, dr_dz = _profile(zeta, cfg.w_star_mps, cfg.z_star_m, _cbrt_scalar)
        r2 = dn * dn + de * de
        w, f = _updraft(r2, w_core, radius, math.exp)
        q = r2 / (radius * radius)
        eq = math.exp(-q)
        # dw/dz at fixed r: through w_core and through R (q = r^2/R^2).
        dw_dz = dwc_dz * eq * (1.0 - q) - 2.0 * q * f * radius * dr_dz
        # Ground velocity = air velocity + wind. dr/dt * dw/dr without dividing by r:
        # dw/dr = 2 r f and r dr/dt = dn * d(dn)/dt + de * d(de)/dt.
        climb = air_up_mps + w
        dn_dot = air_north_mps - k * climb  # the centre moves at u + k dz/dt
        dw_dt = 2.0 * f * (dn * dn_dot + de * air_east_mps) + dw_dz * climb
        return u, w, dw_dt
