"""A model zip without its run config still says which learner saved it."""

from __future__ import annotations

import pytest

from thermalsoar.training.policy import algorithm_of, load_model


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
