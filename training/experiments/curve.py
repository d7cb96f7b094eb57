"""Learning curves for the experiments: what the paper's Fig. 4 plots, against learning time.

Every ``interval_s`` of wall-clock time (and once at the start and once at the end) the
policy flies ``episodes`` seeded deterministic episodes at one wind speed; a row of
``curve.csv`` records their mean episode length (as a fraction of the episode),
time within 80 m of the centre, eta, climb rate and stable fraction, next to the same
figures of the training episodes finished since the previous row (exploration included).
The interval is in simulated seconds when the job's budget is (``--sim-s``), so every seed's
points are at the same ages, and in wall-clock time when the budget is: every run then gets
about the same number of points whatever its learner's speed.

On a resumed run the rows after the checkpoint it resumes from are dropped (those steps
are flown again), so the curve never runs backwards.

With ``snapshot_dir`` the policy of every row is saved there too, as
``snapshot_STEP.zip`` (before its row is written, so every row's snapshot is whole): the
agent at each age, for analyses of how it changes while it learns (:mod:`.clusters`).
"""

from __future__ import annotations

import csv
import time
from pathlib import Path
from typing import Any

import numpy as np
from stable_baselines3.common.callbacks import BaseCallback

from thermalsoar.training.experiments import engine
from thermalsoar.training.learn.callbacks import UNSTABLE

CURVE_FIELDS = (
    "step",
    "wall_s",
    "wind_mps",
    "episodes",
    "length_frac",
    "time_in_thermal_frac",
    "eta_mean",
    "climb_mean_mps",
    "stable_frac",
    "train_episodes",
    "train_length_frac",
    "train_time_in_thermal_frac",
    "train_eta_mean",
)

_COUNTS = ("step", "episodes", "train_episodes")
SNAPSHOT_DIR = "snapshots"
SNAPSHOT_NAME = "snapshot_{step}.zip"


def read_curve(path: Path) -> list[dict[str, float]]:
    """The rows of a curve.csv as numbers (empty when there is none)."""
    if not Path(path).is_file():
        return []
    with Path(path).open(newline="") as fh:
        return [{k: int(float(v)) if k in _COUNTS else float(v) for k, v in row.items()} for row in csv.DictReader(fh)]


def _write(path: Path, rows: list[dict[str, Any]]) -> None:
    with path.open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=CURVE_FIELDS)
        w.writeheader()
        w.writerows(rows)


class LearningCurveCallback(BaseCallback):
    """Seeded deterministic episodes every ``interval_s`` of wall-clock time (or, with
    ``interval_steps``, every that many simulated seconds) -> ``path``.

    ``resume_step``: the step the run resumes from (None for a new run, whose old file is
    replaced); ``wall_offset_s``: the wall-clock time the run had trained before;
    ``snapshot_dir``: where to save the policy of every row (None: nowhere).
    """

    def __init__(
        self,
        env_options: dict[str, Any],
        path: Path,
        interval_s: float,
        episodes: int,
        wind_mps: float,
        seed: int = 12345,
        wall_offset_s: float = 0.0,
        resume_step: int | None = None,
        snapshot_dir: Path | None = None,
        interval_steps: int | None = None,
    ) -> None:
        super().__init__()
        self.interval_steps = None if interval_steps is None else max(1, int(interval_steps))
        # the index of the last interval recorded (rows at multiples of interval_steps)
        every = self.interval_steps
        self._mark = 0 if resume_step is None or every is None else int(resume_step) // every
        self.snapshot_dir = None if snapshot_dir is None else Path(snapshot_dir)
        self.env_options = {k: v for k, v in env_options.items() if k != "wind_range_mps"}
        self.path = Path(path)
        self.interval_s = float(interval_s)
        self.episodes = int(episodes)
        self.wind_mps = float(wind_mps)
        self.seed = int(seed)
        self.wall_offset_s = float(wall_offset_s)
        self.episode_s = None
        kept = [r for r in read_curve(self.path) if resume_step is not None and r["step"] <= resume_step]
        _write(self.path, kept)
        self._env = None
        self._train: list[dict[str, Any]] = []
        self._t0 = time.monotonic()
        self._next = self.interval_s
        self._last_step = -1

    def _on_training_start(self) -> None:
        self._t0 = time.monotonic()
        self._next = self.interval_s
        if self.num_timesteps == 0:
            self.record()

    def _on_step(self) -> bool:
        for info in self.locals.get("infos", ()):
            summary = info.get("episode_summary")
            if summary is not None:
                self._train.append(summary)
        if self.interval_steps is not None:
            if self.num_timesteps // self.interval_steps > self._mark:
                self.record()
                self._mark = self.num_timesteps // self.interval_steps
        elif time.monotonic() - self._t0 >= self._next:
            self.record()
            self._next = (time.monotonic() - self._t0) + self.interval_s
        return True

    def _on_training_end(self) -> None:
        if self.num_timesteps != self._last_step:
            self.record()
        if self._env is not None:
            self._env.close()
            self._env = None

    def record(self) -> dict[str, Any]:
        """Fly the curve's episodes now and append their row."""
        # lazy: load numba, which importing this module does not need
        from thermalsoar.training.evaluation.batch_eval import model_rows
        from thermalsoar.training.evaluation.evaluate import make_env

        if self._env is None:
            self._env = make_env(self.env_options)
            self.episode_s = self._env.config.episode_s
        seeds = [self.seed + i for i in range(self.episodes)]
        rows = model_rows(self.model, self._env, self.env_options, self.wind_mps, seeds)
        train, self._train = self._train, []

        def mean(items: list[dict[str, Any]], key: str, scale: float = 1.0) -> float:
            return float(np.mean([r[key] for r in items]) / scale) if items else float("nan")

        row = {
            "step": int(self.num_timesteps),
            "wall_s": round(self.wall_offset_s + time.monotonic() - self._t0, 2),
            "wind_mps": self.wind_mps,
            "episodes": self.episodes,
            "length_frac": mean(rows, "duration_s", self.episode_s),
            "time_in_thermal_frac": mean(rows, "time_in_thermal_frac"),
            "eta_mean": mean(rows, "eta"),
            "climb_mean_mps": mean(rows, "mean_climb_mps"),
            "stable_frac": float(np.mean([r["termination"] not in UNSTABLE for r in rows])),
            "train_episodes": len(train),
            "train_length_frac": mean(train, "duration_s", self.episode_s),
            "train_time_in_thermal_frac": mean(train, "time_in_thermal_frac"),
            "train_eta_mean": mean(train, "eta"),
        }
        if self.snapshot_dir is not None:
            self.snapshot_dir.mkdir(parents=True, exist_ok=True)
            self.model.save(self.snapshot_dir / SNAPSHOT_NAME.format(step=row["step"]))
        with self.path.open("a", newline="") as fh:
            csv.DictWriter(fh, fieldnames=CURVE_FIELDS).writerow(row)
        self._last_step = row["step"]
        engine.emit(row)  # a Tune trial's progress (nothing outside Tune)
        return row
