"""Soaring efficiency (paper Eq. 1) and per-episode figures.

    eta = (v_agent - v_base) / (v_opt - v_base)

v_base is the best straight still-air glide (the least sink over angle of attack at zero
bank); v_opt the best steady circle centred on the thermal at the start height (the
still-air steady turn at (sigma, alpha), flown in air that rises at w(radius, z), best
over bank and AoA within their limits, the paper's Supplementary Note 2). Both are
computed for whatever glider and thermal a run uses, never typed in.

Steady state of Eq. 2 in still air at constant (sigma, alpha)::

    tan(gamma) = -(C_D / C_L) / cos(sigma)
    V^2        = 2 m g cos(gamma) / (rho S C_L cos(sigma))
    v_z        = V sin(gamma),   radius = V^2 cos(gamma) / (g tan(sigma))
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import asdict, dataclass
from typing import Any, overload

import numpy as np

from thermalsoar.envs.aero import G_MPS2, RHO_KGPM3, GliderParams
from thermalsoar.envs.atmosphere import Atmosphere, ThermalConfig
from thermalsoar.envs.jit import jit


@dataclass(frozen=True)
class SteadyState:
    bank_rad: float
    alpha_rad: float
    airspeed_mps: float
    flight_path_rad: float
    sink_mps: float  # still-air v_z (negative)
    radius_m: float  # inf for straight flight
    climb_mps: float  # v_z in the thermal (= sink_mps when no thermal)

    def as_dict(self) -> dict[str, float]:
        d = asdict(self)
        d["bank_deg"] = math.degrees(self.bank_rad)
        d["alpha_deg"] = math.degrees(self.alpha_rad)
        return d


def steady_turn(glider: GliderParams, bank_rad: np.ndarray | float, alpha_rad: np.ndarray | float):
    """Still-air steady state: (V, gamma, v_z, radius), vectorised; NaN where C_L <= 0."""
    sigma = np.asarray(bank_rad, dtype=float)
    alpha = np.asarray(alpha_rad, dtype=float)
    cl, cd, _ = glider.coefficients(alpha, 0.0)
    cl = np.where(cl > 1e-6, cl, np.nan)
    gamma = np.arctan(-(cd / cl) / np.cos(sigma))
    v = np.sqrt(2.0 * glider.mass_kg * G_MPS2 * np.cos(gamma) / (RHO_KGPM3 * glider.wing_area_m2 * cl * np.cos(sigma)))
    vz = v * np.sin(gamma)
    with np.errstate(divide="ignore"):
        radius = np.where(np.abs(sigma) > 1e-9, v * v * np.cos(gamma) / (G_MPS2 * np.abs(np.tan(sigma))), np.inf)
    return v, gamma, vz, radius


def _grid_best(values: np.ndarray) -> tuple[np.intp, ...]:
    return np.unravel_index(np.nanargmax(values), values.shape)


def best_glide(glider: GliderParams, alpha_limit_rad: float = math.radians(30.0)) -> SteadyState:
    """v_base: the least still-air sink in straight flight (bank 0), over AoA."""
    lo, hi = math.radians(-2.4), alpha_limit_rad
    best = None
    for _ in range(3):  # coarse grid, then two refinements around the best
        alphas = np.linspace(lo, hi, 401)
        _, _, vz, _ = steady_turn(glider, 0.0, alphas)
        i = int(np.nanargmax(vz))
        best = alphas[i]
        span = (hi - lo) / 40
        lo, hi = max(best - span, math.radians(-2.4)), min(best + span, alpha_limit_rad)
    if best is None:  # the loop above always sets it
        raise RuntimeError("best_glide searched no angle of attack")
    v, gamma, vz, _ = steady_turn(glider, 0.0, best)
    return SteadyState(0.0, float(best), float(v), float(gamma), float(vz), math.inf, float(vz))


def best_circle(
    glider: GliderParams,
    thermal: ThermalConfig,
    height_m: float = 500.0,
    bank_limit_rad: float = math.radians(50.0),
    alpha_limit_rad: float = math.radians(30.0),
) -> SteadyState:
    """v_opt: the best steady circle centred on the thermal at ``height_m``."""
    atm = Atmosphere(thermal, 0.0)
    s_lo, s_hi = math.radians(0.5), bank_limit_rad
    a_lo, a_hi = math.radians(-2.4), alpha_limit_rad
    for _ in range(4):
        sig = np.linspace(s_lo, s_hi, 121)[:, None]
        alp = np.linspace(a_lo, a_hi, 121)[None, :]
        _, _, vz, radius = steady_turn(glider, sig, alp)
        climb = vz + atm.updraft_mps(radius, height_m)
        i, j = _grid_best(climb)
        bs, ba = float(sig[i, 0]), float(alp[0, j])
        ds, da = (s_hi - s_lo) / 20, (a_hi - a_lo) / 20
        s_lo, s_hi = max(bs - ds, math.radians(0.5)), min(bs + ds, bank_limit_rad)
        a_lo, a_hi = max(ba - da, math.radians(-2.4)), min(ba + da, alpha_limit_rad)
    v, gamma, vz, radius = steady_turn(glider, bs, ba)
    climb = float(vz + atm.updraft_mps(radius, height_m))
    return SteadyState(bs, ba, float(v), float(gamma), float(vz), float(radius), climb)


@dataclass(frozen=True)
class EfficiencyBounds:
    """v_base and v_opt of one glider in one thermal."""

    v_base_mps: float
    v_opt_mps: float
    glide: SteadyState
    circle: SteadyState

    @overload
    def eta(self, climb_mps: float) -> float: ...

    @overload
    def eta(self, climb_mps: np.ndarray) -> np.ndarray: ...

    def eta(self, climb_mps: float | np.ndarray) -> float | np.ndarray:
        return (climb_mps - self.v_base_mps) / (self.v_opt_mps - self.v_base_mps)


def efficiency_bounds(
    glider: GliderParams,
    thermal: ThermalConfig,
    height_m: float = 500.0,
    bank_limit_rad: float = math.radians(50.0),
    alpha_limit_rad: float = math.radians(30.0),
) -> EfficiencyBounds:
    glide = best_glide(glider, alpha_limit_rad)
    circle = best_circle(glider, thermal, height_m, bank_limit_rad, alpha_limit_rad)
    return EfficiencyBounds(glide.climb_mps, circle.climb_mps, glide, circle)


#: the episode endings that fly the whole episode; every other ending is an early end
FULL_EPISODE_ENDINGS = ("time_limit",)


@dataclass(frozen=True)
class EpisodeSummary:
    """The per-episode figures of the paper's evaluation.

    ``mean_climb_mps`` and ``eta`` are over the whole episode (``episode_s``), so an
    episode that ends early can never score above one that flies to the end: an early
    end (a crash, a loop, a diverged or a stalled flight) counts as the loss of the
    aircraft, its start height lost over the episode, which is exactly a crash's figure
    and below that of any flight that is still in the air at the end.
    ``flown_climb_mps`` is the climb over the time actually flown, for analysis only.
    """

    wind_mps: float
    duration_s: float
    mean_climb_mps: float
    eta: float
    time_in_thermal_frac: float
    mean_distance_m: float
    termination: str
    episode_return: float
    flown_climb_mps: float
    ended_early: bool
    #: the height at the start and at the last sample, m
    start_height_m: float = math.nan
    final_height_m: float = math.nan
    #: thermals (instances) the glider used: gained USED_GAIN_M in one stay within
    #: in_thermal_m of them (:func:`thermals_used`; the single thermal is 0 or 1)
    thermals_used: int = 0

    def as_dict(self) -> dict[str, float | str | bool]:
        # a shallow copy (the fields are plain numbers and a string): dataclasses.asdict's
        # deep copy cost 90 us per episode, which a thousand-env batch pays every step
        return dict(self.__dict__)


#: height gained in one stay near a thermal for it to count as used, m
USED_GAIN_M = 30.0


def thermals_used(
    thermal_ids: Sequence[float] | np.ndarray,
    distances_m: Sequence[float] | np.ndarray,
    heights_m: Sequence[float] | np.ndarray,
    in_thermal_m: float,
    gain_m: float = USED_GAIN_M,
) -> int:
    """Distinct thermals (instances) in which the glider gained ``gain_m`` in one stay
    within ``in_thermal_m`` of them: the field task's "thermals used"."""
    return int(
        _thermals_used(
            np.asarray(thermal_ids, float),
            np.asarray(distances_m, float),
            np.asarray(heights_m, float),
            float(in_thermal_m),
            float(gain_m),
        )
    )


@jit
def _thermals_used(ids, d, h, in_thermal_m, gain_m):  # compiled: every ended episode of a batch pays it
    used = np.empty(ids.shape[0])
    n_used = 0
    inside = False
    current, low = 0.0, 0.0
    for k in range(ids.shape[0]):
        if d[k] > in_thermal_m:
            inside = False
            continue
        if not inside or ids[k] != current:
            inside, current, low = True, ids[k], h[k]
        low = min(low, h[k])
        if h[k] - low >= gain_m:
            seen = False
            for j in range(n_used):
                if used[j] == current:
                    seen = True
            if not seen:
                used[n_used] = current
                n_used += 1
    return n_used


def summarize_episodes(
    heights_m: np.ndarray,
    distances_m: np.ndarray,
    times_s: np.ndarray,
    lengths: np.ndarray,
    bounds: EfficiencyBounds,
    winds_mps: np.ndarray,
    terminations: Sequence[str],
    episode_returns: np.ndarray,
    in_thermal_m: float = 80.0,
    episode_s: float | None = None,
    thermal_ids: np.ndarray | None = None,
) -> list[dict[str, float | str | bool]]:
    """The figures of k episodes at once, as :meth:`EpisodeSummary.as_dict` dicts.

    Row j of the (k, L) sample arrays holds episode j's first ``lengths[j]`` samples (the
    start sample first; the rest is padding). ``episode_s`` is the episode's full length
    (default: the time flown); ``thermal_ids`` (k, L), the nearest thermal's instance id
    at each sample (None: the single thermal, id 0). A flight that lasts it has the height gained over that time
    as its mean climb, which agrees with the sum of the per-step climb rewards; one that
    ends early (``termination`` not in :data:`FULL_EPISODE_ENDINGS`) has ``-start height /
    episode_s`` (see EpisodeSummary).
    """
    h, d, t = (np.atleast_2d(np.asarray(a, float)) for a in (heights_m, distances_m, times_s))
    n = np.asarray(lengths, dtype=np.int64)
    k = len(n)
    rows = np.arange(k)
    last = n - 1
    duration = np.where(n > 1, t[rows, last] - t[:, 0], 0.0)
    gained = h[rows, last] - h[:, 0]
    flown = np.divide(gained, duration, out=np.zeros(k), where=duration > 0)
    full_s = duration if episode_s is None else np.full(k, float(episode_s))
    early = np.array([name not in FULL_EPISODE_ENDINGS for name in terminations], dtype=bool)
    lost = np.divide(-h[:, 0], full_s, out=np.zeros(k), where=full_s > 0)
    climb = np.where(early & (full_s > 0), lost, flown)
    eta = bounds.eta(climb)
    # the distances after the start (the start alone for an episode of one sample)
    width = d.shape[1]
    after = (np.arange(width)[None, :] >= 1) & (np.arange(width)[None, :] < n[:, None])
    after[n <= 1, 0] = True
    count = after.sum(axis=1)
    inside = ((d <= in_thermal_m) & after).sum(axis=1) / count
    mean_d = np.where(after, d, 0.0).sum(axis=1) / count
    ids = np.zeros(h.shape) if thermal_ids is None else np.atleast_2d(np.asarray(thermal_ids, float))
    out: list[dict[str, float | str | bool]] = []
    for j, name in enumerate(terminations):
        used = thermals_used(ids[j, : n[j]], d[j, : n[j]], h[j, : n[j]], in_thermal_m)
        out.append(
            {
                "wind_mps": float(winds_mps[j]),
                "duration_s": float(duration[j]),
                "mean_climb_mps": float(climb[j]),
                "eta": float(eta[j]),
                "time_in_thermal_frac": float(inside[j]),
                "mean_distance_m": float(mean_d[j]),
                "termination": name,
                "episode_return": float(episode_returns[j]),
                "flown_climb_mps": float(flown[j]),
                "ended_early": bool(early[j]),
                "start_height_m": float(h[j, 0]),
                "final_height_m": float(h[j, last[j]]),
                "thermals_used": used,
            }
        )
    return out


def summarize_episode(
    heights_m: Sequence[float],
    distances_m: Sequence[float],
    times_s: Sequence[float],
    bounds: EfficiencyBounds,
    wind_mps: float,
    termination: str,
    episode_return: float,
    in_thermal_m: float = 80.0,
    episode_s: float | None = None,
    thermal_ids: Sequence[float] | None = None,
) -> EpisodeSummary:
    """Figures of one episode from its samples (the start sample first): one row of
    :func:`summarize_episodes`."""
    n = len(heights_m)
    row: dict[str, Any] = summarize_episodes(
        np.asarray(heights_m, float)[None],
        np.asarray(distances_m, float)[None],
        np.asarray(times_s, float)[None],
        np.array([n]),
        bounds,
        np.array([wind_mps]),
        [termination],
        np.array([episode_return]),
        in_thermal_m,
        episode_s,
        None if thermal_ids is None else np.asarray(thermal_ids, float)[None],
    )[0]
    return EpisodeSummary(**row)
