from __future__ import annotations

import csv
import json
from pathlib import Path
from types import SimpleNamespace

import pytest

from thermalsoar.envs.errors import ConfigError
from thermalsoar.training import cli
from thermalsoar.training.cli.evaluate import resolve_source
from thermalsoar.training.evaluation.evaluate import episode_seed, evaluate, write_results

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
    argv = [
        "evaluate",
        str(tiny_run / "model.zip"),
        "--episodes",
        "2",
        "--winds",
        "0",
        "3",
        "--workers",
        "1",
        "--out",
        str(out),
    ]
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


AGENTS = Path(__file__).resolve().parents[3] / "training" / "agents"


def _shipped(name: str) -> tuple[dict, dict]:
    from thermalsoar.training.config import load_config

    agent = AGENTS / name
    cfg = load_config(agent / "config.yaml")
    return {"kind": "model", "path": str(agent / "model.zip"), "algorithm": cfg.algorithm.name}, cfg.env_options()


@pytest.mark.slow
@pytest.mark.parametrize(
    "name",
    [
        "pointmass_paper",
        "pointmass_air",
        "jsbsim_vulture",
        "plume_vulture",
        "plume_jsbsim",
        "jsbsim_stock_limits",
        "paper_any_heading_strong",
    ],
)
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


@pytest.mark.parametrize(
    "name", ["pointmass_paper", "pointmass_air", "plume_vulture", pytest.param("plume_jsbsim", marks=pytest.mark.slow)]
)
def test_untrained_policy_does_not_climb_on_the_shipped_protocol(tmp_path, name):
    """The climbing test above discriminates: the same episodes flown by a freshly
    initialised policy of the agent's kind (on JSBSim for plume_jsbsim) sink on average."""
    from stable_baselines3 import PPO

    from thermalsoar.training.learn.build import make_soaring_env

    _, options = _shipped(name)
    model = PPO("MlpPolicy", make_soaring_env(**options), seed=0, device="cpu")
    model.save(tmp_path / "untrained.zip")
    source = {"kind": "model", "path": str(tmp_path / "untrained.zip"), "algorithm": "ppo"}
    row = evaluate(source, options, [3.0], episodes=10, base_seed=0, record_episodes=0)["table"][0]
    assert row["climb_mean_mps"] < 0.0


# -- wind sensitivity check ------------------------------------------------------------------
SHORT = {"episode_s": 30.0}


def _wind_reader(env):
    """A deterministic pilot whose bank target depends on the observed wind and theta."""
    import math

    import numpy as np

    cfg = env.unwrapped.config
    w, t = cfg.observation.index("wind"), cfg.observation.index("theta")
    step = cfg.action_limits().bank_step_rad

    def act(obs, info):
        target = math.radians(25.0 + 15.0 * float(obs[w]) + 10.0 * float(obs[t]))
        return np.array([np.clip((target - info["commands_rad"][0]) / step, -1.0, 1.0), 0.0], dtype=np.float32)

    return act


def test_wind_check_wrapper_rewrites_only_wind_and_theta_of_every_frame():
    import numpy as np

    from thermalsoar.envs.soaring_env import ThermalSoaringEnv
    from thermalsoar.training.evaluation.wind_check import WindCheckObservation

    env = ThermalSoaringEnv(memory=3)
    shape = (4, len(env.config.observation))
    w, t = env.config.observation.index("wind"), env.config.observation.index("theta")
    raw, _ = env.reset(seed=5, options={"wind_mps": 3.0})
    told = WindCheckObservation(env, reported_wind_mps=5.0)
    lied, _ = told.reset(seed=5, options={"wind_mps": 3.0})
    raw, lied = raw.reshape(shape), lied.reshape(shape)
    assert raw[:, w] == pytest.approx((3.0 - 5.0) / 5.0) and lied[:, w] == pytest.approx(0.0, abs=1e-7)
    others = [i for i in range(shape[1]) if i != w]
    assert np.array_equal(lied[:, others], raw[:, others])
    blind = WindCheckObservation(env, zero_theta=True)
    obs, *_ = blind.step(np.zeros(2, np.float32))
    obs = obs.reshape(shape)
    assert np.all(obs[:, t] == 0.0) and obs[0, w] == pytest.approx(-0.4)
    with pytest.raises(ConfigError, match="reported_wind_mps"):
        WindCheckObservation(env, reported_wind_mps=25.0)
    with pytest.raises(ConfigError, match="'wind'"):
        WindCheckObservation(ThermalSoaringEnv(observation=("airspeed", "climb")), reported_wind_mps=3.0)


def test_wind_check_costs_the_circling_controller_nothing(tmp_path):
    """The controller ignores its observation: every paired difference is exactly zero,
    and the normal figures are the evaluation's own."""
    result = evaluate(CIRCLING, SHORT, [1.0, 3.0], episodes=2, record_episodes=0, wind_check=5.0)
    check = result["wind_check"]
    assert check["variants"] == ["wrong_u", "theta0"] and len(check["episodes"]) == 8
    for row, normal in zip(check["table"], result["table"], strict=True):
        assert row["climb_normal_mps"] == normal["climb_mean_mps"] and row["eta_normal"] == normal["eta_mean"]
        for v in ("wrong_u", "theta0"):
            assert row[f"d_climb_{v}_mps"] == 0.0 and row[f"d_eta_{v}"] == 0.0 and row[f"d_climb_{v}_se"] == 0.0
    write_results(result, tmp_path, figures=False)
    rows = list(csv.DictReader((tmp_path / "evaluation.csv").open()))
    assert [float(r["d_climb_wrong_u_mps"]) for r in rows] == [0.0, 0.0]
    assert float(rows[1]["reported_wind_mps"]) == 5.0
    assert json.loads((tmp_path / "evaluation.json").read_text())["wind_check"]["reported_wind_mps"] == 5.0
    plain = evaluate(CIRCLING, SHORT, [1.0, 3.0], episodes=2, record_episodes=0)
    assert "wind_check" not in plain and plain["episodes"] == result["episodes"]


def test_wind_check_sees_a_policy_that_reads_the_wind():
    source = {"kind": "callable", "name": "wind-reader", "make": _wind_reader}
    # "air": this pilot loops in the "paper" formulation, and two early ends score alike
    options = {**SHORT, "dynamics": "air"}
    result = evaluate(source, options, [3.0], episodes=2, record_episodes=0, wind_check=5.0)
    row = result["wind_check"]["table"][0]
    assert abs(row["d_climb_wrong_u_mps"]) > 1e-3 and abs(row["d_climb_theta0_mps"]) > 1e-3
    b = result["bounds"]
    assert row["d_eta_wrong_u"] == pytest.approx(row["d_climb_wrong_u_mps"] / (b["v_opt_mps"] - b["v_base_mps"]))
    assert row["d_climb_theta0_mps"] == pytest.approx(row["climb_theta0_mps"] - row["climb_normal_mps"])
    assert row["d_climb_wrong_u_se"] > 0.0
    parallel = evaluate(source, options, [3.0], episodes=2, record_episodes=0, wind_check=5.0, workers=2)
    assert parallel["wind_check"] == result["wind_check"]


def test_wind_check_option_and_its_reported_wind(tmp_path, capsys):
    from thermalsoar.training.evaluation.wind_check import reported_wind

    assert reported_wind(None, None, {}) is None
    assert reported_wind("midpoint", None, {}) == 3.0  # the env's default range, 0..6 m/s
    assert reported_wind("midpoint", str(AGENTS / "pointmass_air" / "model.zip"), {}) == 4.0  # 0..8 m/s
    with pytest.raises(ConfigError, match="--wind-check"):
        reported_wind("-1", None, {})
    argv = [
        "evaluate",
        "--controller",
        "circling",
        "--episodes",
        "1",
        "--winds",
        "3",
        "--workers",
        "1",
        "--env",
        "episode_s=10",
        "--no-figures",
        "--out",
        str(tmp_path),
        "--wind-check",
        "2",
    ]
    assert cli.main(argv) == 0
    assert "wind check: wrong u = the wind channel reports 2 m/s" in capsys.readouterr().out
    assert "d_eta_theta0_se" in (tmp_path / "evaluation.csv").read_text().splitlines()[0]


def test_workers_never_outnumber_the_episodes(monkeypatch):
    """issue 23 item 11: `evaluate --workers 1000` forked 1000 processes for one episode."""
    import multiprocessing
    import os

    from thermalsoar.training.episodes import WORKERS_PER_CORE, worker_count

    assert worker_count(1000, 1) == 1 and worker_count(3, 100) == 3
    assert worker_count(10_000, 10_000) == WORKERS_PER_CORE * (os.cpu_count() or 1)

    def no_pool(*args, **kwargs):
        raise AssertionError("a pool was started for one episode")

    monkeypatch.setattr(multiprocessing.context.ForkContext, "Pool", no_pool)
    result = evaluate(CIRCLING, {"episode_s": 5.0}, [3.0], 1, workers=1000)
    assert len(result["episodes"]) == 1
