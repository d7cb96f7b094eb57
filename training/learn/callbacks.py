"""SB3 callbacks of a training run: episode statistics, learning curve, checkpoints, progress.

Each callback does one job so a run can be assembled (and tested) piece by piece:

- :class:`EpisodeStatsCallback` logs the paper's per-episode figures (return, mean climb
  rate, eta, time in thermal, stable-flight fraction) from ``info["episode_summary"]``.
- :class:`MonitorCallback` periodically flies a few seeded deterministic episodes at one
  wind speed (u = 3 m/s by default) and appends them to ``learning_curve.csv``: the
  exploration noise makes training episodes a poor measure of the policy itself.
- :class:`CheckpointCallback` saves policy, replay buffer and counters atomically.
- :class:`ProgressCallback` is the tqdm bar: simulated seconds, stage, recent climb.
"""

from __future__ import annotations

import csv
import json
import math
import os
import time
from collections import deque
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from stable_baselines3.common.callbacks import BaseCallback

from thermalsoar.envs.task import UNSTABLE_ENDINGS
from thermalsoar.training import json_io

if TYPE_CHECKING:
    from thermalsoar.training.config import ResidualConfig

UNSTABLE = UNSTABLE_ENDINGS
LEARNING_CURVE_FIELDS = (
    "step",
    "wall_s",
    "stage",
    "wind_mps",
    "episodes",
    "climb_mean_mps",
    "climb_std_mps",
    "eta_mean",
    "time_in_thermal_frac",
    "stable_frac",
)


def write_atomic(path: Path, writer: Callable[[Path], None]) -> None:
    """Write via a temp file in the same folder, then rename: a kill never leaves half a file."""
    tmp = path.with_name(f".{path.name}.tmp")
    writer(tmp)
    os.replace(tmp, path)


def _save_to(path: Path, save: Callable[[Any], None]) -> None:
    """SB3 savers add suffixes to path names; a file object keeps the temp name exact."""
    with path.open("wb") as fh:
        save(fh)


class EpisodeStatsCallback(BaseCallback):
    """Rolling means over the last ``window`` finished training episodes, logged to TB."""

    def __init__(self, window: int = 50) -> None:
        super().__init__()
        self.episodes: deque[dict[str, Any]] = deque(maxlen=window)
        self.n_episodes = 0

    def recent_climb(self) -> float:
        return float(np.mean([e["mean_climb_mps"] for e in self.episodes])) if self.episodes else float("nan")

    def _on_step(self) -> bool:
        new = False
        for info in self.locals.get("infos", ()):
            summary = info.get("episode_summary")
            if summary is not None:
                self.episodes.append(summary)
                self.n_episodes += 1
                new = True
        if new:
            eps = list(self.episodes)
            rec = self.logger.record
            rec("episode/return", float(np.mean([e["episode_return"] for e in eps])))
            rec("episode/mean_climb_mps", float(np.mean([e["mean_climb_mps"] for e in eps])))
            rec("episode/eta", float(np.mean([e["eta"] for e in eps])))
            rec("episode/time_in_thermal_frac", float(np.mean([e["time_in_thermal_frac"] for e in eps])))
            rec("episode/stable_frac", float(np.mean([e["termination"] not in UNSTABLE for e in eps])))
            rec("episode/crash_frac", float(np.mean([e["termination"] == "crash" for e in eps])))
            rec("episode/count", self.n_episodes)
        return True


class MonitorCallback(BaseCallback):
    """Every ``every`` steps: seeded deterministic episodes at one wind -> learning_curve.csv.

    The policy with the best mean climb rate so far is also kept, as ``best_model.zip``
    next to the learning curve (with ``best_model.json`` naming its step), because on-policy
    learners in particular wander: the last policy of a run is not always its best. The
    monitor's seeds differ from the evaluation protocol's, so choosing by them and then
    evaluating is a fair validation/test split.
    """

    def __init__(
        self,
        env_options: dict[str, Any],
        path: Path,
        every: int,
        episodes: int,
        wind_mps: float,
        seed: int,
        stage_of: Callable[[], int],
        wall_offset_s: float = 0.0,
        residual: ResidualConfig | None = None,
    ) -> None:
        super().__init__()
        self.residual = residual  # the model is a residual agent's network
        self.env_options = env_options
        self.path = Path(path)
        self.every = every
        self.episodes = episodes
        self.wind_mps = wind_mps
        self.seed = seed
        self.stage_of = stage_of
        self.wall_offset_s = wall_offset_s
        self._env = None
        self._next = 0
        self._t0 = time.monotonic()
        self.last: dict[str, float] = {}
        self.best_path = self.path.parent / "best_model.zip"
        self.best_climb_mps = -math.inf

    def _on_training_start(self) -> None:
        self._t0 = time.monotonic()
        info = self.best_path.with_suffix(".json")
        if info.is_file():  # a resumed run keeps its best so far
            best = json.loads(info.read_text())["climb_mean_mps"]
            self.best_climb_mps = -math.inf if best is None else float(best)  # null: no number (strict JSON)
        self._next = (self.num_timesteps // self.every + 1) * self.every if self.num_timesteps else 0

    def evaluate_now(self) -> dict[str, float]:
        # lazy: load numba, which importing this module does not need
        from thermalsoar.training.evaluation.batch_eval import model_rows
        from thermalsoar.training.evaluation.evaluate import make_env

        if self._env is None:
            self._env = make_env(self.env_options)
        wrap = None
        if self.residual is not None:  # its base controller reads each env's info
            # lazy: loads numba, which importing this module does not need
            from thermalsoar.training.policies.residual import ResidualPolicy

            res, config = self.residual, self._env.unwrapped.config

            def wrap(act):
                return ResidualPolicy(act, res.base, res.scale, config)

        seeds = [self.seed + i for i in range(self.episodes)]
        rows = model_rows(self.model, self._env, self.env_options, self.wind_mps, seeds, wrap)
        climbs = np.array([r["mean_climb_mps"] for r in rows])
        row = {
            "step": int(self.num_timesteps),
            "wall_s": round(self.wall_offset_s + time.monotonic() - self._t0, 1),
            "stage": self.stage_of(),
            "wind_mps": self.wind_mps,
            "episodes": self.episodes,
            "climb_mean_mps": float(climbs.mean()),
            "climb_std_mps": float(climbs.std()),
            "eta_mean": float(np.mean([r["eta"] for r in rows])),
            "time_in_thermal_frac": float(np.mean([r["time_in_thermal_frac"] for r in rows])),
            "stable_frac": float(np.mean([r["termination"] not in UNSTABLE for r in rows])),
        }
        new = not self.path.exists()
        with self.path.open("a", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=LEARNING_CURVE_FIELDS)
            if new:
                w.writeheader()
            w.writerow(row)
        for k in ("climb_mean_mps", "eta_mean", "time_in_thermal_frac", "stable_frac"):
            self.logger.record(f"monitor/{k}", row[k])
        if row["climb_mean_mps"] > self.best_climb_mps:
            self.best_climb_mps = row["climb_mean_mps"]
            write_atomic(self.best_path, lambda p: _save_to(p, self.model.save))
            write_atomic(self.best_path.with_suffix(".json"), lambda p: p.write_text(json_io.dumps(row, indent=2)))
        self.last = row
        return row

    def _on_step(self) -> bool:
        if self.num_timesteps >= self._next:
            self.evaluate_now()
            self._next = (self.num_timesteps // self.every + 1) * self.every
        return True

    def _on_training_end(self) -> None:
        if self._env is not None:
            self._env.close()
            self._env = None


#: wall-clock seconds after which a new run writes its first checkpoint at the latest
FIRST_CHECKPOINT_WALL_S = 60.0


class StopRequest(BaseCallback):
    """Ends learning cleanly (the next step returns False) once :meth:`request` is called,
    from a signal handler: SB3's learn() then returns and the run's checkpoint, model and
    summary are written as at the end of its budget."""

    def __init__(self) -> None:
        super().__init__()
        self.reason: str | None = None

    def request(self, reason: str) -> None:
        self.reason = reason

    def _on_step(self) -> bool:
        return self.reason is None


class CheckpointCallback(BaseCallback):
    """Policy + replay buffer + counters every ``every`` steps, written atomically.

    ``state.json`` is written last and names the files of its checkpoint, so a run killed
    while saving resumes from the previous complete checkpoint. With ``best_path`` (the
    monitor's best_model.zip) the checkpoint also keeps a copy of the best policy so far
    (``best_model_STEP.zip``, named with its row in the state as ``best_model``/``best``),
    so a resumed run can put back the best at or before its checkpoint
    (:mod:`thermalsoar.training.learn.resume`).
    """

    def __init__(
        self,
        folder: Path,
        every: int,
        extra_state: Callable[[], dict[str, Any]],
        best_path: Path | None = None,
        first_steps: int | None = None,
        first_wall_s: float | None = FIRST_CHECKPOINT_WALL_S,
    ) -> None:
        super().__init__()
        self.folder = Path(folder)
        self.every = every
        self.extra_state = extra_state
        self.best_path = None if best_path is None else Path(best_path)
        # the first checkpoint comes early (after first_steps, or first_wall_s of wall
        # clock, whichever is first), so a run stopped in its first interval can resume
        self.first_steps = first_steps
        self.first_wall_s = first_wall_s
        self._next = 0
        self._early_due = True
        self._t0 = time.monotonic()

    def _on_training_start(self) -> None:
        self._next = (self.num_timesteps // self.every + 1) * self.every
        self._early_due = (self.folder / "state.json").is_file() is False
        self._t0 = time.monotonic()
        if self.first_steps is not None:
            self._first = self.num_timesteps + max(1, int(self.first_steps))

    def _on_step(self) -> bool:
        if self.num_timesteps >= self._next:
            self.save()
            self._next = (self.num_timesteps // self.every + 1) * self.every
            self._early_due = False
        elif self._early_due and (
            (self.first_steps is not None and self.num_timesteps >= self._first)
            or (self.first_wall_s is not None and time.monotonic() - self._t0 >= self.first_wall_s)
        ):
            self.save()
            self._early_due = False
        return True

    def save(self) -> Path:
        self.folder.mkdir(parents=True, exist_ok=True)
        step = int(self.num_timesteps)
        model_name = f"model_{step}.zip"
        write_atomic(self.folder / model_name, lambda p: _save_to(p, self.model.save))
        buffer_name = None
        if getattr(self.model, "replay_buffer", None) is not None:
            buffer_name = f"replay_buffer_{step}.pkl"
            write_atomic(self.folder / buffer_name, lambda p: _save_to(p, self.model.save_replay_buffer))
        norm_name = None
        normalizer = self.model.get_vec_normalize_env()
        if normalizer is not None:  # reward statistics, so a resumed run scales rewards as before
            norm_name = f"vec_normalize_{step}.pkl"
            write_atomic(self.folder / norm_name, lambda p: normalizer.save(str(p)))
        state = {
            "num_timesteps": step,
            "model": model_name,
            "replay_buffer": buffer_name,
            "vec_normalize": norm_name,
            **self.extra_state(),
        }
        if self.best_path is not None:
            state["best_model"], state["best"] = self._keep_best()
        write_atomic(self.folder / "state.json", lambda p: p.write_text(json_io.dumps(state, indent=2)))
        keep = {model_name, buffer_name, norm_name, state.get("best_model"), "state.json"}
        for old in self.folder.iterdir():
            if old.name not in keep and not old.name.startswith("."):
                old.unlink()
        return self.folder / "state.json"

    def _keep_best(self) -> tuple[str | None, dict[str, Any] | None]:
        """A copy of the best policy so far in the checkpoint folder, and its row."""
        info = self.best_path.with_suffix(".json")
        if not (info.is_file() and self.best_path.is_file()):
            return None, None
        row = json.loads(info.read_text())
        name = f"best_model_{int(row['step'])}.zip"
        if not (self.folder / name).is_file():
            write_atomic(self.folder / name, lambda p: p.write_bytes(self.best_path.read_bytes()))
        return name, row


class ProgressCallback(BaseCallback):
    """tqdm bar over simulated seconds with the stage and the recent climb rate."""

    def __init__(self, total: int, stage_of: Callable[[], str], climb_of: Callable[[], float]) -> None:
        super().__init__()
        self.total = total
        self.stage_of = stage_of
        self.climb_of = climb_of
        self.bar = None
        self._last_post = 0

    def _on_training_start(self) -> None:
        from tqdm.auto import tqdm

        self.bar = tqdm(total=self.total, initial=self.num_timesteps, unit="sim-s", dynamic_ncols=True, mininterval=2.0)

    def _on_step(self) -> bool:
        self.bar.update(self.num_timesteps - self.bar.n)
        if self.num_timesteps - self._last_post >= 1000:
            self._last_post = self.num_timesteps
            self.bar.set_postfix_str(f"stage {self.stage_of()} climb {self.climb_of():+.2f} m/s", refresh=False)
        return True

    def _on_training_end(self) -> None:
        if self.bar is not None:
            self.bar.close()
