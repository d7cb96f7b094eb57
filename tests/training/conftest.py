"""Shared fixtures: a tiny training config and one tiny trained run, reused by tests."""

from __future__ import annotations

from pathlib import Path

import pytest

from thermalsoar.training.config import from_dict

TINY = {
    "name": "tiny",
    "seed": 3,
    "n_envs": 1,
    "checkpoint_every": 500,
    "algorithm": {
        "name": "ddpg",
        "actor": [16, 16],
        "critic": [16, 16],
        "learning_starts": 100,
        "batch_size": 32,
        "buffer_size": 5000,
    },
    "curriculum": [{"u_min": 0, "u_max": 2, "steps": 600}, {"u_min": 0, "u_max": 4, "steps": 600}],
    "monitor": {"every": 500, "episodes": 1, "wind_mps": 3.0},
}


@pytest.fixture
def tiny_dict() -> dict:
    return {k: (dict(v) if isinstance(v, dict) else v) for k, v in TINY.items()}


@pytest.fixture(scope="session")
def tiny_run(tmp_path_factory) -> Path:
    """A finished 1200-step DDPG run (tiny nets), trained once per session."""
    from thermalsoar.training.config import save_config
    from thermalsoar.training.learn.train import train

    run = tmp_path_factory.mktemp("runs") / "tiny"
    run.mkdir()
    cfg = from_dict(TINY)
    save_config(cfg, run / "config.yaml")
    train(cfg, run, progress=False)
    return run
