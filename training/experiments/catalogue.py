"""Every registered experiment, by name: the paper's (:mod:`.paper`), the robustness ones
(:mod:`.robustness`), the clusters experiment (:mod:`.interpretation`) and the tracks one
(:mod:`.tracks`). Above the modules that define them, which import :mod:`.registry` for
what an experiment is."""

from __future__ import annotations

from thermalsoar.envs.errors import ConfigError
from thermalsoar.training.experiments import interpretation, paper, robustness, tracks
from thermalsoar.training.experiments.registry import Experiment


def experiments() -> dict[str, Experiment]:
    """Every registered experiment, by name, in the order the paper presents them."""
    found = [*paper.EXPERIMENTS, *robustness.EXPERIMENTS, *interpretation.EXPERIMENTS, *tracks.EXPERIMENTS]
    return {e.name: e for e in found}


def get(name: str) -> Experiment:
    found = experiments()
    if name not in found:
        raise ConfigError(f"unknown experiment {name!r}; known: {sorted(found)}")
    return found[name]
