"""One episode runner and one seeding scheme for fly, evaluate and compare."""

from __future__ import annotations

import math

import numpy as np
import pytest

from thermalsoar.envs.errors import ConfigError
from thermalsoar.envs.soaring_env import ThermalSoaringEnv
from thermalsoar.training.episodes import episode_plan, episode_seed, run_episode
from thermalsoar.training.evaluation.evaluate import evaluate
from thermalsoar.training.policies.policy import controller_policy

CIRCLING = {"kind": "controller", "name": "circling"}


def test_seeds_of_non_negative_winds_are_those_of_the_shipped_tables():
    """The agents' READMEs quote tables flown with seeds from (base seed, u, episode):
    these values were produced by the evaluation before the runner was shared."""
    assert episode_seed(0, 3.0, 4) == 4095604035
    assert episode_seed(0, 0.0, 0) == 2968811710
    assert episode_seed(7, 2.5, 99) == 93753540
    assert episode_seed(0, -0.0, 0) == episode_seed(0, 0.0, 0)


def test_any_finite_wind_has_a_seed_and_bad_ones_are_config_errors():
    seeds = {episode_seed(0, u, 0) for u in (-3.0, 3.0, -0.5, 0.5, 1e300, -1e300)}
    assert len(seeds) == 6  # -u and +u start differently
    for base, u, i, word in (
        (0, math.nan, 0, "wind"),
        (0, math.inf, 0, "wind"),
        (-1, 3.0, 0, "seed"),
        (0, 3.0, -1, "episode"),
        (0, "3", 0, "wind"),
    ):
        with pytest.raises(ConfigError, match=word):
            episode_seed(base, u, i)
    with pytest.raises(ConfigError, match="episodes"):
        episode_plan(0, [3.0], 0)
    assert [(u, i) for u, i, _ in episode_plan(0, [1.0, 3.0], 2)] == [(1.0, 0), (1.0, 1), (3.0, 0), (3.0, 1)]


def test_run_episode_returns_summary_and_trajectory_and_shows_every_step():
    env = ThermalSoaringEnv(episode_s=10.0)
    seen = []
    summary, trajectory = run_episode(
        env,
        controller_policy("circling", env.config),
        5,
        {"wind_mps": 2.0},
        lambda obs, info: seen.append(info["time_s"]),
    )
    assert summary["seed"] == 5 and summary["wind_mps"] == 2.0 and summary["termination"] == "time_limit"
    assert summary["bank_std_deg"] >= 0.0 and summary["alpha_std_deg"] >= 0.0
    assert seen == pytest.approx([float(t) for t in range(11)])  # the reset and the 10 decisions
    assert trajectory["time_s"][-1] == pytest.approx(10.0) and len(trajectory["north_m"]) == 11
    again, _ = run_episode(env, controller_policy("circling", env.config), 5, {"wind_mps": 2.0})
    assert again == summary


def test_fly_and_evaluate_start_alike_for_the_same_seed(tmp_path):
    from thermalsoar.training.cli.fly import fly_episodes

    flown = fly_episodes("pointmass", "circling", [3.0, -3.0], 2, 4, tmp_path, {"episode_s": 20.0}, verbose=False)[
        "episodes"
    ]
    evaluated = evaluate(CIRCLING, {"episode_s": 20.0}, [3.0, -3.0], 2, base_seed=4, record_episodes=0)["episodes"]
    assert [r["seed"] for r in flown] == [r["seed"] for r in evaluated]
    for a, b in zip(flown, evaluated, strict=True):
        for key in ("wind_mps", "mean_climb_mps", "mean_distance_m", "eta", "bank_std_deg"):
            assert a[key] == b[key], key
    assert flown[2]["wind_mps"] == -3.0  # a negative u flies (towards the south)


def test_compare_starts_where_episode_0_of_evaluate_starts(tmp_path):
    from thermalsoar.training.analysis.compare import compare_policy

    report = compare_policy("circling", tmp_path, wind_mps=3.0, duration_s=5.0, seed=3, plants=["air"])
    env = ThermalSoaringEnv(glider="vulture", dynamics="air", episode_s=5.0)
    env.reset(seed=episode_seed(3, 3.0, 0), options={"wind_mps": 3.0})
    start = report["starts"]["pointmass-air"]
    assert start["north_m"] == pytest.approx(env.plant.state.north_m)
    assert start["east_m"] == pytest.approx(env.plant.state.east_m)
    assert start["heading_rad"] == pytest.approx(env.plant.state.heading_rad)
    assert len(report["trajectories"]["pointmass-air"]) == 6  # the start and 5 decisions
    assert np.isfinite(report["summaries"]["pointmass-air"]["mean_climb_mps"])
