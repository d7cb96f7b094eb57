from __future__ import annotations

from types import SimpleNamespace

from thermalsoar.training.config import GateConfig, StageConfig
from thermalsoar.training.learn.curriculum import Curriculum

STAGES = (StageConfig(0, 2, 100), StageConfig(0, 4, 100), StageConfig(0, 6, 100))


def test_advances_by_length_and_stays_in_last_stage():
    c = Curriculum(STAGES)
    assert c.wind_range == (0, 2)
    assert not c.update(99)
    assert c.update(100) and c.wind_range == (0, 4)
    assert not c.update(150)
    assert c.update(200) and c.wind_range == (0, 6)
    assert not c.update(10_000) and c.index == 2
    assert [h["reason"] for h in c.history] == ["start", "length", "length"]


def test_early_gate_advances_before_the_length():
    c = Curriculum((StageConfig(0, 2, 1000, GateConfig(window=3, min_climb_mps=0.2, mode="early")), STAGES[1]))
    for climb in (0.5, 0.5):
        c.record_episode(climb)
    assert not c.update(10)  # window not full yet
    c.record_episode(-1.0)
    assert not c.update(20)  # mean 0.0 < 0.2
    c.record_episode(0.6)  # window (0.5, -1.0, 0.6)
    assert not c.update(30)
    c.record_episode(0.6)  # window (-1.0, 0.6, 0.6) mean 0.07
    c.record_episode(0.6)  # window (0.6, 0.6, 0.6)
    assert c.update(40) and c.index == 1 and c.history[-1]["reason"] == "gate"
    assert c.stage_start_step == 40


def test_required_gate_holds_the_stage():
    c = Curriculum((StageConfig(0, 2, 100, GateConfig(window=2, min_climb_mps=0.0, mode="required")), STAGES[1]))
    c.record_episode(-1.0)
    c.record_episode(-1.0)
    assert not c.update(500)  # length flown, gate not passed
    c.record_episode(1.0)
    c.record_episode(1.0)
    assert c.update(501) and c.index == 1


def test_state_round_trip():
    c = Curriculum(STAGES)
    c.update(100)
    c.record_episode(0.3)
    d = Curriculum(STAGES)
    d.load_state_dict(c.state_dict())
    assert (d.index, d.stage_start_step, d.history) == (c.index, c.stage_start_step, c.history)
    assert d.update(200) and d.index == 2


def test_callback_sets_the_env_wind_range():
    from stable_baselines3.common.vec_env import DummyVecEnv

    from thermalsoar.training.learn.build import make_soaring_env
    from thermalsoar.training.learn.curriculum import CurriculumCallback

    venv = DummyVecEnv([make_soaring_env, make_soaring_env])
    c = Curriculum(STAGES)
    cb = CurriculumCallback(c)
    cb.model = SimpleNamespace(get_env=lambda: venv)
    cb.apply()
    assert venv.env_method("get_wrapper_attr", "wind_range_mps") == [(0.0, 2.0)] * 2
    c.update(100)
    cb.apply()
    assert [e.wind_range_mps for e in venv.envs] == [(0.0, 4.0)] * 2
    venv.close()
