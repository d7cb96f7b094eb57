"""Seeded evaluation episodes flown N at a time on the batched point-mass env.

The evaluation protocol flies every (wind, episode) pair from its own seed
(:func:`~thermalsoar.training.episodes.episode_seed`). One scalar env at a time pays a
Python step and a policy call per decision; here all the pairs fly as the envs of one
:class:`~thermalsoar.training.learn.sb3_vec_env.PointMassVecEnv` (env i seeded with pair i's seed and
given its wind, so it flies exactly the scalar env's episode), and the policy is asked
once per step for every glider. Each env's first episode is its result; an env that has
finished keeps flying (auto-reset) until the last one ends, but is no longer read.

Rows carry what :func:`~thermalsoar.training.episodes.run_episode` returns: the episode
summary, the seed and the spread of bank and AoA over the decisions. The policy's
forward pass runs on at least :data:`~thermalsoar.training.policies.policy.MIN_ROWS` rows on both
paths (torch rounds a 1-3 row batch differently from a larger one), so a row's action has
the same bits on either; tests/training/evaluation/test_batch_eval.py checks the rows agree episode
by episode.
"""

from __future__ import annotations

import sys
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from typing import Any

import numpy as np

from thermalsoar.envs.config import EnvConfig
from thermalsoar.envs.vec_env import batch_refusal
from thermalsoar.training.episodes import episode_row
from thermalsoar.training.policies.policy import ModelPolicy, predict_rows

#: a batched deterministic policy: observations (n, d) float32 -> actions (n, m)
BatchPolicy = Callable[[np.ndarray], np.ndarray]
#: the most envs flown in one batch (more pairs fly in several batches)
MAX_BATCH = 2048


def model_batch_policy(model: Any) -> BatchPolicy:
    """An SB3 model's deterministic policy on a batch of observations."""

    def act(obs: np.ndarray) -> np.ndarray:
        return predict_rows(model, obs)  # padded as the scalar env's one row is: the same bits

    return act


def can_batch(env_options: dict[str, Any]) -> bool:
    """Whether episodes of these options can fly on the batched env
    (:func:`~thermalsoar.envs.vec_env.batch_refusal`)."""
    return batch_refusal(EnvConfig().replace(**env_options)) is None


def model_rows(
    model: Any,
    env: Any,
    env_options: dict[str, Any],
    wind_mps: float,
    seeds: Sequence[int],
    wrap: Callable[[Any], Any] | None = None,
) -> list[dict[str, Any]]:
    """Seeded deterministic episodes of an SB3 ``model`` at one wind, the monitors' way
    (:func:`model_job_rows` of those seeds at that wind)."""
    return model_job_rows(model, env, env_options, [(wind_mps, seed) for seed in seeds], wrap)


def model_job_rows(
    model: Any,
    env: Any,
    env_options: dict[str, Any],
    jobs: Sequence[tuple[float, int]],
    wrap: Callable[[Any], Any] | None = None,
) -> list[dict[str, Any]]:
    """Seeded deterministic episodes ``jobs`` = [(wind_mps, seed), ...] of an SB3 ``model``,
    in order: all at once on the batched env where the options allow, else one at a time
    on ``env`` (the scalar env of those options). ``wrap(actor)``: a per-env wrapper of the
    policy (a residual agent's base controller, which reads each env's info), which forces
    the scalar path."""
    if wrap is None and can_batch(env_options):
        return batched_episodes(model_batch_policy(model), env_options, list(jobs))
    act = ModelPolicy(model)
    if wrap is not None:
        act = wrap(act)
    return [episode_row(env, act, wind_mps, seed) for wind_mps, seed in jobs]


def batched_episodes(
    policy: BatchPolicy, env_options: dict[str, Any], jobs: Sequence[tuple[float, int]], max_batch: int = MAX_BATCH
) -> list[dict[str, Any]]:
    """The summary rows of seeded episodes ``jobs`` = [(wind_mps, seed), ...], in order."""
    rows: list[dict[str, Any]] = []
    with one_torch_thread():
        for start in range(0, len(jobs), max_batch):
            rows.extend(_one_batch(policy, env_options, jobs[start : start + max_batch]))
    return rows


@contextmanager
def one_torch_thread() -> Iterator[None]:
    """Run torch on one thread inside the block, as it was after. An evaluation batch (at
    most a few thousand rows through 64- or 200-wide layers) gains nothing from torch's
    intra-op threads, and beside other busy processes their barriers cost more than the
    work: measured 6 ms per 90 x 64 layer with 2 threads on a loaded 2-core machine,
    against 0.07 ms with one (a batched evaluation 12x slower than its own env)."""
    torch = sys.modules.get("torch")  # an ONNX policy never imports it
    if torch is None:
        yield
        return
    threads = torch.get_num_threads()
    torch.set_num_threads(1)
    try:
        yield
    finally:
        torch.set_num_threads(threads)


def _one_batch(policy: BatchPolicy, env_options: dict[str, Any], jobs: Sequence[tuple[float, int]]):
    # lazy: loads Stable-Baselines3, which importing this module does not need
    from thermalsoar.training.learn.sb3_vec_env import PointMassVecEnv

    n = len(jobs)
    if n == 0:
        return []
    vec = PointMassVecEnv(n, **env_options)
    try:
        vec.seed_each([seed for _, seed in jobs])
        vec.set_options([{"wind_mps": float(u)} for u, _ in jobs])
        obs = vec.reset()
        live = np.ones(n, dtype=bool)
        banks, alphas = [], []
        out: list[dict[str, Any] | None] = [None] * n
        while live.any():
            obs, _, dones, infos = vec.step(policy(obs))
            s = vec.last_state
            banks.append(np.where(live, s.bank_rad, np.nan))
            alphas.append(np.where(live, s.alpha_rad, np.nan))
            for i in np.flatnonzero(dones & live).tolist():
                out[i] = dict(infos[i]["episode_summary"])
                live[i] = False
        bank, alpha = np.array(banks), np.array(alphas)
        for i, (_, seed) in enumerate(jobs):
            b, a = bank[:, i], alpha[:, i]
            out[i].update(
                seed=int(seed),
                bank_std_deg=float(np.degrees(np.std(b[~np.isnan(b)]))),
                alpha_std_deg=float(np.degrees(np.std(a[~np.isnan(a)]))),
            )
        return out
    finally:
        vec.close()
