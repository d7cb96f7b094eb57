"""The clusters experiment (paper Fig. 7): activations, k by the knee, theta association, end to end."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from thermalsoar.envs.errors import ConfigError
from thermalsoar.training import cli
from thermalsoar.training.experiments import clusters as cl
from thermalsoar.training.experiments.curve import SNAPSHOT_DIR, SNAPSHOT_NAME, read_curve


def _blobs(n_per: int = 150, dim: int = 8, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    centres = 10.0 * np.eye(4, dim)  # four centres 14 apart, spread 1
    truth = np.repeat(np.arange(4), n_per)
    return centres[truth] + rng.normal(size=(len(truth), dim)), truth


# -- k by the knee ---------------------------------------------------------------------------------
def test_the_knee_finds_four_well_separated_blobs_and_labels_them():
    x, truth = _blobs()
    fit = cl.cluster(x, k_max=10, seed=0, n_init=4)
    assert fit.k == 4
    assert sorted(fit.sse_by_k) == list(range(1, 11))
    assert all(a >= b for a, b in zip(list(fit.sse_by_k.values()), list(fit.sse_by_k.values())[1:]))
    for blob in range(4):  # each blob is one cluster, each cluster one blob
        assert len(set(fit.labels[truth == blob])) == 1
    assert len(set(fit.labels)) == 4
    np.testing.assert_array_equal(fit.predict(x), fit.labels)


def test_without_a_knee_the_fallback_takes_ninety_percent_of_the_drop():
    straight = {k: 10.0 - k for k in range(1, 11)}  # a straight line: no knee
    assert cl.choose_k(straight) == 10  # the drop reaches 90 % only at the last k
    assert cl.choose_k({1: 5.0, 2: 5.0, 3: 5.0}) == 1  # no drop at all
    assert cl.choose_k({1: 4.0, 2: 1.0}) == 2  # too few points for a knee: the fallback
    with pytest.raises(ConfigError):
        cl.choose_k({})
    # identical vectors: no more clusters than distinct vectors, k = 1
    assert cl.cluster(np.ones((20, 3)), k_max=5).k == 1


# -- activations -----------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def env():
    from thermalsoar.envs.soaring_env import ThermalSoaringEnv

    e = ThermalSoaringEnv()
    yield e
    e.close()


def _observations(env, n: int = 12) -> np.ndarray:
    obs, _ = env.reset(seed=4)
    rows = [obs]
    for _ in range(n - 1):
        obs, *_ = env.step(env.action_space.sample())
        rows.append(obs)
    return np.array(rows)


def test_ppo_activations_are_the_hidden_layers_of_the_policy_network(env):
    import torch
    from stable_baselines3 import PPO

    model = PPO("MlpPolicy", env, policy_kwargs={"net_arch": {"pi": [8, 5], "vf": [7]}}, device="cpu", seed=1)
    obs = _observations(env)
    got = cl.activations(model, obs)
    assert got.shape == (len(obs), 8 + 5)  # the sum of the hidden sizes; the value net's 7 are not in it
    w = {k: v.numpy() for k, v in model.policy.mlp_extractor.policy_net.state_dict().items()}
    h1 = np.tanh(obs @ w["0.weight"].T + w["0.bias"])  # PPO's default activation: tanh
    h2 = np.tanh(h1 @ w["2.weight"].T + w["2.bias"])
    np.testing.assert_allclose(got, np.hstack([h1, h2]), atol=1e-5)
    with torch.no_grad():  # the last hidden layer is what the action head reads
        mean = model.policy.action_net(torch.as_tensor(got[:, 8:])).numpy()
    action, _ = model.predict(obs, deterministic=True)
    np.testing.assert_allclose(action, np.clip(mean, -1, 1), atol=1e-5)


def test_td3_activations_leave_out_the_output_layer(env):
    from stable_baselines3 import TD3

    model = TD3("MlpPolicy", env, policy_kwargs={"net_arch": {"pi": [6, 4], "qf": [5]}}, device="cpu", seed=1)
    obs = _observations(env)
    got = cl.activations(model, obs)
    assert got.shape == (len(obs), 6 + 4)
    w = {k: v.numpy() for k, v in model.policy.actor.mu.state_dict().items()}
    h1 = np.maximum(obs @ w["0.weight"].T + w["0.bias"], 0.0)  # ReLU
    h2 = np.maximum(h1 @ w["2.weight"].T + w["2.bias"], 0.0)
    np.testing.assert_allclose(got, np.hstack([h1, h2]), atol=1e-5)
    action, _ = model.predict(obs, deterministic=True)
    np.testing.assert_allclose(action, np.tanh(h2 @ w["4.weight"].T + w["4.bias"]), atol=1e-5)


def test_sac_activations_are_the_actors_latent_layers(env):
    import torch
    from stable_baselines3 import SAC

    model = SAC("MlpPolicy", env, policy_kwargs={"net_arch": {"pi": [6, 3], "qf": [5]}}, device="cpu", seed=1)
    obs = _observations(env)
    got = cl.activations(model, obs)
    assert got.shape == (len(obs), 6 + 3) and (got >= 0).all()  # ReLU outputs
    with torch.no_grad():
        mean = model.actor.mu(torch.as_tensor(got[:, 6:])).numpy()
    action, _ = model.predict(obs, deterministic=True)
    np.testing.assert_allclose(action, np.tanh(mean), atol=1e-5)


def test_activations_of_another_policy_are_refused():
    class Other:
        policy = object()

    with pytest.raises(ConfigError, match="PPO, SAC, TD3 or DDPG"):
        cl.activations(Other(), np.zeros((1, 3)))


# -- labels and theta ------------------------------------------------------------------------------
def test_theta_association_is_high_for_a_function_of_theta_and_near_zero_for_random_labels():
    rng = np.random.default_rng(2)
    theta = rng.uniform(-math.pi, math.pi, 6000)
    quarter = cl.theta_bin(theta) // 3  # four 90-deg sectors
    assert cl.theta_association(quarter, theta) == pytest.approx(1.0)
    smooth = (np.cos(theta) > 0.3).astype(int) + 2 * (np.sin(theta) > 0).astype(int)  # not bin-aligned
    assert cl.theta_association(smooth, theta) > 0.7
    assert cl.theta_association(rng.integers(0, 4, len(theta)), theta) < 0.01
    assert cl.theta_association(np.zeros(len(theta), int), theta) == 0.0
    hist = cl.label_histogram(quarter, theta, 4)
    assert hist.shape == (4, 12) and hist.sum() == len(theta)
    assert all(np.count_nonzero(row) == 3 for row in hist)  # each sector fills its 3 bins only


def test_search_cluster_and_snapshot_ages():
    t = np.arange(200.0)
    labels = [np.where(t < 8, 3, t.astype(int) % 3) for _ in range(4)]
    labels[3] = t.astype(int) % 3  # one episode without the search
    found = cl.search_cluster(labels, [t] * 4, k=4)
    assert found == {"cluster": 3, "start_share": 1.0, "episodes_frac": 0.75}
    rows = [{"step": s, "eta_mean": e} for s, e in [(0, -1.0), (10, -0.5), (20, 0.1), (30, 0.4), (40, 0.9)]]
    picked = cl.pick_snapshots(rows, {0, 10, 20, 30, 40})
    assert {age: r["step"] for age, r in picked.items()} == {"young": 10, "intermediate": 20, "expert": 40}
    picked = cl.pick_snapshots(rows, {0, 10, 30, 40})  # no snapshot of step 20
    assert picked["intermediate"]["step"] == 30
    with pytest.raises(ConfigError, match="snapshot"):
        cl.pick_snapshots(rows, set())


# -- end to end ------------------------------------------------------------------------------------
@pytest.mark.slow
def test_tiny_clusters_experiment_writes_results_figures_and_claims(tmp_path):
    out = tmp_path / "clusters"
    argv = [
        "experiment",
        "clusters",
        "--budget-s",
        "3",
        "--seeds",
        "1",
        "--episodes",
        "1",
        "--address",
        "local",
        "--workers",
        "1",
        "--curve-points",
        "3",
        "--curve-episodes",
        "1",
        "--out",
        str(out),
    ]
    assert cli.main(argv) == 0
    for name in (
        "results.json",
        "README.md",
        "learning_curves.png",
        "cluster_sse.png",
        "cluster_tracks.png",
        "cluster_theta.png",
    ):
        assert (out / name).is_file(), name
    run = out / "runs" / "nominal" / "seed_0"
    curve = read_curve(run / "curve.csv")
    assert len(curve) >= 2 and curve[0]["step"] == 0
    for row in curve:  # a policy snapshot for every learning-curve point
        assert (run / SNAPSHOT_DIR / SNAPSHOT_NAME.format(step=row["step"])).is_file()
    analysis = json.loads((run / "result.json").read_text())["analysis"]
    ages = {a["age"]: a for a in analysis["ages"]}
    assert list(ages) == list(cl.AGES)
    assert ages["young"]["step"] > 0 and ages["expert"]["step"] == curve[-1]["step"]
    for a in ages.values():
        assert 1 <= a["k"] <= cl.K_MAX and 0.0 <= a["theta_association"] <= 1.0
        assert np.sum(a["theta_histogram"]) == a["decisions"] > 0
        assert [t["wind_mps"] for t in a["tracks"]] == [1.0, 2.0]
    results = json.loads((out / "results.json").read_text())
    assert [c["held"] in (True, False) for c in results["claims"]] == [True, True, True]  # all measured
    assert [r["age"] for r in results["variants"][0]["analysis"]] == list(cl.AGES)
    text = (out / "README.md").read_text()
    assert "## Analysis" in text and "about four clusters" in text and "![cluster_theta](cluster_theta.png)" in text
