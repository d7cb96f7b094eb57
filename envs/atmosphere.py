"""The drifting thermal and the horizontal wind (paper Eq. 3-4).

Frame: local NED with its origin on the ground where the thermal's centre line starts.
The mean horizontal wind blows along +north (the paper's +x), so a wind of ``u`` m/s is
``wind_ned_mps = (u, 0, -w)`` where ``w`` is the updraft (positive up). Heights are
``height_m = -down_m``.

Updraft around the centre line, in cylindrical coordinates (Bencatel's combination of
Gedeon's radial shape and Lenschow's core profile, as used by the paper; the formulas
live once, in :mod:`thermalsoar.envs.thermal_shape`)::

    w(r, z)   = w_core(z) exp(-(r/R)^2) (1 - (r/R)^2)
    w_core(z) = w* (z/z*)^(1/3) (1 - 1.1 z/z*)
    R(z)      = 0.08 (z/z*)^(1/3) (1 - 0.25 z/z*) z*

The centre line is at north = n0 + X(t) + k z, east = e0, where k is the chimney lean
(metres downwind per metre of height) and X(t) the drift of its base, by ``drift``:

    "wind"      X = the integral of the reference-height wind (u t without gusts): the
                thermal drifts with the air (the paper's "moving" thermal, default)
    "anchored"  X = 0: a fixed ground source (the paper's "fixed")
    "mountain"  X = 0 and k = u / (0.4576 w*): anchored and leaning downwind, the
                paper's "mountain" thermal (0.4576 w* is the profile's largest core updraft)
    "speed"     X = drift_speed_mps t: the thermal drifts at its own speed

Gusts redraw u from a Gaussian around its mean every ``gust_period_s`` seconds; a "wind"
thermal drifts with the gusty wind. The horizontal wind may vary with height
(``wind_profile``): "uniform" u(z) = u, "power" u (z / z_ref)^p, or "log"
u ln(z / z0) / ln(z_ref / z0), with u the wind at the reference height z_ref (the
500 m by default, the paper's start height) and zero at and below the ground (or z0). Only where the
thermal's drift differs from the wind at the glider's height does the wind change the
soaring problem in an air-relative model (see :mod:`thermalsoar.envs.pointmass`).

Several thermals (``ThermalConfig.field``, a :class:`~thermalsoar.envs.thermal_field.FieldConfig`)
make a field: thermals at random positions that grow, mature, decay and are replaced,
all drifting with the same X(t) (see :mod:`thermalsoar.envs.thermal_field`). The single
thermal stays the default. In a field, "the centre" of the distance queries is that of
the nearest living thermal (:meth:`Atmosphere.nearest_centre`); :meth:`Atmosphere.centre_ne_m`
and the radial profile (:meth:`Atmosphere.updraft_mps`) stay those of the reference
thermal (slot 0 at the origin, w* = ``w_star_mps``).

The per-point formulas (:mod:`thermalsoar.envs.atmosphere_kernels`) are plain scalar arithmetic compiled by
:mod:`thermalsoar.envs.jit`, so the point-mass plants, single and batched, call them
from compiled code; the public methods of :class:`Atmosphere` take NumPy arrays.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from thermalsoar.envs.atmosphere_kernels import ThermalParams, field_wind_at, profile_at, wind_at
from thermalsoar.envs.errors import ConfigError
from thermalsoar.envs.thermal_field import (
    LEAN,
    W_STAR,
    FieldConfig,
    ThermalField,
    envelope,
    nearest_row,
    wrap,
)
from thermalsoar.envs.thermal_shape import base_drift_float, core_profile, core_profile_any, radial_shape_any
from thermalsoar.envs.validation import check_number

ArrayLike = Any

DRIFTS = ("wind", "anchored", "mountain", "speed")
WIND_PROFILES = ("uniform", "power", "log")
DRIFT_CODES = {"wind": 0, "anchored": 1, "mountain": 1, "speed": 2}
#: the largest core updraft of the profile is 0.4576 w* (at z = 0.21 z*); the paper's
#: "mountain" thermal leans by u over this
MOUNTAIN_UPDRAFT_FACTOR = 0.4576


@dataclass(frozen=True)
class ThermalConfig:
    """Parameters of the thermal and the wind it drifts in.

    Attributes:
        w_star_mps: characteristic updraft velocity w* (paper: 5 m/s; Fig. 6a: 3..9).
        z_star_m: characteristic thermal height z* (paper: 2000 m).
        centre_start_ne_m: (north, east) of the centre line at the ground at t = 0.
        lean_m_per_m: chimney lean, metres the centre line shifts downwind per metre of
            height (0 = vertical centre line, as in the paper's main results).
        drift: how the centre line's base moves: "wind", "anchored", "mountain" or
            "speed" (see the module docstring).
        drift_speed_mps: the base's speed along +north for drift "speed".
        wind_profile: "uniform", "power" or "log" variation of u with height.
        wind_ref_height_m: height at which the horizontal wind is u.
        wind_profile_exponent: p of the power law (1/7 over open land).
        roughness_length_m: z0 of the log law.
        gust_std_mps: standard deviation of the gusts; 0 disables them.
        gust_period_s: how often the horizontal wind is redrawn when gusts are on.
        field: a field of thermals instead of the single one (None: the paper's single
            thermal, which is then this config's w*, z*, centre and lean).
    """

    w_star_mps: float = 5.0
    z_star_m: float = 2000.0
    centre_start_ne_m: tuple[float, float] = (0.0, 0.0)
    lean_m_per_m: float = 0.0
    drift: str = "wind"
    drift_speed_mps: float = 0.0
    wind_profile: str = "uniform"
    wind_ref_height_m: float = 500.0
    wind_profile_exponent: float = 1.0 / 7.0
    roughness_length_m: float = 0.1
    gust_std_mps: float = 0.0
    gust_period_s: float = 20.0
    field: FieldConfig | None = None

    def __post_init__(self) -> None:
        if self.field is not None and not isinstance(self.field, FieldConfig):
            raise ConfigError(f"field must be a FieldConfig or None, got {self.field!r}")
        check_number("w_star_mps", self.w_star_mps, 0.0, 30.0)
        check_number("z_star_m", self.z_star_m, 100.0, 10000.0)
        if len(self.centre_start_ne_m) != 2:
            raise ConfigError("centre_start_ne_m must be a (north, east) pair in metres")
        for i, c in enumerate(self.centre_start_ne_m):
            check_number(f"centre_start_ne_m[{i}]", c, -1e6, 1e6)
        check_number("lean_m_per_m", self.lean_m_per_m, -2.0, 2.0)
        check_number("gust_std_mps", self.gust_std_mps, 0.0, 10.0)
        check_number("gust_period_s", self.gust_period_s, 0.1, 3600.0)
        if self.drift not in DRIFTS:
            raise ConfigError(f"thermal_drift must be one of {list(DRIFTS)}, got {self.drift!r}")
        if self.drift == "mountain" and self.lean_m_per_m != 0.0:
            raise ConfigError("lean_m_per_m must be 0 with thermal_drift 'mountain' (its lean is u / (0.4576 w*))")
        check_number("drift_speed_mps", self.drift_speed_mps, -30.0, 30.0)
        if self.drift != "speed" and self.drift_speed_mps != 0.0:
            raise ConfigError(f"drift_speed_mps is only used with thermal_drift 'speed', got drift {self.drift!r}")
        if self.wind_profile not in WIND_PROFILES:
            raise ConfigError(f"wind_profile must be one of {list(WIND_PROFILES)}, got {self.wind_profile!r}")
        check_number("wind_ref_height_m", self.wind_ref_height_m, 1.0, 10000.0)
        check_number("wind_profile_exponent", self.wind_profile_exponent, 0.0, 1.0)
        check_number("roughness_length_m", self.roughness_length_m, 1e-4, 10.0)
        if self.roughness_length_m >= self.wind_ref_height_m:
            raise ConfigError(
                f"roughness_length_m ({self.roughness_length_m}) must be below wind_ref_height_m "
                f"({self.wind_ref_height_m})"
            )
        object.__setattr__(self, "centre_start_ne_m", tuple(float(c) for c in self.centre_start_ne_m))

    def kernel_params(self) -> ThermalParams:
        """The thermal as the compiled kernels take it (:func:`wind_at`)."""
        north_m, east_m = self.centre_start_ne_m
        return ThermalParams(
            w_star_mps=float(self.w_star_mps),
            z_star_m=float(self.z_star_m),
            centre_north_m=float(north_m),
            centre_east_m=float(east_m),
            wind_profile=float(WIND_PROFILES.index(self.wind_profile)),
            wind_ref_height_m=float(self.wind_ref_height_m),
            wind_profile_exponent=float(self.wind_profile_exponent),
            roughness_length_m=float(self.roughness_length_m),
        )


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
        self._kernel_params = self.config.kernel_params()
        # Gust schedule: u in segment k and the drift X at the segment's start.
        self._seg_wind: list[float] = []
        self._seg_drift: list[float] = [0.0]
        if self.config.gust_std_mps == 0.0:
            self._seg_wind.append(self.mean_wind_mps)
        #: the field's thermals (None for the single thermal); its generator is seeded by
        #: one draw from ``rng``, so the single thermal's random stream is unchanged
        self.field: ThermalField | None = None
        self._rows_cache: tuple[np.ndarray, np.ndarray, float, float] = (np.zeros((0, 8)), np.zeros(0, int), 1.0, 0.0)
        if self.config.field is not None:
            seed = int(self._rng.integers(0, 2**63 - 1))
            self.field = ThermalField(self.config.field, self.config.w_star_mps, seed)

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

    @property
    def lean(self) -> float:
        """Metres the centre line shifts downwind per metre of height."""
        cfg = self.config
        if cfg.drift == "mountain":
            if cfg.w_star_mps == 0.0:
                return 0.0
            return self.mean_wind_mps / (MOUNTAIN_UPDRAFT_FACTOR * cfg.w_star_mps)
        return cfg.lean_m_per_m

    def _base_drift(self, t_s: float) -> tuple[float, float]:
        cfg = self.config
        self._segment(t_s)  # the gust segments through t drawn
        winds, drifts = self._seg_wind, self._seg_drift
        gusty = cfg.gust_std_mps > 0.0
        code = DRIFT_CODES[cfg.drift]
        return base_drift_float(t_s, code, cfg.drift_speed_mps, gusty, cfg.gust_period_s, winds, drifts, len(winds))

    def drift_m(self, t_s: float) -> float:
        """How far the base of the thermal's centre line has moved downwind by time t, m
        (:func:`~thermalsoar.envs.thermal_shape.base_drift_float`)."""
        return self._base_drift(t_s)[0]

    def drift_rate_mps(self, t_s: float) -> float:
        """dX/dt: the speed of the centre line's base along +north, m/s."""
        return self._base_drift(t_s)[1]

    def wind_at_height_mps(self, height_m: ArrayLike, t_s: float) -> np.ndarray:
        """Horizontal wind u(z, t) along +north at heights, m/s (the profile times u(t))."""
        cfg = self.config
        code = WIND_PROFILES.index(cfg.wind_profile)
        z = np.asarray(height_m, dtype=float)
        f = np.vectorize(
            lambda h: profile_at(code, cfg.wind_ref_height_m, cfg.wind_profile_exponent, cfg.roughness_length_m, h)[0],
            otypes=[float],
        )(z)
        return self.horizontal_wind_mps(t_s) * f

    # -- the field ------------------------------------------------------------------------
    @property
    def field_size_m(self) -> float:
        """Side of the field's repeating square, m (0 for the single thermal)."""
        return self.config.field.size_m if self.config.field is not None else 0.0

    def field_rows(self, t0_s: float, t1_s: float) -> tuple[np.ndarray, np.ndarray]:
        """(rows, instance ids) of the field's thermals alive at some time in [t0, t1],
        leans filled in (positions relative to the field's origin, as the kernels take them)."""
        if self.field is None:
            raise ConfigError("field_rows needs a thermal field (thermals='field')")
        rows, ids = self.field.rows(t0_s, t1_s)
        if self.config.drift == "mountain":
            w = rows[:, W_STAR]
            rows[:, LEAN] = np.where(w > 0.0, self.mean_wind_mps / (MOUNTAIN_UPDRAFT_FACTOR * np.maximum(w, 1e-9)), 0.0)
        else:
            rows[:, LEAN] = self.config.lean_m_per_m
        return rows, ids

    #: how far ahead the rows cached for point queries reach, s
    ROWS_WINDOW_S = 60.0

    def _rows_at(self, t_s: float) -> tuple[np.ndarray, np.ndarray]:
        rows, ids, t0, t1 = self._rows_cache
        if not t0 <= t_s <= t1:
            rows, ids = self.field_rows(t_s, t_s + self.ROWS_WINDOW_S)
            self._rows_cache = (rows, ids, t_s, t_s + self.ROWS_WINDOW_S)
        return rows, ids

    def nearest_centre(
        self, north_m: float, east_m: float, height_m: float, t_s: float
    ) -> tuple[float, float, float, int]:
        """(north, east) of the nearest living thermal's centre line at the point's height
        (its copy nearest to the point), the horizontal distance to it and its instance id.

        The single thermal is always the nearest (id 0). In a field this is the centre of
        the env's "center" reward term, distance and time in thermal.
        """
        if self.field is None:
            cn, ce = self.centre_ne_m(height_m, t_s)
            return cn, ce, math.hypot(north_m - cn, east_m - ce), 0
        rows, ids = self._rows_at(t_s)
        n0, e0 = self.config.centre_start_ne_m
        j, dn, de = nearest_row(
            rows,
            len(rows),
            self.field_size_m,
            self.drift_m(t_s),
            t_s,
            float(north_m) - n0,
            float(east_m) - e0,
            float(height_m),
        )
        return float(north_m) - dn, float(east_m) - de, math.hypot(dn, de), int(ids[j])

    def field_snapshot(self, t_s: float, height_m: float, near_ne_m: tuple[float, float] = (0.0, 0.0)) -> np.ndarray:
        """The living thermals at one time, for drawing the field: rows (instance id, centre
        north, centre east, core updraft at ``height_m``), each thermal's copy nearest to
        ``near_ne_m``; the single thermal as one row."""
        zeta = max(float(height_m), 1e-9) / self.config.z_star_m
        core1 = core_profile(zeta, self.config.z_star_m)[0]
        if self.field is None:
            cn, ce = self.centre_ne_m(height_m, t_s)
            return np.array([[0.0, cn, ce, self.config.w_star_mps * core1]])
        rows, ids = self._rows_at(t_s)
        n0, e0 = self.config.centre_start_ne_m
        out = []
        for row, i in zip(rows, ids):
            s, _ = envelope(t_s, row[4], row[5], row[6], row[7])
            if s <= 0.0:
                continue
            cn = n0 + row[0] + self.drift_m(t_s) + row[LEAN] * height_m
            ce = e0 + row[1]
            cn = near_ne_m[0] - wrap(near_ne_m[0] - cn, self.field_size_m)
            ce = near_ne_m[1] - wrap(near_ne_m[1] - ce, self.field_size_m)
            out.append((float(i), cn, ce, s * row[W_STAR] * core1))
        return np.array(out).reshape(-1, 4)

    def centre_ne_m(self, height_m: float, t_s: float) -> tuple[float, float]:
        """(north, east) of the thermal's centre line at a height and time, m (in a field:
        the reference thermal's place, the field's origin)."""
        n0, e0 = self.config.centre_start_ne_m
        return n0 + self.drift_m(t_s) + self.lean * height_m, e0

    # -- public, vectorised ----------------------------------------------------------
    def updraft_mps(self, r_m: ArrayLike, height_m: ArrayLike) -> np.ndarray:
        """Updraft w(r, z), m/s positive up; zero at and below the ground."""
        r = np.asarray(r_m, dtype=float)
        z = np.asarray(height_m, dtype=float)
        cfg = self.config
        zeta = np.maximum(z, 1e-9) / cfg.z_star_m
        core, radius, _, _ = core_profile_any(zeta, cfg.z_star_m)
        shape, _ = radial_shape_any(r * r / (radius * radius))
        return np.where(z > 0.0, cfg.w_star_mps * core * shape, 0.0)

    def core_updraft_mps(self, height_m: ArrayLike) -> np.ndarray:
        """w_core(z): the updraft on the centre line, m/s."""
        return self.updraft_mps(0.0, height_m)

    def thermal_radius_m(self, height_m: ArrayLike) -> np.ndarray:
        """R(z): the radius at which the updraft changes sign, m."""
        z = np.asarray(height_m, dtype=float)
        zeta = np.maximum(z, 1e-9) / self.config.z_star_m
        _, radius, _, _ = core_profile_any(zeta, self.config.z_star_m)
        return np.where(z > 0.0, radius, 0.0)

    def distance_to_centre_m(
        self, north_m: ArrayLike, east_m: ArrayLike, height_m: ArrayLike, t_s: float
    ) -> np.ndarray:
        """Horizontal distance from the (moving) centre line, m (in a field: from the
        nearest living thermal's)."""
        if self.field is not None:
            n, e, h = np.broadcast_arrays(*(np.asarray(a, float) for a in (north_m, east_m, height_m)))
            flat = [self.nearest_centre(a, b, c, t_s)[2] for a, b, c in zip(n.ravel(), e.ravel(), h.ravel())]
            return np.array(flat).reshape(n.shape)
        n0, e0 = self.config.centre_start_ne_m
        dn = np.asarray(north_m, float) - (n0 + self.drift_m(t_s) + self.lean * np.asarray(height_m, float))
        de = np.asarray(east_m, float) - e0
        return np.hypot(dn, de)

    def wind_ned_mps(self, north_m: ArrayLike, east_m: ArrayLike, height_m: ArrayLike, t_s: float) -> np.ndarray:
        """Wind velocity (north, east, down) in m/s at points and one time.

        Inputs broadcast against each other; the result has their shape plus a last axis
        of 3. This is the call the plants use to drive their atmosphere.
        """
        if self.field is not None:
            n, e, h = np.broadcast_arrays(*(np.asarray(a, float) for a in (north_m, east_m, height_m)))
            out = np.zeros((*n.shape, 3))
            flat = out.reshape(-1, 3)
            for k, (a, b, c) in enumerate(zip(n.ravel(), e.ravel(), h.ravel())):
                u_k, w_k, _, _ = self.wind_rates(a, b, c, t_s)
                flat[k] = (u_k, 0.0, -w_k)
            return out
        r = self.distance_to_centre_m(north_m, east_m, height_m, t_s)
        w = self.updraft_mps(r, height_m)
        out = np.empty((*w.shape, 3))
        out[..., 0] = self.wind_at_height_mps(height_m, t_s)
        out[..., 1] = 0.0
        out[..., 2] = -w
        return out

    # -- per-step fast path -----------------------------------------------------------
    def wind_rates(
        self,
        north_m: float,
        east_m: float,
        height_m: float,
        t_s: float,
        air_north_mps: float = 0.0,
        air_east_mps: float = 0.0,
        air_up_mps: float = 0.0,
    ) -> tuple[float, float, float, float]:
        """(u, w, du_dt, dw_dt) at one point, rates along the path of a body with the
        given air-relative velocity (see :func:`wind_at`)."""
        if self.field is not None:
            rows, _ = self._rows_at(t_s)
            return field_wind_at(
                self._kernel_params,
                rows,
                len(rows),
                self.field_size_m,
                self.horizontal_wind_mps(t_s),
                self.drift_m(t_s),
                self.drift_rate_mps(t_s),
                float(t_s),
                float(north_m),
                float(east_m),
                float(height_m),
                float(air_north_mps),
                float(air_east_mps),
                float(air_up_mps),
            )
        return wind_at(
            self._kernel_params,
            self.lean,
            self.horizontal_wind_mps(t_s),
            self.drift_m(t_s),
            self.drift_rate_mps(t_s),
            float(north_m),
            float(east_m),
            float(height_m),
            float(air_north_mps),
            float(air_east_mps),
            float(air_up_mps),
        )

    def gust_schedule(self, until_s: float) -> tuple[list[float], list[float]]:
        """The gust segments through time ``until_s``: the wind u_k of each segment and
        the drift X at its start (one segment, u, when gusts are off). Draws what is not
        drawn yet, in order, so the random stream is the same however it is asked."""
        self._segment(until_s)
        return self._seg_wind, self._seg_drift
