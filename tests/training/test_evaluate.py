from __future__ import annotations

import csv
import json
from pathlib import Path
from types import SimpleNamespace

import pytest

from thermalsoar.envs.errors import ConfigError
from thermalsoar.training import cli
from thermalsoar.training.evaluate import episode_seed, evaluate, resolve_source, write_results

CIRCLING = {"kind": "controller", "name": "circling"}
FIGURES = ("violins.png", "trajectories_3d.png", "position_hist.png", "climb_theta_hist.png", "attitude_std.png")


def test_episode_seeds_depend_only_on_base_wind_index():
    assert episode_seed(0, 3.0, 4) == episode_seed(0, 3.0, 4)
    assert len({episode_seed(0, u, i) for u in (0.0, 1.0, 3.0) for i in range(5)}) == 15
    assert episode_seed(0, 3.0, 4) != episode_seed(1, 3.0, 4)


def test_controller_protocol_writes_table_and_figures(tmp_path):
    result = evaluate(CIRCLING, {}, [1.0, 3.0], episodes=2, base_seed=0, record_episodes=2)
    paths = write_results(result, tmp_path)
    assert {p.name for p in paths} >= {"evaluation.json", "evaluation.csv", *FIGURES}
    rows = list(csv.DictReader((tmp_path / "evaluation.csv").open()))
    assert [float(r["wind_mps"]) for r in rows] == [1.0, 3.0]
    data = json.loads((tmp_path / "evaluation.json").read_text())
    assert len(data["episodes"]) == 4 and data["bounds"]["v_base_mps"] < 0 < data["bounds"]["v_opt_mps"]
    t = data["table"][0]
    assert t["episodes"] == 2 and sum(t["terminations"].values()) == 2
    assert t["eta_mean"] == pytest.approx((t["climb_mean_mps"] - t["v_base_mps"]) / (t["v_opt_mps"] - t["v_base_mps"]))


def test_same_seeds_give_identical_results_in_parallel_too():
    a = evaluate(CIRCLING, {}, [0.0, 2.0], episodes=2, base_seed=7, record_episodes=0)
    b = evaluate(CIRCLING, {}, [0.0, 2.0], episodes=2, base_seed=7, workers=2, record_episodes=0)
    c = evaluate(CIRCLING, {}, [0.0, 2.0], episodes=2, base_seed=8, record_episodes=0)
    assert a["episodes"] == b["episodes"]
    assert a["episodes"] != c["episodes"]


@pytest.mark.slow
def test_model_evaluation_uses_the_run_config(tiny_run, tmp_path):
    out = tmp_path / "eval"
    argv = ["evaluate", str(tiny_run / "model.zip"), "--episodes", "2", "--winds", "0", "3",
            "--workers", "1", "--out", str(out)]
    assert cli.main(argv) == 0
    first = json.loads((out / "evaluation.json").read_text())
    assert first["source"]["algorithm"] == "ddpg" and (out / "violins.png").is_file()
    assert cli.main([*argv, "--no-figures"]) == 0
    again = json.loads((out / "evaluation.json").read_text())
    assert first["episodes"] == again["episodes"]


def test_source_errors_are_clear(tmp_path):
    args = SimpleNamespace(controller=None, model=str(tmp_path / "x.zip"), algorithm=None, plant=None, env=None)
    with pytest.raises(ConfigError, match="does not exist"):
        resolve_source(args)
    args = SimpleNamespace(controller="circling", model=None, algorithm=None, plant=None, env=["wingspan=3"])
    with pytest.raises(ConfigError, match="wingspan"):
        resolve_source(args)
    args = SimpleNamespace(controller="circling", model=None, algorithm=None, plant="jsbsim", env=["memory=4"])
    source, options = resolve_source(args)
    assert options == {"plant": "jsbsim", "memory": 4} and source == CIRCLING


AGENTS = Path(__file__).resolve().parents[2] / "training" / "agents"


def _shipped(name: str) -> tuple[dict, dict]:
    from thermalsoar.training.config import load_config

    agent = AGENTS / name
    cfg = load_config(agent / "config.yaml")
    return {"kind": "model", "path": str(agent / "model.zip"), "algorithm": cfg.algorithm.name}, cfg.env_options()


@pytest.mark.slow
@pytest.mark.parametrize("name", ["pointmass_nominal", "jsbsim_vulture"])
def test_shipped_agent_climbs_at_3_mps_on_its_own_plant(name):
    """The issue's acceptance test: 10 seeded episodes at u = 3 m/s on the agent's own plant
    and start distance, deterministic policy: every episode flies its 200 s, the mean climb
    rate is positive, and the agent beats the scripted circler on the same episodes."""
    source, options = _shipped(name)
    row = evaluate(source, options, [3.0], episodes=10, base_seed=0, record_episodes=0)["table"][0]
    circler = evaluate(CIRCLING, options, [3.0], episodes=10, base_seed=0, record_episodes=0)["table"][0]
    assert row["terminations"] == {"time_limit": 10}
    assert row["climb_mean_mps"] > 0.0
    assert row["climb_mean_mps"] > circler["climb_mean_mps"] + 0.2


def test_untrained_policy_does_not_climb_on_the_shipped_protocol(tmp_path):
    """The climbing test above discriminates: the same episodes flown by a freshly
    initialised policy of the point-mass agent's kind sink on average."""
    from stable_baselines3 import PPO

    from thermalsoar.training.train import make_soaring_env

    _, options = _shipped("pointmass_nominal")
    model = PPO("MlpPolicy", make_soaring_env(**options), seed=0, device="cpu")
    model.save(tmp_path / "untrained.zip")
    source = {"kind": "model", "path": str(tmp_path / "untrained.zip"), "algorithm": "ppo"}
    row = evaluate(source, options, [3.0], episodes=10, base_seed=0, record_episodes=0)["table"][0]
    assert row["climb_mean_mps"] < 0.0
