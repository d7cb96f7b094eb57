"""The curriculum's second axis: how far from the centre episodes start."""

import numpy as np
import pytest
from stable_baselines3.common.vec_env import DummyVecEnv

from thermalsoar.envs.errors import ConfigError
from thermalsoar.envs.soaring_env import ThermalSoaringEnv
from thermalsoar.training.config import from_dict
from thermalsoar.training.learn.curriculum import Curriculum, CurriculumCallback


def test_stage_start_distance_reaches_the_envs():
    cfg = from_dict({"curriculum": [{"u_max": 2, "steps": 10, "start_distance_m": [0, 5]}, {"u_max": 4, "steps": 10}]})
    assert cfg.curriculum[0].start_distance_m == (0.0, 5.0)
    assert cfg.curriculum[1].start_distance_m is None
    vec = DummyVecEnv([ThermalSoaringEnv])
    callback = CurriculumCallback(Curriculum(cfg.curriculum))
    callback.model = type("Model", (), {"get_env": lambda self: vec})()
    callback.apply()
    env = vec.envs[0]
    distances = [env.reset(seed=s)[1]["distance_to_centre_m"] for s in range(20)]
    assert max(distances) <= 5.0 + 1e-9 and np.std(distances) > 0.5


def test_bad_stage_start_distance_names_the_field():
    with pytest.raises(ConfigError, match=r"curriculum\[0\].start_distance_m"):
        from_dict({"curriculum": [{"u_max": 2, "steps": 10, "start_distance_m": [50, 10]}]})
