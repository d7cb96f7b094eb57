"""N point-mass soaring envs stepped as arrays: the batched task behind both vector views.

Training spends most of its wall-clock time stepping envs one at a time in Python;
:class:`BatchedSoaringTask` flies N gliders per NumPy call instead (the plant is
:class:`~thermalsoar.envs.pointmass_batch.PointMassBatch`) and builds observations,
rewards and terminations for all of them at once. Env i behaves exactly like a
:class:`~thermalsoar.envs.soaring_env.ThermalSoaringEnv` with the same options:

- it owns its own ``np.random.Generator``, made from a seed the way gymnasium makes
  ``np_random``, and draws from it in the scalar env's order: the episode's start via
  :func:`~thermalsoar.envs.starts.sample_starts`, gusts lazily in its own
  :class:`~thermalsoar.envs.atmosphere.Atmosphere`, sensor noise after each step;
- seeded with s (``seed=s`` or :meth:`BatchedSoaringTask.seed`), env i flies as the
  scalar env reset with seed s + i, through the automatic resets of ended envs within
  the step (:meth:`BatchedSoaringTask.step_batch`);
- the curriculum hooks of the scalar env work through ``env_method`` / ``get_attr``
  (``set_wind_range``, ``set_start_distance``, ``wind_range_mps``);
- a field of thermals (``thermals="field"``) flies too: the batch holds each glider's
  living thermals as rows for its kernels, and the distances (reward, info, episode
  summary) are to each env's nearest living thermal, as the scalar env's.

The task is no vector-env API of its own: two views put one on it, each a subclass,
so that envs/ needs no learning library:
:class:`~thermalsoar.envs.vector_env.ThermalSoaringVectorEnv` (gymnasium's
``VectorEnv``, the env id's ``vector_entry_point``) and
:class:`~thermalsoar.training.learn.sb3_vec_env.PointMassVecEnv` (Stable-Baselines3's
``VecEnv``, which training uses). Infos carry the scalar env's keys, as lazily filled
:class:`~thermalsoar.envs.step_info.StepInfo` dicts (why: that module).
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any, NamedTuple, cast

import numpy as np
from gymnasium.utils import seeding

from thermalsoar.envs.actions import CommandIntegrator
from thermalsoar.envs.aero import glider_preset
from thermalsoar.envs.atmosphere import Atmosphere
from thermalsoar.envs.config import REWARD_TERMS, EnvConfig
from thermalsoar.envs.errors import ConfigError
from thermalsoar.envs.metrics import efficiency_bounds, summarize_episodes
from thermalsoar.envs.observation import ObservationBuilder
from thermalsoar.envs.pointmass_batch import BatchState, PointMassBatch
from thermalsoar.envs.reward import reward_terms, total_reward
from thermalsoar.envs.starts import sample_starts
from thermalsoar.envs.step_info import Frame, lazy_infos
from thermalsoar.envs.sub_envs import EnvHandles, SubEnv
from thermalsoar.envs.task import (
    CRASH,
    TERMINATIONS,
    TIME_LIMIT,
    UNSTABLE_CODES,
    ending_codes,
    observed_speed_and_course,
)


def batch_refusal(cfg: EnvConfig) -> str | None:
    """Why the batched env (:class:`BatchedSoaringTask`, in either view) cannot fly envs of
    ``cfg`` (None: it can); the one rule the trainer's and the evaluations' choice of env
    follows. The messages name PointMassVecEnv, the SB3 view training chooses."""
    if cfg.plant != "pointmass":
        return f"plant must be 'pointmass' for PointMassVecEnv, got {cfg.plant!r} (JSBSim envs run in a SubprocVecEnv)"
    if cfg.autopilot_limits_deg is not None:
        return (
            "autopilot_limits_deg must be None for PointMassVecEnv: an autopilot re-plans its target "
            "within the decision, which the scalar env flies (vec_env: subproc)"
        )
    if cfg.plant_options:
        return f"plant_options must be empty for PointMassVecEnv, got {cfg.plant_options!r}"
    return None


class BatchStep(NamedTuple):
    """One step of every env (:meth:`BatchedSoaringTask.step_batch`)."""

    obs: np.ndarray  #: (N, obs) float32; an ended env's row is its new episode's first
    reward: np.ndarray  #: (N,) float64
    terminated: np.ndarray  #: (N,) bool
    truncated: np.ndarray  #: (N,) bool: the time limit, not terminated
    infos: list[dict[str, Any]]  #: the scalar env's step info per env (an ended env's: its last step's)
    ended: np.ndarray  #: indices of the envs whose episode ended (and that were reset)
    final_obs: np.ndarray  #: (len(ended), obs) float32: their last observations
    frame: Frame  #: every env's step info numbers (for infos as arrays)
    reset_frame: Frame | None  #: the ended envs' reset info numbers (their new episodes' first)


class BatchedSoaringTask(EnvHandles):
    """N ThermalSoaring-v0 envs on the point-mass plant, stepped as arrays.

    Args:
        n_envs: number of envs (gliders).
        seed: seed of env 0 (env i gets ``seed + i``) at the first reset, as :meth:`seed`;
            None draws fresh entropy per env.
        config: a base :class:`EnvConfig` (as the scalar env's ``config=``).
        **env_options: fields of :class:`EnvConfig`; the plant must be "pointmass".
    """

    render_mode: str | None = None
    _count_name = "n_envs"  # the number of envs as the view's constructor names it
    #: keys each step info of a view gets besides the scalar env's (:class:`Frame`'s extra)
    _step_info_extra: dict[str, Any] | None = None

    def __init__(
        self, n_envs: int = 1, seed: int | None = None, config: EnvConfig | None = None, **env_options: Any
    ) -> None:
        if isinstance(n_envs, bool) or not isinstance(n_envs, (int, np.integer)) or not 1 <= n_envs <= 1_000_000:
            raise ConfigError(f"{self._count_name} must be an integer in [1, 1000000], got {n_envs!r}")
        base = config if config is not None else EnvConfig()
        cfg = base.replace(**env_options) if env_options else base
        refusal = batch_refusal(cfg)
        if refusal is not None:
            raise ConfigError(self._refusal_message(refusal))
        n = int(n_envs)
        self.num_envs = n
        self.config = cfg
        self.glider = glider_preset(cfg.glider)
        self.limits = cfg.action_limits()
        lim = self.limits
        self.bounds = efficiency_bounds(
            self.glider, cfg.thermal(), cfg.start_height_m, lim.bank_limit_rad, lim.alpha_limit_rad
        )
        self.observer = ObservationBuilder(cfg.observation, cfg.memory, cfg.sensor_noise_std)
        self.commands = CommandIntegrator(cfg.actions, lim, n)
        #: one env's spaces (the scalar env's)
        self.single_observation_space = self.observer.observation_space
        self.single_action_space = self.commands.action_space
        self.batch = PointMassBatch(self.glider, n, cfg.dynamics, cfg.pointmass_step_s, cfg.pointmass_tolerance)
        thermal = cfg.thermal()
        self._n0, self._e0 = thermal.centre_start_ne_m
        # a field: the nearest living thermal of each env, from the batch's field rows
        self._field = thermal.field is not None
        self._wing_diff = "wing_updraft_diff" in cfg.observation
        self.envs = [SubEnv(self, i) for i in range(n)]
        self._rngs: list[np.random.Generator | None] = [None] * n
        self._atms: list[Atmosphere | None] = [None] * n
        #: each env's info of its episode's first frame (the scalar env's reset info)
        self.reset_infos: list[dict[str, Any]] = [{} for _ in range(n)]
        self._seeds = [None] * n  # for the next reset, then None
        self._options: list[dict[str, Any]] = [{} for _ in range(n)]  # for the next reset, then {}
        z = np.zeros(n)
        self._hist = np.zeros((n, cfg.memory + 1, len(cfg.observation)))
        self._returns = z.copy()
        self._wind_mps, self._lean = z.copy(), z.copy()
        self._last_cn, self._last_ce, self._last_distance = z.copy(), z.copy(), z.copy()
        self._last_id = z.copy()  # the nearest thermal's instance id (a float: it rides in the trajectory)
        self._k = np.zeros(n, dtype=np.int64)  # index of each env's last trajectory record
        # height, distance, time and the nearest thermal's id of every sample
        self._traj = np.zeros((4, n, math.ceil(cfg.episode_s / cfg.decision_s) + 3))
        #: every env's state as its last step's info reports it (a diverged env's from
        #: before that step), for callers that read arrays instead of N info dicts
        self.last_state: BatchState | None = None
        self._started = False
        if seed is not None:
            self.seed(seed)

    def _refusal_message(self, refusal: str) -> str:
        """The ConfigError text for a config :func:`batch_refusal` refuses (a view may add a hint)."""
        return refusal

    def reset_all(self) -> np.ndarray:
        """New episodes for every env (seeds and options set for this reset are used, then
        forgotten); the first observations, (N, obs) float32 (infos: :attr:`reset_infos`)."""
        for i, s in enumerate(self._seeds):
            if s is not None or self._rngs[i] is None:
                self._rngs[i] = seeding.np_random(s)[0]
        self._reset_envs(np.arange(self.num_envs), self._options)
        self._seeds = [None] * self.num_envs
        self._options = [{} for _ in range(self.num_envs)]
        self._started = True
        return self._hist.reshape(self.num_envs, -1).astype(np.float32)

    def _require_started(self) -> None:
        if not self._started:
            raise RuntimeError("call reset() before step()")

    def step_batch(self, actions: np.ndarray) -> BatchStep:
        """Step every env with ``actions`` as ``commands.check_batch`` returns them; an env
        whose episode ends is reset within the step (its info gets ``termination`` and
        ``episode_summary``, as the scalar env's last one)."""
        self._require_started()
        cfg, n = self.config, self.num_envs
        self.batch.set_commands(*self.commands.apply_batch(actions))
        before = self.batch.state  # advance() returns a new BatchState; this one stays as it is
        s = self.batch.advance(cfg.decision_s)
        diverged = s.diverged
        ok = None if not diverged.any() else np.flatnonzero(~diverged)
        if ok is not None:  # as the scalar env, a diverged env reports its state from before the step
            s = BatchState(
                **{
                    f.name: getattr(s, f.name)
                    if f.name == "diverged"
                    else np.where(diverged, getattr(before, f.name), getattr(s, f.name))
                    for f in dataclasses.fields(BatchState)
                }
            )
        dt = s.time_s - before.time_s
        climb = np.divide(s.height_m - before.height_m, dt, out=np.zeros(n), where=dt > 0.0)
        code = ending_codes(
            cfg.dynamics,
            diverged,
            s.ground_contact,
            s.height_m,
            s.pitch_loop,
            s.ground_speed_mps,
            s.climb_mps,
            self._wind_mps,
        )
        cn, ce, distance, ids = self._centres(s, None)
        if ok is not None:  # a diverged env keeps its last centre and distance, records nothing
            cn = np.where(diverged, self._last_cn, cn)
            ce = np.where(diverged, self._last_ce, ce)
            distance = np.where(diverged, self._last_distance, distance)
            ids = np.where(diverged, self._last_id, ids)
        self._last_cn, self._last_ce, self._last_distance, self._last_id = cn, ce, distance, ids
        self.last_state = s
        self._record(s, distance, ids, ok)
        terms = reward_terms(
            cfg, climb, distance, np.isin(code, UNSTABLE_CODES), code == CRASH, cfg.episode_s - s.time_s
        )
        reward = total_reward(terms)
        self._returns = self._returns + reward
        terminated = code > 0
        truncated = ~terminated & (s.time_s >= cfg.episode_s - 1e-6)
        frames = self._frames(s, ok, distance if ok is None else distance[ok])
        if ok is None:
            self._hist[:, 1:] = self._hist[:, :-1]
            self._hist[:, 0] = frames
        else:
            self._hist[ok, 1:] = self._hist[ok, :-1]
            self._hist[ok, 0] = frames
        obs = self._hist.reshape(n, -1).astype(np.float32)
        frame = Frame(self._info_values(s, cn, ce, distance, terms), True, self._step_info_extra)
        infos: list[dict[str, Any]] = lazy_infos(frame, n)
        ended = np.flatnonzero(terminated | truncated)
        final_obs = obs[ended]  # a copy (before the resets below write the new first frames)
        reset_frame = None
        if ended.size:
            code = np.where(truncated, TIME_LIMIT, code)
            # every ended env met one of the conditions (code > 0): its name is never TERMINATIONS[0], None
            names = cast("list[str]", [TERMINATIONS[c] for c in code[ended].tolist()])
            for i, name, summary in zip(ended.tolist(), names, self._episode_summaries(ended, names)):
                dict.update(infos[i], termination=name, episode_summary=summary)
            reset_frame = self._reset_envs(ended, None)
            obs[ended] = self._hist[ended].reshape(ended.size, -1).astype(np.float32)
        return BatchStep(obs, reward, terminated, truncated, infos, ended, final_obs, frame, reset_frame)

    def close(self) -> None:
        self._started = False

    # -- helpers ---------------------------------------------------------------------------
    def _reset_envs(self, indices: np.ndarray, options: list[dict[str, Any]] | None) -> Frame:
        """New episodes for ``indices``, each drawn from its env's generator as the scalar
        env's reset draws them (the start, gusts as they are needed, the first frame's noise);
        returns the numbers of their reset infos."""
        idx = indices.tolist()
        subs = [self.envs[i] for i in idx]
        starts = sample_starts(
            self.config,
            [self._rngs[i] for i in idx],
            [sub.wind_range_mps for sub in subs],
            [sub.start_distance_m for sub in subs],
            [options[i] for i in idx] if options is not None else None,
        )
        for i, atm in zip(idx, starts.atmospheres):
            self._atms[i] = atm
            self._wind_mps[i], self._lean[i] = atm.mean_wind_mps, atm.lean
        self.batch.reset_starts(idx, starts)
        self.commands.reset(starts.bank_rad, starts.alpha_rad, 0.0, indices)
        s = self.batch.state
        cn, ce, distance, ids = self._centres(s, indices)
        self._last_cn[indices], self._last_ce[indices], self._last_distance[indices] = cn, ce, distance
        self._last_id[indices] = ids
        self._returns[indices] = 0.0
        self._k[indices] = 0
        self._traj[:, indices, 0] = (s.height_m[indices], distance, s.time_s[indices], ids)
        self._hist[indices] = self._frames(s, indices, distance)[:, None, :]
        frame = Frame(self._info_values(s, self._last_cn, self._last_ce, self._last_distance, None)[:, indices], False)
        for info, i in zip(lazy_infos(frame, indices.size), indices.tolist()):
            self.reset_infos[i] = info
        return frame

    def _centres(
        self, s: BatchState, indices: np.ndarray | None
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(north, east) of each env's thermal centre line at its height and time, the
        distance to it and its instance id (Atmosphere.nearest_centre: in a field, the
        nearest living thermal; the single thermal is id 0)."""
        sel = slice(None) if indices is None else indices
        height_m, time_s, north_m, east_m = s.height_m[sel], s.time_s[sel], s.north_m[sel], s.east_m[sel]
        drift, _ = self.batch.base_drift(sel, time_s)
        if self._field:
            out, ids = self.batch.nearest_field_thermals(
                sel, drift, time_s, north_m - self._n0, east_m - self._e0, height_m
            )
            return out[:, 0] + self._n0, out[:, 1] + self._e0, out[:, 2], ids.astype(float)
        cn = self._n0 + drift + self._lean[sel] * height_m
        return cn, np.full(cn.shape, self._e0), np.hypot(north_m - cn, east_m - self._e0), np.zeros(cn.shape)

    def _frames(self, s: BatchState, indices: np.ndarray | None, distance: np.ndarray) -> np.ndarray:
        """Scaled observation frames of ``indices`` (None: every env), noise drawn per env."""
        sel = slice(None) if indices is None else indices
        speed, course = observed_speed_and_course(s, self.config.observed_velocity)
        speed, course = speed[sel], course[sel]
        idx = np.arange(self.num_envs) if indices is None else indices
        diff = self._wing_updraft_diff(s, idx) if self._wing_diff else None
        x = self.observer.physical_array(
            speed,
            s.climb_mps[sel],
            s.bank_rad[sel],
            s.alpha_rad[sel],
            course,
            s.wind_north_mps[sel],
            s.wind_east_mps[sel],
            distance,
            diff,
        )
        self.observer.check_finite(x)
        if self.observer.has_noise:
            for j, i in enumerate(idx.tolist()):
                x[j] = self.observer.add_noise(x[j], self._rngs[i])
        return self.observer.scale(x)

    def _wing_updraft_diff(self, s: BatchState, indices: np.ndarray) -> np.ndarray:
        """Right minus left wing-tip updraft (privileged; per env, as the scalar env's sample)."""
        out = np.empty(len(indices))
        for j, i in enumerate(indices.tolist()):
            bank, heading = float(s.bank_rad[i]), float(s.heading_rad[i])
            n, e = float(s.north_m[i]), float(s.east_m[i])
            half = 0.5 * self.glider.span_m * math.cos(bank)
            rn, re = -math.sin(heading) * half, math.cos(heading) * half
            w = self._atms[i].wind_ned_mps(
                np.array([n + rn, n - rn]), np.array([e + re, e - re]), float(s.height_m[i]), float(s.time_s[i])
            )
            out[j] = float(w[1, 2] - w[0, 2])
        return out

    def _record(self, s: BatchState, distance: np.ndarray, ids: np.ndarray, ok: np.ndarray | None) -> None:
        """Append the step to each (not diverged) env's trajectory, for its episode summary."""
        rows = np.arange(self.num_envs) if ok is None else ok
        if rows.size == 0:  # every env diverged this step: nothing to record
            return
        k = self._k[rows] + 1
        if k.max() >= self._traj.shape[2]:
            self._traj = np.concatenate([self._traj, np.zeros_like(self._traj)], axis=2)
        self._k[rows] = k
        for j, values in enumerate((s.height_m, distance, s.time_s, ids)):
            self._traj[j, rows, k] = values[rows]

    def _info_values(
        self, s: BatchState, cn: np.ndarray, ce: np.ndarray, distance: np.ndarray, terms: dict[str, np.ndarray] | None
    ) -> np.ndarray:
        """The numbers of every env's info (:meth:`Frame.info`), one column per env."""
        rows = [
            s.time_s,
            s.north_m,
            s.east_m,
            s.height_m,
            cn,
            ce,
            distance,
            s.climb_mps,
            s.airspeed_mps,
            s.bank_rad,
            s.alpha_rad,
            *self.commands.rad,
            s.wind_north_mps,
            s.wind_east_mps,
            s.wind_down_mps,
            self._wind_mps,
            s.vel_north_mps,
            s.vel_east_mps,
            s.heading_rad,
        ]
        if terms is not None:
            rows += [terms[k] for k in REWARD_TERMS]
        return np.stack(rows)

    def _episode_summaries(self, ended: np.ndarray, terminations: list[str]) -> list[dict[str, Any]]:
        """The ended envs' ``summarize_episode`` figures, from their recorded samples."""
        lengths = self._k[ended] + 1
        height, dist, time_s, ids = self._traj[:, ended, : int(lengths.max())]
        return summarize_episodes(
            height,
            dist,
            time_s,
            lengths,
            self.bounds,
            self._wind_mps[ended],
            terminations,
            self._returns[ended],
            self.config.in_thermal_m,
            self.config.episode_s,
            ids,
        )


def __getattr__(name: str) -> Any:
    if name == "PointMassVecEnv":  # its old home: say where it went (envs/ imports no SB3)
        raise AttributeError(
            "thermalsoar.envs.vec_env.PointMassVecEnv moved to thermalsoar.training.learn.sb3_vec_env "
            "(the core without SB3 is BatchedSoaringTask; gymnasium's view envs.vector_env.ThermalSoaringVectorEnv)"
        )
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
