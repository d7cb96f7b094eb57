"""Seeded evaluation episodes flown N at a time equal the scalar env's, episode by episode."""

from __future__ import annotations

import pytest

from thermalsoar.envs.soaring_env import ThermalSoaringEnv
from thermalsoar.training.episodes import episode_plan
from thermalsoar.training.evaluation.batch_eval import batched_episodes, can_batch, model_batch_policy
from thermalsoar.training.evaluation.evaluate import episode_row, policy_actor

KEYS = (
    "mean_climb_mps",
    "eta",
    "duration_s",
    "time_in_thermal_frac",
    "mean_distance_m",
    "flown_climb_mps",
    "bank_std_deg",
    "alpha_std_deg",
    "episode_return",
)


def _model(options, seed=0):
    from stable_baselines3 import PPO

    env = ThermalSoaringEnv(**options)
    return PPO("MlpPolicy", env, policy_kwargs={"net_arch": [32, 32]}, seed=seed, device="cpu")


@pytest.mark.parametrize("dynamics", ["paper", "air"])
def test_batched_episodes_equal_the_scalar_envs(dynamics):
    options = {"dynamics": dynamics, "episode_s": 60.0, "start_distance_m": [0.0, 60.0]}
    model = _model(options)
    plan = episode_plan(0, [0.0, 3.0, 6.0], 4)
    rows = batched_episodes(model_batch_policy(model), options, [(u, seed) for u, _, seed in plan])
    env = ThermalSoaringEnv(**options)
    act = policy_actor(model)
    endings = set()
    for (u, _, seed), row in zip(plan, rows, strict=True):
        expected = episode_row(env, act, u, seed)
        assert row["termination"] == expected["termination"] and row["seed"] == seed
        assert row["wind_mps"] == expected["wind_mps"] == u
        for key in KEYS:
            if key == "episode_return":  # summed in another order: the last bit
                assert row[key] == pytest.approx(expected[key], rel=1e-12), (u, seed, key)
            else:  # the same flight, bit for bit (the policy's rows: training/policies/policy.py, MIN_ROWS)
                assert row[key] == expected[key], (u, seed, key)
        endings.add(row["termination"])
    assert len(endings) >= 1


def test_batches_split_and_keep_the_order():
    options = {"episode_s": 20.0}
    model = _model(options)
    jobs = [(u, seed) for u, _, seed in episode_plan(3, [1.0, 2.0], 5)]
    whole = batched_episodes(model_batch_policy(model), options, jobs)
    split = batched_episodes(model_batch_policy(model), options, jobs, max_batch=3)
    assert [r["seed"] for r in split] == [s for _, s in jobs]
    for a, b in zip(whole, split, strict=True):
        assert a["mean_climb_mps"] == pytest.approx(b["mean_climb_mps"], rel=1e-6, abs=1e-9)
    assert can_batch(options) and not can_batch({"plant": "jsbsim"})


def test_evaluate_flies_a_model_batched_with_the_scalar_paths_figures(tmp_path):
    """``evaluate`` flies a plain SB3 model's unrecorded episodes on the batched env: the
    table equals the one-env-at-a-time path's (here a callable source of the same model)."""
    from thermalsoar.training.evaluation.evaluate import evaluate

    options = {"episode_s": 40.0}
    model = _model(options, seed=4)
    path = tmp_path / "model.zip"
    model.save(path)
    batched = evaluate(
        {"kind": "model", "path": str(path), "algorithm": "ppo"}, options, [1.0, 4.0], 4, record_episodes=1
    )
    scalar = evaluate(
        {"kind": "callable", "name": "same", "make": lambda env: policy_actor(model)},
        options,
        [1.0, 4.0],
        4,
        record_episodes=1,
    )
    assert [(r["wind_mps"], r["index"]) for r in batched["episodes"]] == [(u, i) for u in (1.0, 4.0) for i in range(4)]
    for a, b in zip(batched["episodes"], scalar["episodes"], strict=True):
        assert a["seed"] == b["seed"] and a["termination"] == b["termination"]
        assert a["mean_climb_mps"] == pytest.approx(b["mean_climb_mps"], rel=1e-5, abs=1e-6)
    for a, b in zip(batched["table"], scalar["table"], strict=True):
        assert a["eta_mean"] == pytest.approx(b["eta_mean"], rel=1e-5, abs=1e-6)


def test_a_batched_evaluation_runs_torch_on_one_thread_and_restores_it():
    import torch

    before = torch.get_num_threads()
    seen: list[int] = []

    def policy(obs):
        seen.append(torch.get_num_threads())
        return torch.zeros(obs.shape[0], 2).numpy()

    torch.set_num_threads(2)
    try:
        batched_episodes(policy, {"episode_s": 3.0}, [(3.0, 1), (0.0, 2)])
        assert seen and set(seen) == {1}  # small batches: torch's thread barriers cost more than the work
        assert torch.get_num_threads() == 2
    finally:
        torch.set_num_threads(before)


def test_what_the_batched_env_cannot_fly_flies_one_env_at_a_time(tmp_path):
    """An autopilot between policy and plant re-plans within the decision, which only the
    scalar env does: ``evaluate`` flies such a model's episodes there instead of failing."""
    from thermalsoar.training.evaluation.evaluate import evaluate

    limited = {"episode_s": 20.0, "autopilot_limits_deg": [45.0, 20.0, -25.0]}
    assert not can_batch(limited)
    model = _model({"episode_s": 20.0}, seed=5)
    path = tmp_path / "model.zip"
    model.save(path)
    result = evaluate({"kind": "model", "path": str(path), "algorithm": "ppo"}, limited, [2.0], 3, record_episodes=0)
    assert [r["index"] for r in result["episodes"]] == [0, 1, 2]
