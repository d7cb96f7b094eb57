"""N point-mass gliders flown as arrays: the batched twin of :class:`PointMassPlant`.

Reinforcement learning on a CPU spends most of its time stepping envs one by one in
Python; flying N gliders per NumPy call removes that cost. The equations are the compiled
kernels of :mod:`thermalsoar.envs.pointmass_flight`, and
:class:`~thermalsoar.envs.pointmass.PointMassPlant` is a batch of one, so glider i flies
exactly as a single plant reset with the same initial condition and atmosphere.

Each glider has its own clock, wind and gust schedule (its own :class:`Atmosphere`), so
gliders can be reset independently, as a vectorised env's auto-reset needs. Within one
:meth:`PointMassBatch.advance` a glider that reaches the ground (in "air" also one that
completes a loop in pitch) stops at that substep, as the single plant does; one whose state leaves the valid
domain is flagged ``diverged`` and keeps its state from before the advance.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from thermalsoar.envs import pointmass_flight as flight
from thermalsoar.envs.aero import GliderParams, nominal_glider
from thermalsoar.envs.atmosphere import DRIFT_CODES, Atmosphere, ThermalConfig
from thermalsoar.envs.errors import ConfigError
from thermalsoar.envs.plant import InitialCondition, PlantState
from thermalsoar.envs.pointmass_dynamics import DYNAMICS
from thermalsoar.envs.starts import Starts
from thermalsoar.envs.thermal_field import N_COLS, nearest_rows_batch
from thermalsoar.envs.thermal_shape import base_drift_rows

TWO_PI = 2.0 * math.pi
_PLANT_FIELDS = tuple(f.name for f in dataclasses.fields(PlantState))


@dataclass(frozen=True)
class BatchState:
    """The :class:`PlantState` of every glider, one array of shape (n,) per field."""

    time_s: np.ndarray
    airspeed_mps: np.ndarray
    climb_mps: np.ndarray
    bank_rad: np.ndarray
    alpha_rad: np.ndarray
    beta_rad: np.ndarray
    pitch_rad: np.ndarray
    heading_rad: np.ndarray
    flight_path_rad: np.ndarray
    north_m: np.ndarray
    east_m: np.ndarray
    height_m: np.ndarray
    vel_north_mps: np.ndarray
    vel_east_mps: np.ndarray
    wind_north_mps: np.ndarray
    wind_east_mps: np.ndarray
    wind_down_mps: np.ndarray
    ground_contact: np.ndarray
    pitch_loop: np.ndarray
    aero_alpha_rad: np.ndarray
    #: the glider's flight model left its valid domain in the last advance (reset it)
    diverged: np.ndarray

    @property
    def ground_speed_mps(self) -> np.ndarray:
        return np.hypot(self.vel_north_mps, self.vel_east_mps)

    @property
    def ground_course_rad(self) -> np.ndarray:
        return np.arctan2(self.vel_east_mps, self.vel_north_mps) % TWO_PI

    def row(self, i: int) -> PlantState:
        """Glider i's state as the single plant reports it."""
        values = {}
        for name in _PLANT_FIELDS:
            v = getattr(self, name)[i]
            values[name] = bool(v) if v.dtype == bool else float(v)
        return PlantState(**values)


class PointMassBatch:
    """N point-mass gliders of one glider type, formulation and thermal configuration
    (each with its own wind, gusts and clock).

    Args:
        glider: mass and geometry, shared by all gliders.
        n: number of gliders.
        dynamics: "paper" or "air" (see :mod:`~thermalsoar.envs.pointmass_dynamics`).
        step_s: RK4 step, s (0.1 s keeps the still-air steady states exact to 1e-6); with
            ``tolerance`` the first adaptive step.
        tolerance: None: fixed RK4 steps of ``step_s``; a number: adaptive Dormand-Prince
            5(4) steps holding each step's error under ``tolerance * (1 + |x|)`` per state
            component (relative and absolute at once): fewer derivative evaluations where
            the flight is smooth, small steps where it is not (a pull-up to near-zero speed).
    """

    def __init__(
        self,
        glider: GliderParams | None = None,
        n: int = 1,
        dynamics: str = "paper",
        step_s: float = 0.1,
        tolerance: float | None = None,
    ) -> None:
        if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or not 1 <= n <= 1_000_000:
            raise ConfigError(f"n must be an integer in [1, 1000000], got {n!r}")
        if dynamics not in DYNAMICS:
            raise ConfigError(f"dynamics must be one of {list(DYNAMICS)}, got {dynamics!r}")
        if isinstance(step_s, bool) or not isinstance(step_s, (int, float)) or not (1e-4 <= step_s <= 1.0):
            raise ConfigError(f"step_s must be in [1e-4, 1.0] s, got {step_s!r}")
        if tolerance is not None and (
            isinstance(tolerance, bool) or not isinstance(tolerance, (int, float)) or not (1e-12 <= tolerance <= 1e-2)
        ):
            raise ConfigError(f"tolerance must be None or in [1e-12, 1e-2], got {tolerance!r}")
        self.tolerance = None if tolerance is None else float(tolerance)
        self.glider = glider if glider is not None else nominal_glider()
        self.n = int(n)
        self.dynamics = dynamics
        self.step_s = float(step_s)
        self._dyn = DYNAMICS.index(dynamics)
        self._gp = self.glider.kernel_params()
        n = self.n
        self._x = np.zeros((n, 6))
        self._t = np.zeros(n)
        self._gamma0 = np.zeros(n)
        self._u_ref = np.zeros(n)  # reference-height wind now (piecewise constant)
        self._lean = np.zeros(n)
        self._cmd = np.zeros((n, 3))
        self._h_next = np.full(n, self.step_s)  # each glider's next adaptive step, s
        self._status = np.zeros(n, dtype=np.int64)
        self._diverged = np.zeros(n, dtype=bool)
        self._active = np.ones(n, dtype=bool)
        self._gusty = np.zeros(n, dtype=np.bool_)
        self._seg_u = np.zeros((n, 4))
        self._seg_d = np.zeros((n, 4))
        self._nseg = np.ones(n, dtype=np.int64)
        self._out = np.zeros((n, len(flight.OUTPUTS)))
        # field rows per glider (nfld 0: the single thermal), valid through fld_until
        self._fld = np.zeros((n, 1, N_COLS))
        self._fld_ids = np.zeros((n, 1), dtype=np.int64)  # the instance id of each row
        self._nfld = np.zeros(n, dtype=np.int64)
        self._fld_until = np.full(n, -np.inf)
        self._field_size = 0.0
        self._atms: list[Atmosphere | None] = [None] * n
        self._unreset = n  # gliders not reset yet
        self._all_rows = np.arange(n, dtype=np.int64)
        self._config: ThermalConfig | None = None
        self._th: tuple[float, ...] = ()
        self.state: BatchState | None = None

    @property
    def atmospheres(self) -> list[Atmosphere | None]:
        """Each glider's atmosphere (None before its first reset)."""
        return list(self._atms)

    # -- reset and commands ------------------------------------------------------------
    def reset(self, index: int, initial: InitialCondition, atmosphere: Atmosphere) -> None:
        """Start glider ``index`` on a new flight; the others are untouched.

        In "paper" the initial speed, flight path and heading are of the ground velocity.
        """
        self.reset_many([index], [initial], [atmosphere])

    def reset_many(
        self, indices: Sequence[int], initials: Sequence[InitialCondition], atmospheres: Sequence[Atmosphere]
    ) -> None:
        """:meth:`reset` for several gliders at once (one state refresh for all)."""
        for index, ic, atmosphere in zip(indices, initials, atmospheres, strict=True):
            self._reset_one(
                int(index),
                (ic.north_m, ic.east_m, ic.height_m, ic.airspeed_mps, ic.flight_path_rad, ic.heading_rad),
                float(ic.time_s),
                float(ic.bank_rad),
                float(ic.alpha_rad),
                atmosphere,
            )
        self._refresh_rows(indices)

    def reset_starts(self, indices: Sequence[int], starts: Starts) -> None:
        """:meth:`reset_many` from a :class:`~thermalsoar.envs.starts.Starts` (at time 0):
        the batched env's resets, with no per-glider InitialCondition."""
        rows = np.stack(
            [
                starts.north_m,
                starts.east_m,
                starts.height_m,
                starts.airspeed_mps,
                starts.flight_path_rad,
                starts.heading_rad,
            ],
            axis=1,
        ).tolist()
        banks, alphas = starts.bank_rad.tolist(), starts.alpha_rad.tolist()
        for j, index in enumerate(indices):
            self._reset_one(int(index), rows[j], 0.0, banks[j], alphas[j], starts.atmospheres[j])
        self._refresh_rows(indices)

    def _refresh_rows(self, indices: Sequence[int]) -> None:
        # before every glider has been reset the others' figures are not computed yet
        self._refresh(None if self._unreset else np.asarray(indices, dtype=np.int64).reshape(-1))

    def _reset_one(
        self, i: int, x0: Sequence[float], t0: float, bank_rad: float, alpha_rad: float, atmosphere: Atmosphere
    ) -> None:
        if not 0 <= i < self.n:
            raise IndexError(f"glider index {i} out of range [0, {self.n})")
        cfg = atmosphere.config
        if self._config is None:
            self._config = cfg
            self._th = cfg.kernel_params()
            self._field_size = cfg.field.size_m if cfg.field is not None else 0.0
        elif cfg is not self._config and cfg != self._config:
            raise ConfigError("every glider of a batch must fly the same thermal configuration (the wind may differ)")
        if self._atms[i] is None:
            self._unreset -= 1
        self._atms[i] = atmosphere
        self._x[i] = x0
        self._t[i] = t0
        self._gamma0[i] = x0[4]
        self._lean[i] = atmosphere.lean
        self._gusty[i] = cfg.gust_std_mps > 0.0
        self._u_ref[i] = atmosphere.horizontal_wind_mps(t0 + 1e-9)
        self._nseg[i] = 0
        self._load_schedule(i, t0)
        self._nfld[i] = 0
        self._fld_until[i] = -np.inf
        if atmosphere.field is not None:
            self._load_field(i, t0, 0.0)
        self._cmd[i] = (bank_rad, alpha_rad, 0.0)
        self._h_next[i] = self.step_s
        self._diverged[i] = False

    def set_commands(self, bank_rad: np.ndarray, alpha_rad: np.ndarray, sideslip_rad: np.ndarray) -> None:
        """Commanded bank, AoA and sideslip of every glider (arrays of shape (n,)), rad;
        held until the next call. Non-finite commands raise ValueError."""
        cmd = np.empty((self.n, 3))
        for j, c in enumerate((bank_rad, alpha_rad, sideslip_rad)):
            a = np.asarray(c, dtype=float).reshape(-1)
            if a.shape != (self.n,):
                raise ValueError(f"commands must have shape ({self.n},), got {a.shape}")
            cmd[:, j] = a
        if not np.all(np.isfinite(cmd)):
            raise ValueError("commands must be finite")
        self._cmd = cmd

    # -- flight --------------------------------------------------------------------------
    def _load_schedule(self, i: int, until_s: float) -> None:
        """Copy glider i's gust schedule through ``until_s`` into the kernel's arrays
        (drawing what is still undrawn, in the order a single plant would)."""
        atmosphere = self._atms[i]
        if atmosphere is None:
            raise RuntimeError(f"glider {i} has no atmosphere: reset() it first")
        winds, drifts = atmosphere.gust_schedule(until_s)
        k = len(winds)
        if k == self._nseg[i]:
            return
        if k > self._seg_u.shape[1]:
            grow = max(k, 2 * self._seg_u.shape[1])
            self._seg_u = np.pad(self._seg_u, ((0, 0), (0, grow - self._seg_u.shape[1])))
            self._seg_d = np.pad(self._seg_d, ((0, 0), (0, grow - self._seg_d.shape[1])))
        self._seg_u[i, :k] = winds
        self._seg_d[i, :k] = drifts[:k]
        self._nseg[i] = k

    #: how far ahead a glider's field rows reach when they are loaded, s
    FIELD_WINDOW_S = 30.0

    def _load_field(self, i: int, t_s: float, duration_s: float) -> None:
        """Glider i's field rows of the thermals alive over [t, t + max(duration, window)]."""
        until = t_s + max(duration_s, self.FIELD_WINDOW_S)
        atmosphere = self._atms[i]
        if atmosphere is None:
            raise RuntimeError(f"glider {i} has no atmosphere: reset() it first")
        rows, ids = atmosphere.field_rows(t_s, until)
        m = rows.shape[0]
        if m > self._fld.shape[1]:
            grow = max(m, 2 * self._fld.shape[1]) - self._fld.shape[1]
            self._fld = np.pad(self._fld, ((0, 0), (0, grow), (0, 0)))
            self._fld_ids = np.pad(self._fld_ids, ((0, 0), (0, grow)))
        self._fld[i, :m] = rows
        self._fld_ids[i, :m] = ids
        self._nfld[i] = m
        self._fld_until[i] = until

    def nearest_field_thermals(
        self,
        rows: np.ndarray | slice,
        drift_m: np.ndarray,
        time_s: np.ndarray,
        north_m: np.ndarray,
        east_m: np.ndarray,
        height_m: np.ndarray,
    ) -> tuple[np.ndarray, np.ndarray]:
        """(north, east, distance) of the nearest living thermal of each glider of ``rows``
        in a field, from the thermal rows the batch holds for its kernels; positions
        relative to the field's origin (thermal_field.nearest_rows_batch), shape (len, 3);
        and that thermal's instance id (Atmosphere.nearest_centre's), shape (len,)."""
        out = np.empty((len(north_m), 4))
        nearest_rows_batch(
            self._fld[rows], self._nfld[rows], self._field_size, drift_m, time_s, north_m, east_m, height_m, out
        )
        ids = self._fld_ids[rows][np.arange(len(north_m)), out[:, 3].astype(np.int64)]
        return out[:, :3], ids

    def base_drift(self, rows: np.ndarray | slice, time_s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """X(t) and dX/dt of the thermal base of each glider of ``rows`` at ``time_s`` (m,
        m/s), the plant kernel's own drift (thermal_shape.base_drift_rows), shape (len,)."""
        cfg = self._config
        if cfg is None:
            raise RuntimeError("reset() every glider of the batch before asking for its thermal's drift")
        time_s = np.ascontiguousarray(time_s, dtype=float)
        gusty = self._gusty[rows]
        period = cfg.gust_period_s
        short = gusty & (time_s + 1e-9 >= self._nseg[rows] * period)  # schedules not drawn that far yet
        if short.any():
            idx = np.arange(self.n)[rows]
            for j in np.flatnonzero(short):
                self._load_schedule(int(idx[j]), float(time_s[j]) + 1e-9)
        out = np.empty((time_s.size, 2))
        code, speed = DRIFT_CODES[cfg.drift], cfg.drift_speed_mps
        seg_u, seg_d, nseg = self._seg_u[rows], self._seg_d[rows], self._nseg[rows]
        base_drift_rows(time_s, code, speed, gusty, period, seg_u, seg_d, nseg, out)
        return out[:, 0], out[:, 1]

    def advance(self, duration_s: float) -> BatchState:
        """Fly every glider for ``duration_s`` seconds (each stops early at ground
        contact or a completed loop in pitch) and return the new states."""
        if self._unreset:
            raise RuntimeError("reset() every glider of the batch before advancing it")
        if self._diverged.any():
            bad = np.flatnonzero(self._diverged).tolist()
            raise RuntimeError(f"gliders {bad} diverged: reset them before advancing the batch")
        n_steps = max(1, round(duration_s / self.step_s))
        h = duration_s / n_steps
        for i in np.flatnonzero(self._gusty):  # the schedule the whole advance may ask for
            self._load_schedule(int(i), float(self._t[i]) + duration_s + 1e-9)
        if self._field_size > 0.0:  # field rows covering the whole advance
            for i in np.flatnonzero(self._t + duration_s > self._fld_until):
                self._load_field(int(i), float(self._t[i]), duration_s + 1e-9)
        cfg = self._config
        if cfg is None:  # set by the first reset (and every glider has been reset)
            raise RuntimeError("reset() every glider of the batch before advancing it")
        flight.advance_gliders(
            self._x,
            self._t,
            self._gamma0,
            self._u_ref,
            self._lean,
            self._cmd,
            self._active,
            self._status,
            n_steps,
            h,
            self._dyn,
            self._gp,
            self._th,
            DRIFT_CODES[cfg.drift],
            cfg.drift_speed_mps,
            self._gusty,
            cfg.gust_period_s,
            self._seg_u,
            self._seg_d,
            self._nseg,
            self._fld,
            self._nfld,
            self._field_size,
            0.0 if self.tolerance is None else self.tolerance,
            self._h_next,
        )
        self._diverged = self._status == flight.DIVERGED
        self._refresh()
        if self.state is None:  # _refresh() has just set it
            raise RuntimeError("the batch's state was not computed")
        return self.state

    def _refresh(self, rows: np.ndarray | None = None) -> None:
        """A new :attr:`state`, its figures computed again for ``rows`` (None: every
        glider; a reset changes only its own gliders)."""
        cfg = self._config
        if cfg is None:  # set by the first reset
            raise RuntimeError("reset() a glider of the batch before computing its state")
        flight.glider_outputs(
            self._x,
            self._t,
            self._u_ref,
            self._lean,
            self._cmd,
            self._dyn,
            self._th,
            DRIFT_CODES[cfg.drift],
            cfg.drift_speed_mps,
            self._gusty,
            cfg.gust_period_s,
            self._seg_u,
            self._seg_d,
            self._nseg,
            self._fld,
            self._nfld,
            self._field_size,
            self._out,
            self._all_rows if rows is None else rows,
        )
        x, o = self._x, self._out
        cols = {name: o[:, j].copy() for j, name in enumerate(flight.OUTPUTS)}
        updraft = cols.pop("updraft_mps")
        self.state = BatchState(
            time_s=self._t.copy(),
            bank_rad=self._cmd[:, 0].copy(),
            alpha_rad=self._cmd[:, 1].copy(),
            beta_rad=self._cmd[:, 2].copy(),
            north_m=x[:, 0].copy(),
            east_m=x[:, 1].copy(),
            height_m=x[:, 2].copy(),
            wind_east_mps=np.zeros(self.n),
            wind_down_mps=-updraft,
            ground_contact=x[:, 2] <= 0.0,
            pitch_loop=np.abs(x[:, 4] - self._gamma0) >= TWO_PI,
            diverged=self._diverged.copy(),
            **cols,
        )
