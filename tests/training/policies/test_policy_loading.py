"""A model zip without its run config still says which learner saved it."""

from __future__ import annotations

import pytest

from thermalsoar.training.policies.policy import algorithm_of, load_model


@pytest.mark.parametrize("name", ["DDPG", "TD3", "SAC", "PPO"])
def test_a_bare_zip_names_its_algorithm(tmp_path, name):
    """DDPG's policy class is TD3's, so only its settings tell the two apart."""
    import gymnasium as gym
    import stable_baselines3

    env = gym.make("Pendulum-v1")
    cls = getattr(stable_baselines3, name)
    kwargs = {"policy_kwargs": {"net_arch": [8]}, "device": "cpu"}
    if name != "PPO":
        kwargs["buffer_size"] = 100
    model = cls("MlpPolicy", env, **kwargs)
    path = tmp_path / "model.zip"  # no config.yaml beside it
    model.save(path)
    assert algorithm_of(path) == name
    assert type(load_model(path)).__name__ == name


def test_a_model_saved_before_the_split_keeps_its_linear_schedule():
    """Shipped agents pickled their learning-rate schedule as
    thermalsoar.training.train.LinearSchedule, a module that is gone: they load with the
    schedule rebuilt, and without a warning that SB3 could not deserialize it."""
    import warnings
    import zipfile
    from pathlib import Path

    from thermalsoar.training.config import LinearSchedule

    path = Path(__file__).resolve().parents[3] / "training" / "agents" / "pointmass_paper" / "model.zip"
    assert b"thermalsoar.training.train" in zipfile.ZipFile(path).read("data")  # the old path
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        model = load_model(path)
    assert isinstance(model.learning_rate, LinearSchedule)
    assert model.learning_rate.start == pytest.approx(3e-5)
    assert model.lr_schedule(0.5) == pytest.approx(1.5e-5)
