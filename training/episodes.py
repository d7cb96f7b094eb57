"""One episode, flown one way: the runner and the seeding of ``fly``, ``evaluate`` and ``compare``.

Every command that flies a policy through the env goes through :func:`run_episode`, and
every seeded episode gets its seed from :func:`episode_seed`, so the same base seed, wind
speed and episode number give the same start whichever command flies it (``fly --seed 0
--wind-mps 3`` starts its first episode where ``evaluate --seed 0 --wind-mps 3`` does).

Episode ``i`` at wind ``u`` is reset with a seed derived only from (base seed, u, i):
two agents evaluated with the same base seed meet exactly the same starts and can be
compared episode by episode, and the agents' shipped evaluation tables reproduce.

An evaluation keeps one row per episode (:func:`episode_row`, with the recorded samples
of the figures and the viewer when asked) and flies them on :func:`worker_count` processes;
``evaluate``, its ``--task`` mode and the training monitors share both from here.
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from thermalsoar.envs.errors import ConfigError

#: what flies an env: (observation, info) -> action (a model, a scripted controller, ONNX,
#: a residual policy); the one name of that type in the project
Policy = Callable[[np.ndarray, dict[str, Any]], np.ndarray]
#: called with (observation, info) after the reset and after every step
Observer = Callable[[np.ndarray, dict[str, Any]], None]


def episode_seed(base_seed: int, wind_mps: float, episode: int) -> int:
    """Seed of episode ``episode`` at wind ``wind_mps``: the same for every agent and command.

    Any finite u is accepted (the env flies u < 0 as a wind towards the south); the seeds
    of u >= 0 are those the shipped evaluation tables were made with.
    """
    if isinstance(base_seed, bool) or not isinstance(base_seed, (int, np.integer)) or base_seed < 0:
        raise ConfigError(f"seed must be an integer >= 0, got {base_seed!r}")
    if isinstance(episode, bool) or not isinstance(episode, (int, np.integer)) or episode < 0:
        raise ConfigError(f"episode must be an integer >= 0, got {episode!r}")
    if isinstance(wind_mps, bool) or not isinstance(wind_mps, (int, float, np.number)) or not math.isfinite(wind_mps):
        raise ConfigError(f"wind speed must be a finite number (m/s), got {wind_mps!r}")
    milli = round(float(wind_mps) * 1000)
    # SeedSequence takes non-negative words only; a trailing 1 keeps -u apart from +u
    entropy = [int(base_seed), milli, int(episode)] if milli >= 0 else [int(base_seed), -milli, int(episode), 1]
    return int(np.random.SeedSequence(entropy).generate_state(1)[0])


def episode_plan(base_seed: int, winds_mps: Sequence[float], episodes: int) -> list[tuple[float, int, int]]:
    """(u, episode, seed) of every episode, all episodes of one u after another."""
    if isinstance(episodes, bool) or not isinstance(episodes, (int, np.integer)) or episodes < 1:
        raise ConfigError(f"episodes must be an integer >= 1, got {episodes!r}")
    if not len(winds_mps):
        raise ConfigError("give at least one wind speed")
    return [(float(u), i, episode_seed(base_seed, u, i)) for u in winds_mps for i in range(int(episodes))]


def run_episode(
    env: Any, policy: Policy, seed: int, options: dict[str, Any] | None = None, observe: Observer | None = None
) -> tuple[dict[str, Any], dict[str, list[float]]]:
    """Fly one seeded episode with ``policy(obs, info) -> action`` until it ends.

    Returns the episode's summary (``info["episode_summary"]`` plus the seed and the spread
    of bank and AoA over its decisions) and its trajectory (the env's per-sample record:
    time, position, distance, climb, bank, AoA, thermal centre). ``env`` may be wrapped
    (the wind check's observation wrappers); ``observe(obs, info)`` sees the reset's
    observation and every step's, for callers that keep more than the trajectory.
    """
    obs, info = env.reset(seed=int(seed), options=options)
    if observe is not None:
        observe(obs, info)
    banks, alphas = [], []
    while True:
        obs, _, terminated, truncated, info = env.step(policy(obs, info))
        banks.append(info["bank_rad"])
        alphas.append(info["alpha_rad"])
        if observe is not None:
            observe(obs, info)
        if terminated or truncated:
            break
    summary = dict(info["episode_summary"])
    summary.update(
        seed=int(seed), bank_std_deg=float(np.degrees(np.std(banks))), alpha_std_deg=float(np.degrees(np.std(alphas)))
    )
    return summary, env.unwrapped.trajectory


#: what a recorded episode keeps of the env's trajectory (the figures' and the viewer's)
VIEW_KEYS = (
    "time_s",
    "north_m",
    "east_m",
    "height_m",
    "climb_mps",
    "bank_rad",
    "alpha_rad",
    "distance_m",
    "centre_north_m",
    "centre_east_m",
)


class _Samples:
    """Per-step samples of a recorded episode (the figures' positions, climb and theta)."""

    def __init__(self, env: Any) -> None:
        obs = env.unwrapped.config.observation
        self.theta_i = obs.index("theta") if "theta" in obs else None
        self.rel: list = []
        self.climbs: list[float] = []
        self.thetas: list[float] = []
        self.commands: list[tuple[float, float]] = []  # one per trajectory sample, for the viewer

    def __call__(self, obs: np.ndarray, info: dict[str, Any]) -> None:
        if info["termination"] != "diverged":  # a diverged step records no trajectory sample
            self.commands.append((float(info["commands_rad"][0]), float(info["commands_rad"][1])))
        if "reward_terms" not in info:  # the reset's observation: the figures show decisions only
            return
        self.rel.append(info["relative_position_ne_m"])
        self.climbs.append(info["climb_mps"])
        self.thetas.append(float(obs[self.theta_i]) * 180.0 if self.theta_i is not None else math.nan)


def episode_row(env: Any, act: Policy, wind_mps: float, seed: int, record: bool = False) -> dict[str, Any]:
    """One seeded episode at u = ``wind_mps``: its summary (and samples when ``record``)."""
    samples = _Samples(env) if record else None
    row, tr = run_episode(env, act, seed, {"wind_mps": float(wind_mps)}, samples)
    if samples is not None:
        trajectory = {k: list(map(float, tr[k])) for k in VIEW_KEYS}
        trajectory["bank_cmd_rad"], trajectory["alpha_cmd_rad"] = (list(c) for c in zip(*samples.commands))
        row["samples"] = {
            "relative_ne_m": np.asarray(samples.rel).tolist(),
            "climb_mps": samples.climbs,
            "theta_deg": samples.thetas,
            "trajectory": trajectory,
        }
    return row


#: the most worker processes per core: beyond it processes only queue for the cores
WORKERS_PER_CORE = 4


def worker_count(asked: int, jobs: int) -> int:
    """Worker processes for ``jobs`` episodes: ``asked``, but never more than the episodes
    (an idle process costs a torch import and an env) nor than 4 per core."""
    return max(1, min(int(asked), int(jobs), WORKERS_PER_CORE * (os.cpu_count() or 1)))
