"""Wind sensitivity check: what an agent loses when its observation lies about the wind.

The paper reports that without u in the observation the agent soars less efficiently.
Whether a trained agent actually *uses* u and theta is measured here on the evaluation's
own seeded episodes: each is flown again with the agent told the wrong u (it flies in u,
its ``wind`` channel reads ``reported_wind_mps``) and again with theta = 0 in every
observation frame (as if always flying into the wind). Everything else is unchanged, so
the paired per-episode differences, variant minus normal, isolate what those channels are
worth to the agent (negative: a loss). A scripted controller ignores its observation and
must lose exactly nothing, which is the check's own test.

In the point-mass "air" formulation and on JSBSim, with a uniform wind and a thermal that
drifts with it, u and theta carry no physical information: an agent that loses there is
leaning on a channel it should not need. In the "paper" formulation they do matter.

:class:`WindCheckObservation` is a ``gymnasium.ObservationWrapper``: the env itself and
its default observation are untouched. The observation layout it edits is the one of
:mod:`thermalsoar.envs.observation`: ``1 + memory`` frames of the configured variables,
newest first, each scaled to [-1, 1] (theta by pi, wind as (u - 5)/5).
"""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Sequence
from typing import Any

import gymnasium as gym
import numpy as np

from thermalsoar.envs.errors import ConfigError
from thermalsoar.envs.observation import SCALES
from thermalsoar.envs.validation import check_number

#: the variants flown besides the normal evaluation, and the channel each needs
VARIANTS = {"wrong_u": "wind", "theta0": "theta"}
TITLES = {"wrong_u": "wrong u", "theta0": "theta = 0"}
MAX_REPORTED_MPS = 20.0


class WindCheckObservation(gym.ObservationWrapper):
    """Edits the wind and theta channels of every frame of an env's observation.

    Args:
        env: a ThermalSoaring env (or a wrapper of one).
        reported_wind_mps: the u the ``wind`` channel reports. The channel is shifted by
            (reported - flown mean u) / 5, so it reads the reported u wherever it would
            have read the flown one (gusts and a wind profile ride on top; a reading
            already clipped at 10 m/s stays clipped). None: unchanged.
        zero_theta: set theta to 0 (headwind) in every frame.
    """

    def __init__(self, env: gym.Env, reported_wind_mps: float | None = None, zero_theta: bool = False) -> None:
        super().__init__(env)
        cfg = env.unwrapped.config
        self._shape = (cfg.memory + 1, len(cfg.observation))
        self._wind = cfg.observation.index("wind") if "wind" in cfg.observation else None
        self._theta = cfg.observation.index("theta") if "theta" in cfg.observation else None
        if reported_wind_mps is not None:
            check_number("reported_wind_mps", reported_wind_mps, 0.0, MAX_REPORTED_MPS)
            if self._wind is None:
                raise ConfigError(f"reported_wind_mps needs 'wind' in the observation, got {list(cfg.observation)}")
        if zero_theta and self._theta is None:
            raise ConfigError(f"zero_theta needs 'theta' in the observation, got {list(cfg.observation)}")
        self.reported_wind_mps = None if reported_wind_mps is None else float(reported_wind_mps)
        self.zero_theta = bool(zero_theta)

    def observation(self, observation: np.ndarray) -> np.ndarray:
        x = np.array(observation, dtype=np.float32).reshape(self._shape)
        if self.reported_wind_mps is not None:
            shift = (self.reported_wind_mps - self.env.unwrapped.wind_mps) / SCALES["wind"][1]
            x[:, self._wind] = np.clip(x[:, self._wind] + shift, -1.0, 1.0)
        if self.zero_theta:
            x[:, self._theta] = 0.0
        return x.reshape(-1)


def variants_for(observation: Sequence[str]) -> list[str]:
    """The variants an observation allows (a channel it lacks cannot be falsified)."""
    names = [v for v, channel in VARIANTS.items() if channel in observation]
    if not names:
        raise ConfigError(f"--wind-check needs 'wind' or 'theta' in the observation, got {list(observation)}")
    return names


def variant_envs(env: gym.Env, reported_wind_mps: float, variants: Sequence[str]) -> dict[str, gym.Env]:
    """Wrappers of one env, one per variant (they share its plant; fly one at a time)."""
    out: dict[str, gym.Env] = {}
    for v in variants:
        if v == "wrong_u":
            out[v] = WindCheckObservation(env, reported_wind_mps=reported_wind_mps)
        elif v == "theta0":
            out[v] = WindCheckObservation(env, zero_theta=True)
        else:
            raise ConfigError(f"wind-check variant must be one of {list(VARIANTS)}, got {v!r}")
    return out


def training_midpoint_mps(model_path: str | None, env_options: dict[str, Any]) -> float:
    """Middle of the wind range an agent was trained on: over its curriculum's stages
    when its run config is found, else of the env options' (default) wind range."""
    if model_path:
        # lazy: loads numba, which importing this module does not need
        from thermalsoar.training.policies.policy import find_run_config

        cfg_path = find_run_config(model_path)
        if cfg_path is not None:
            # lazy: loads numba, which importing this module does not need
            from thermalsoar.training.config import load_config

            stages = load_config(cfg_path).curriculum
            return 0.5 * (min(s.u_min for s in stages) + max(s.u_max for s in stages))
    # lazy: loads numba, which importing this module does not need
    from thermalsoar.envs.config import EnvConfig

    lo, hi = EnvConfig().replace(**env_options).wind_range_mps
    return 0.5 * (lo + hi)


def reported_wind(value: str | float | None, model_path: str | None, env_options: dict[str, Any]) -> float | None:
    """The ``--wind-check`` value: None (off), "midpoint" (the training midpoint) or m/s."""
    if value is None:
        return None
    if value == "midpoint":
        return training_midpoint_mps(model_path, env_options)
    try:
        u = float(value)
    except (TypeError, ValueError):
        u = math.nan
    if not 0.0 <= u <= MAX_REPORTED_MPS:
        raise ConfigError(
            f"--wind-check must be a wind speed in [0, {MAX_REPORTED_MPS:g}] m/s "
            f"(or given alone: the training midpoint), got {value!r}"
        )
    return u


def _paired(base: dict[int, dict[str, Any]], other: dict[int, dict[str, Any]], key: str) -> tuple[float, float]:
    d = np.array([other[i][key] - base[i][key] for i in sorted(base)], float)
    se = float(np.std(d, ddof=1) / math.sqrt(len(d))) if len(d) > 1 else math.nan
    return float(np.mean(d)), se


def summarize(
    normal: list[dict[str, Any]],
    variant_rows: list[dict[str, Any]],
    winds: Sequence[float],
    reported_wind_mps: float,
    variants: Sequence[str],
) -> dict[str, Any]:
    """Per u: mean climb and eta normal and per variant, the paired differences (variant
    minus normal) and their standard errors (std of the differences / sqrt(n))."""
    table = []
    for u in map(float, winds):
        base = {r["index"]: r for r in normal if r["wind_mps"] == u}
        row: dict[str, Any] = {
            "wind_mps": u,
            "reported_wind_mps": reported_wind_mps,
            "episodes": len(base),
            "climb_normal_mps": float(np.mean([r["mean_climb_mps"] for r in base.values()])),
            "eta_normal": float(np.mean([r["eta"] for r in base.values()])),
        }
        for v in variants:
            other = {r["index"]: r for r in variant_rows if r["variant"] == v and r["wind_mps"] == u}
            if set(other) != set(base):
                raise RuntimeError(f"wind check {v} at u = {u}: episodes {sorted(other)} differ from {sorted(base)}")
            row[f"climb_{v}_mps"] = float(np.mean([r["mean_climb_mps"] for r in other.values()]))
            row[f"eta_{v}"] = float(np.mean([r["eta"] for r in other.values()]))
            row[f"d_climb_{v}_mps"], row[f"d_climb_{v}_se"] = _paired(base, other, "mean_climb_mps")
            row[f"d_eta_{v}"], row[f"d_eta_{v}_se"] = _paired(base, other, "eta")
            row[f"terminations_{v}"] = dict(Counter(r["termination"] for r in other.values()))
        table.append(row)
    keep = ("variant", "wind_mps", "index", "seed", "mean_climb_mps", "eta", "time_in_thermal_frac", "termination")
    return {
        "reported_wind_mps": reported_wind_mps,
        "variants": list(variants),
        "table": table,
        "episodes": [{k: r[k] for k in keep if k in r} for r in variant_rows],
    }


def csv_fields(variants: Sequence[str]) -> list[str]:
    """The columns the check adds to evaluation.csv."""
    fields = ["reported_wind_mps", "climb_normal_mps", "eta_normal"]
    for v in variants:
        fields += [
            f"climb_{v}_mps",
            f"d_climb_{v}_mps",
            f"d_climb_{v}_se",
            f"eta_{v}",
            f"d_eta_{v}",
            f"d_eta_{v}_se",
            f"terminations_{v}",
        ]
    return fields


def format_table(check: dict[str, Any]) -> str:
    """The printed table: per u, normal and each variant, with d +- standard error."""
    variants = check["variants"]
    cols = "| " + "climb ".ljust(8) + "d climb +- se".ljust(17) + " eta  ".ljust(8) + "d eta +- se".ljust(17)
    head1 = " " * 11 + "normal".ljust(16) + "".join("| " + TITLES[v].ljust(50) for v in variants)
    head2 = "   u    n  climb    eta   " + " " + cols * len(variants)
    lines = [
        f"wind check: wrong u = the wind channel reports {check['reported_wind_mps']:g} m/s; theta = 0 in "
        "every frame; d = variant - normal on the same episodes (+- standard error)",
        head1.rstrip(),
        head2.rstrip(),
    ]
    for r in check["table"]:
        cells = f"{r['wind_mps']:4.1f} {r['episodes']:4d}  {r['climb_normal_mps']:+.3f}  {r['eta_normal']:+.3f}  "
        for v in variants:
            cells += (
                f"| {r[f'climb_{v}_mps']:+.3f}  {r[f'd_climb_{v}_mps']:+.3f} +- {r[f'd_climb_{v}_se']:.3f}  "
                f"{r[f'eta_{v}']:+.3f}  {r[f'd_eta_{v}']:+.3f} +- {r[f'd_eta_{v}_se']:.3f}  "
            )
        lines.append(cells.rstrip())
    return "\n".join(lines)
