from __future__ import annotations

from pathlib import Path

import pytest

from thermalsoar.envs.errors import ConfigError
from thermalsoar.training.config import from_dict, load_config, save_config

CONFIGS = Path(__file__).resolve().parents[2] / "training" / "configs"


# sweep_*.yaml are search spaces of `thermalsoar sweep`, not training configs (tests/training/experiments/test_sweep.py)
@pytest.mark.parametrize(
    "path", sorted(p for p in CONFIGS.glob("*.yaml") if not p.name.startswith("sweep_")), ids=lambda p: p.name
)
def test_shipped_configs_load(path):
    cfg = load_config(path)
    assert cfg.budget > 0
    assert cfg.env_config().plant == cfg.plant


def test_nominal_is_the_paper_configuration():
    cfg = load_config(CONFIGS / "nominal.yaml")
    assert cfg.algorithm.name == "ddpg"
    assert cfg.algorithm.actor == (200, 200) and cfg.algorithm.critic == (200, 200)
    assert [(s.u_min, s.u_max) for s in cfg.curriculum] == [(0, 2), (0, 4), (0, 6)]
    assert set(cfg.env_config().reward_terms) == {"climb", "center", "stability", "crash"}


@pytest.mark.parametrize(
    "name, terms",
    [
        ("vz_only", ["climb"]),
        ("vz_stab", ["climb", "stability"]),
        ("vz_center", ["climb", "center", "crash"]),
        ("all", ["climb", "center", "stability", "crash"]),
    ],
)
def test_reward_shaping_variants(name, terms):
    assert list(load_config(CONFIGS / f"{name}.yaml").env_config().reward_terms) == terms


def test_jsbsim_config_uses_the_jsbsim_plant():
    cfg = load_config(CONFIGS / "jsbsim.yaml")
    assert cfg.plant == "jsbsim" and cfg.env_config().glider == "vulture"


@pytest.mark.parametrize(
    "patch, words",
    [
        ({"algorithm": {"name": "dqn"}}, ["algorithm.name", "ddpg"]),
        ({"algorithm": {"learning_rate": -1e-3}}, ["algorithm.learning_rate", "(0.0, 1.0]"]),
        ({"algorithm": {"batch_size": 0}}, ["algorithm.batch_size"]),
        ({"algorithm": {"action_noise": "pink"}}, ["algorithm.action_noise", "ou"]),
        ({"algorithm": {"lr": 1e-3}}, ["unknown", "lr"]),
        ({"env": {"wingspan": 3}}, ["unknown env option", "wingspan"]),
        ({"env": {"memory": 99}}, ["memory"]),
        ({"plant": "xplane"}, ["plant", "jsbsim"]),
        ({"n_envs": 0}, ["n_envs"]),
        ({"curriculum": [{"u_min": 3, "u_max": 1, "steps": 10}]}, ["curriculum[0]", "u_min"]),
        ({"curriculum": [{"u_min": 0, "u_max": 2, "steps": -5}]}, ["curriculum[0].steps"]),
        ({"curriculum": [{"u_min": 0, "u_max": 2, "steps": 5, "gate": {"mode": "maybe"}}]}, ["gate.mode"]),
        ({"curriculum": []}, ["curriculum"]),
        ({"colour": "red"}, ["unknown", "colour"]),
    ],
)
def test_config_errors_name_the_field(tiny_dict, patch, words):
    data = dict(tiny_dict)
    for k, v in patch.items():
        data[k] = {**data[k], **v} if isinstance(v, dict) and isinstance(data.get(k), dict) else v
    with pytest.raises(ConfigError) as exc:
        from_dict(data)
    for w in words:
        assert w in str(exc.value)


def test_yaml_exponent_strings_and_round_trip(tmp_path, tiny_dict):
    (tmp_path / "c.yaml").write_text("algorithm:\n  learning_rate: 1e-3\n")  # YAML 1.1 reads a string
    assert load_config(tmp_path / "c.yaml").algorithm.learning_rate == pytest.approx(1e-3)
    cfg = from_dict(tiny_dict)
    save_config(cfg, tmp_path / "r.yaml")
    assert load_config(tmp_path / "r.yaml") == cfg


def test_missing_and_invalid_files(tmp_path):
    with pytest.raises(ConfigError, match="does not exist"):
        load_config(tmp_path / "nope.yaml")
    (tmp_path / "bad.yaml").write_text("algorithm: [1, 2\n")
    with pytest.raises(ConfigError, match="not valid YAML"):
        load_config(tmp_path / "bad.yaml")


def test_ppo_minibatches_of_one_are_refused_by_name():
    """issue 23 item 12: SB3 asserted on `batch_size: 1` (a traceback) while building PPO."""
    with pytest.raises(ConfigError, match=r"algorithm.batch_size must be in \[2, "):
        from_dict({"algorithm": {"name": "ppo", "batch_size": 1}})
    assert from_dict({"algorithm": {"name": "ddpg", "batch_size": 1}}).algorithm.batch_size == 1


def test_a_stage_without_its_wind_or_length_is_refused():
    """issue 9: a stage missing keys silently became u 0-2 for 100,000 steps."""
    with pytest.raises(ConfigError, match=r"curriculum\[1\] lacks u_max and steps"):
        from_dict({"curriculum": [{"u_max": 2, "steps": 10}, {"u_min": 1}]})
    assert from_dict({"curriculum": [{"u_max": 2, "steps": 10}]}).curriculum[0].u_min == 0.0
