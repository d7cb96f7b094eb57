"""Curriculum over the wind range (paper: u_max 2 -> 4 -> 6 m/s).

The paper found a curriculum crucial for soaring in wind: the agent first learns with
u in [0, 2] m/s, then [0, 4], then [0, 6]. :class:`Curriculum` is the bookkeeping (pure
Python, so it is easy to test and to checkpoint); :class:`CurriculumCallback` applies it
to a running SB3 model by calling ``set_wind_range`` on every env.

Stage lengths are counted in env steps across all envs (= simulated seconds when
decision_s = 1). A stage may carry a performance gate on the mean climb rate over the
last N finished episodes: ``early`` lets a good agent move on before the stage length,
``required`` holds it in the stage until it is good enough. The last stage never ends.
A stage may also set how far from the thermal's centre episodes start
(``start_distance_m``), so an agent can learn to climb before it learns to search.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Sequence
from typing import Any

import numpy as np
from stable_baselines3.common.callbacks import BaseCallback

from thermalsoar.training.config import StageConfig


class Curriculum:
    """Which stage is active, given steps flown and recent episode climb rates."""

    def __init__(self, stages: Sequence[StageConfig]) -> None:
        if not stages:
            raise ValueError("a curriculum needs at least one stage")
        self.stages = tuple(stages)
        self.index = 0
        self.stage_start_step = 0
        self._climbs: deque[float] = deque(maxlen=self._window())
        self.history: list[dict[str, Any]] = [{"stage": 0, "step": 0, "reason": "start"}]

    def _window(self) -> int:
        gate = self.stage.gate
        return gate.window if gate is not None else 1

    @property
    def stage(self) -> StageConfig:
        return self.stages[self.index]

    @property
    def wind_range(self) -> tuple[float, float]:
        return self.stage.u_min, self.stage.u_max

    def gate_passed(self) -> bool:
        gate = self.stage.gate
        if gate is None:
            return False
        return len(self._climbs) >= gate.window and float(np.mean(self._climbs)) >= gate.min_climb_mps

    def record_episode(self, mean_climb_mps: float) -> None:
        self._climbs.append(float(mean_climb_mps))

    def update(self, step: int) -> bool:
        """Advance if the active stage is done at env step ``step``; True if it advanced."""
        if self.index >= len(self.stages) - 1:
            return False
        flown = step - self.stage_start_step >= self.stage.steps
        gate = self.stage.gate
        if gate is None:
            done, reason = flown, "length"
        elif gate.mode == "early":
            done = flown or self.gate_passed()
            reason = "gate" if self.gate_passed() else "length"
        else:  # required
            done, reason = flown and self.gate_passed(), "length+gate"
        if not done:
            return False
        self.index += 1
        self.stage_start_step = step
        self._climbs = deque(maxlen=self._window())
        self.history.append({"stage": self.index, "step": int(step), "reason": reason})
        return True

    # -- checkpointing ---------------------------------------------------------------
    def state_dict(self) -> dict[str, Any]:
        return {
            "index": self.index,
            "stage_start_step": self.stage_start_step,
            "climbs": list(self._climbs),
            "history": list(self.history),
        }

    def load_state_dict(self, state: dict[str, Any]) -> None:
        self.index = min(int(state["index"]), len(self.stages) - 1)
        self.stage_start_step = int(state["stage_start_step"])
        self._climbs = deque(state.get("climbs", []), maxlen=self._window())
        self.history = list(state.get("history", self.history))


class CurriculumCallback(BaseCallback):
    """Feeds finished episodes to the curriculum and sets every env's wind range."""

    def __init__(self, curriculum: Curriculum, verbose: int = 0) -> None:
        super().__init__(verbose)
        self.curriculum = curriculum

    def apply(self) -> None:
        lo, hi = self.curriculum.wind_range
        self.training_env.env_method("set_wind_range", lo, hi)
        start = self.curriculum.stage.start_distance_m
        if start is not None:
            self.training_env.env_method("set_start_distance", *start)

    def _on_training_start(self) -> None:
        self.apply()
        self.logger.record("curriculum/stage", self.curriculum.index)

    def _on_step(self) -> bool:
        for info in self.locals.get("infos", ()):
            summary = info.get("episode_summary")
            if summary is not None:
                self.curriculum.record_episode(summary["mean_climb_mps"])
        if self.curriculum.update(self.num_timesteps):
            self.apply()
            if self.verbose:
                lo, hi = self.curriculum.wind_range
                print(f"curriculum: stage {self.curriculum.index} (u in [{lo}, {hi}] m/s) at step {self.num_timesteps}")
        self.logger.record("curriculum/stage", self.curriculum.index)
        self.logger.record("curriculum/u_max", self.curriculum.stage.u_max)
        return True
