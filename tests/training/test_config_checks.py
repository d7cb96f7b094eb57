"""Holes in the config checks: each value is checked once, where it is given, and the
checked value is the one used."""

from __future__ import annotations

import gymnasium as gym
import pytest

import thermalsoar.envs  # noqa: F401  (registers the env id)
from thermalsoar.envs.config import EnvConfig, options_on_plant
from thermalsoar.envs.errors import ConfigError
from thermalsoar.envs.soaring_env import ThermalSoaringEnv
from thermalsoar.training.config import from_dict, load_config


def test_monitor_values_are_cleaned_and_kept(tiny_dict):
    cfg = from_dict({**tiny_dict, "monitor": {"every": "2e5", "episodes": 2.0, "wind_mps": 4, "seed": "7"}})
    m = cfg.monitor
    assert (m.every, m.episodes, m.wind_mps, m.seed) == (200000, 2, 4.0, 7)
    assert all(type(v) is t for v, t in ((m.every, int), (m.episodes, int), (m.wind_mps, float), (m.seed, int)))


@pytest.mark.parametrize(
    "monitor, words",
    [
        ({"seed": -1}, "monitor.seed"),
        ({"seed": "x"}, "monitor.seed"),
        ({"seed": 1.5}, "monitor.seed"),
        ({"every": "abc"}, "monitor.every"),
        ({"episodes": 0}, "monitor.episodes"),
        ({"wind_mps": "nan"}, "monitor.wind"),
    ],
)
def test_monitor_errors_name_the_field(tiny_dict, monitor, words):
    with pytest.raises(ConfigError, match=words):
        from_dict({**tiny_dict, "monitor": monitor})


@pytest.mark.parametrize(
    "options, words",
    [
        ({"plant_options": {"stepsize": 0.1}}, ["stepsize", "pointmass"]),
        ({"plant_options": {"step_s": 0.1}}, ["step_s", "pointmass_step_s"]),
        ({"plant": "jsbsim", "plant_options": {"fdm_rate": 60}}, ["fdm_rate", "fdm_rate_hz"]),
        ({"plant": "jsbsim", "plant_options": {"fdm_rate_hz": "60"}}, ["fdm_rate_hz", "float"]),
        ({"plant": "jsbsim", "plant_options": {"quiet": 1}}, ["quiet", "bool"]),
        ({"plant_options": ["fdm_rate_hz"]}, ["plant_options", "mapping"]),
    ],
)
def test_plant_options_are_checked_against_the_plant_constructor(options, words):
    for make in (lambda: EnvConfig(**options), lambda: gym.make("thermalsoar/ThermalSoaring-v0", **options)):
        with pytest.raises(ConfigError) as exc:
            make()
        for w in words:
            assert w in str(exc.value)


def test_valid_plant_options_pass_and_move_with_the_plant(tiny_dict, tmp_path):
    cfg = EnvConfig(plant="jsbsim", plant_options={"fdm_rate_hz": 60, "check_every_steps": 6, "quiet": True})
    assert cfg.plant_options["fdm_rate_hz"] == 60
    moved = options_on_plant({"plant": "jsbsim", "plant_options": {"fdm_rate_hz": 60}}, "pointmass")
    assert "plant_options" not in moved and EnvConfig(**moved).plant == "pointmass"
    assert options_on_plant({"plant": "jsbsim", "plant_options": {"quiet": True}}, "jsbsim")["plant_options"]
    with pytest.raises(ConfigError, match="plant_options"):  # a training config fails at load, before a run
        from_dict({**tiny_dict, "env": {"plant_options": {"fdm_rate": 60}}})


def test_empty_comment_only_and_binary_configs_are_errors(tmp_path, tiny_dict):
    (tmp_path / "empty.yaml").write_text("")
    (tmp_path / "comments.yaml").write_text("# name: run\n\n   # nothing else\n")
    (tmp_path / "binary.yaml").write_bytes(b"\x89PNG\r\n\x1a\n\xff\xfe\x00")
    for name, words in (("empty", "empty"), ("comments", "only comments"), ("binary", "not a text file")):
        with pytest.raises(ConfigError, match=words):
            load_config(tmp_path / f"{name}.yaml")
    (tmp_path / "mapping.yaml").write_text("{}\n")  # an explicit empty mapping: the defaults, on purpose
    assert load_config(tmp_path / "mapping.yaml").algorithm.name == "ddpg"


def test_a_step_the_env_accepts_is_one_the_action_limits_accept():
    with pytest.raises(ConfigError, match="bank_step_deg"):
        EnvConfig(bank_step_deg=90)
    with pytest.raises(ConfigError, match="alpha_step_deg"):
        EnvConfig(alpha_step_deg=89.5)
    env = ThermalSoaringEnv(bank_step_deg=89, alpha_step_deg=89, episode_s=2.0)  # the largest accepted builds
    env.reset(seed=0)
    env.step(env.action_space.sample())


@pytest.mark.parametrize("option, value", [("observation", "airspeed"), ("actions", "bank"), ("reward_terms", "climb")])
def test_a_string_is_not_read_as_a_list_of_letters(option, value):
    with pytest.raises(ConfigError) as exc:
        EnvConfig(**{option: value})
    message = str(exc.value)
    assert option in message and f"string {value!r}" in message and "'a'" not in message
    assert EnvConfig(**{option: [value]}).to_dict()[option] == [value]


def test_bad_reset_options_are_config_errors_naming_option_and_allowed_values():
    env = ThermalSoaringEnv(episode_s=5.0)
    with pytest.raises(ConfigError, match=r"'start'.*north_m"):
        env.reset(seed=0, options={"start": "x"})
    with pytest.raises(ConfigError, match=r"unknown start key.*north_m"):
        env.reset(seed=0, options={"start": {"x": 1}})
    with pytest.raises(ConfigError, match=r"'wind_mps'.*finite"):
        env.reset(seed=0, options={"wind_mps": "x"})
    with pytest.raises(ConfigError, match="wind_mps"):
        env.reset(seed=0, options={"wind_mps": float("nan")})
    env.reset(seed=0, options={"wind_mps": -3})  # any finite u flies
