"""evaluate() refuses what it cannot fly before it starts, and a failing worker is an error."""

from __future__ import annotations

import os
import signal
from pathlib import Path

import pytest

from thermalsoar.envs.errors import ConfigError
from thermalsoar.training.evaluation.evaluate import evaluate

AGENT = Path(__file__).resolve().parents[3] / "training" / "agents" / "pointmass_air"


@pytest.fixture
def deadline():
    """Fail instead of hanging: a pool whose workers never start blocks forever."""

    def expired(signum, frame):
        raise TimeoutError("evaluate() hung")

    previous = signal.signal(signal.SIGALRM, expired)
    signal.alarm(60)
    yield
    signal.alarm(0)
    signal.signal(signal.SIGALRM, previous)


def test_a_worker_that_cannot_start_is_an_error_not_a_hang(deadline):
    """The actor is made in the parent first (fine there) and again in each worker, where
    it fails: the failure reaches the caller instead of the pool restarting the worker
    without end."""
    from thermalsoar.training.policies.policy import controller_policy

    parent = os.getpid()

    def make(env):
        if os.getpid() != parent:
            raise ConfigError("this actor cannot be made in a worker")
        return controller_policy("circling", env.config)

    source = {"kind": "callable", "name": "fragile", "make": make}
    with pytest.raises(ConfigError, match="cannot be made in a worker"):
        evaluate(source, {"episode_s": 5.0}, [3.0], episodes=2, workers=2, record_episodes=0)


@pytest.mark.parametrize("workers", [1, 2])
def test_an_unloadable_model_fails_in_the_parent(tmp_path, deadline, workers):
    (tmp_path / "model.zip").write_bytes(b"")
    source = {"kind": "model", "path": str(tmp_path / "model.zip"), "algorithm": "ppo"}
    with pytest.raises(ConfigError, match="could not load"):
        evaluate(source, {}, [3.0], episodes=1, workers=workers)


@pytest.mark.parametrize("workers", [1, 2])
def test_a_model_of_another_observation_is_refused_naming_both_shapes(deadline, workers):
    source = {"kind": "model", "path": str(AGENT / "model.zip"), "algorithm": "ppo"}
    from thermalsoar.training.config import load_config

    options = {**load_config(AGENT / "config.yaml").env_options(), "memory": 4}
    with pytest.raises(ConfigError, match=r"shape \(54,\).*\(30,\)"):
        evaluate(source, options, [3.0], episodes=1, workers=workers)


def test_bad_counts_are_config_errors():
    source = {"kind": "controller", "name": "circling"}
    for kwargs, word in (
        ({"episodes": 0}, "episodes"),
        ({"episodes": 1, "workers": 0}, "workers"),
        ({"episodes": 1, "base_seed": -1}, "seed"),
    ):
        with pytest.raises(ConfigError, match=word):
            evaluate(source, {}, [3.0], **kwargs)
    with pytest.raises(ConfigError, match="wind"):
        evaluate(source, {}, [float("nan")], episodes=1)
