"""``thermalsoar export``: the ONNX actor gives the SB3 model's deterministic actions, and
flies (``fly``, the policy loaders) without importing torch."""

from __future__ import annotations

import hashlib
import json
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

from thermalsoar.envs.errors import ConfigError
from thermalsoar.envs.observation import SCALES
from thermalsoar.training.cli import main
from thermalsoar.training.policies.export import export_onnx
from thermalsoar.training.policies.onnx_policy import OnnxPolicy, env_options_from_metadata
from thermalsoar.training.policies.policy import env_config_for, env_options_for, load_model, load_policy

AGENT = Path(__file__).resolve().parents[3] / "training" / "agents" / "pointmass_air" / "model.zip"
TOL = 1e-5


@pytest.fixture(scope="module", autouse=True)
def one_torch_thread():
    """torch on one thread, as the bridge runs it: a pool of two sharing the two cores with
    other work is ten times slower per single-observation predict."""
    import torch

    threads = torch.get_num_threads()
    torch.set_num_threads(1)
    yield
    torch.set_num_threads(threads)


@pytest.fixture(scope="module")
def shipped(tmp_path_factory) -> Path:
    """The shipped point-mass agent, exported through the CLI."""
    out = tmp_path_factory.mktemp("onnx") / "pointmass_air.onnx"
    assert main(["export", str(AGENT), "--onnx", str(out)]) == 0
    return out


@pytest.fixture(scope="module")
def observations() -> np.ndarray:
    """1,000 observations: 600 from the shipped agent's rollouts in its own env (six winds),
    400 uniform in the observation space [-1, 1]^54."""
    from thermalsoar.envs.soaring_env import ThermalSoaringEnv

    config = env_config_for(str(AGENT)).replace(episode_s=100.0)
    env = ThermalSoaringEnv(config=config)
    policy = load_policy(str(AGENT), config)
    seen = []
    for i, u in enumerate((0.0, 1.0, 2.0, 3.0, 4.5, 6.0)):
        obs, info = env.reset(seed=100 + i, options={"wind_mps": u})
        done = False
        while not done:
            seen.append(obs)
            obs, _, terminated, truncated, info = env.step(policy(obs, info))
            done = terminated or truncated
    rollouts = np.array(seen, dtype=np.float32)[:600]
    assert len(rollouts) == 600 and np.ptp(rollouts, axis=0).max() > 1.0  # real flight, not one state
    random = np.random.default_rng(7).uniform(-1.0, 1.0, size=(400, rollouts.shape[1])).astype(np.float32)
    return np.concatenate([rollouts, random])


def torch_actions(model, observations: np.ndarray) -> np.ndarray:
    return np.array([model.predict(obs, deterministic=True)[0] for obs in observations], dtype=np.float64)


def test_shipped_agent_onnx_actions_equal_torch_on_1000_observations(shipped, observations):
    model = load_model(AGENT)
    onnx_policy = load_policy(str(shipped), env_config_for(str(shipped)))
    assert isinstance(onnx_policy, OnnxPolicy)
    got = np.array([onnx_policy(obs, {}) for obs in observations])
    want = torch_actions(model, observations)
    assert got.shape == want.shape == (1000, 2) and got.dtype == np.float32
    assert np.abs(got - want).max() <= TOL
    assert np.abs(want).max() > 0.5  # the agent acts: a constant output would not test much
    np.testing.assert_allclose(onnx_policy.predict_batch(observations), got, atol=1e-6)


def test_metadata_names_the_spec_the_source_and_the_version(shipped):
    import onnx

    props = {p.key: json.loads(p.value) for p in onnx.load(str(shipped)).metadata_props}
    meta = {k.removeprefix("thermalsoar."): v for k, v in props.items()}
    assert meta["algorithm"] == "PPO" and meta["source_model"] == "model.zip"
    assert meta["source_sha256"] == hashlib.sha256(AGENT.read_bytes()).hexdigest()
    from importlib.metadata import version

    assert meta["thermalsoar_version"] == version("thermalsoar")
    want = env_config_for(str(AGENT))
    for name in ("observation", "actions"):
        assert meta[name] == list(getattr(want, name))
    for name in (
        "memory",
        "bank_step_deg",
        "alpha_step_deg",
        "bank_limit_deg",
        "alpha_limit_deg",
        "dynamics",
        "observed_velocity",
        "decision_s",
        "plant",
        "glider",
    ):
        assert meta[name] == getattr(want, name), name
    assert meta["dynamics"] == "air" and meta["observed_velocity"] == "air"
    assert meta["observation_scales"] == {v: list(SCALES[v]) for v in want.observation}
    assert meta["observation_shape"] == [54] and meta["action_shape"] == [2]
    assert meta["observation_normalization"] == "none"  # training normalises rewards only
    assert meta["action_output"] == {"kind": "clip", "low": [-1.0, -1.0], "high": [1.0, 1.0]}
    policy = OnnxPolicy(shipped)
    assert policy.env_config == want
    assert env_options_for(str(shipped)) == env_options_for(str(AGENT))


def _tiny_model(name: str, env, use_sde: bool = False, squash: bool = False):
    """A fresh SB3 model with 8-8 nets and weights drawn wider than usual, so that outputs
    reach SB3's clipping (PPO) and tanh saturation (SAC, TD3, DDPG, squashed gSDE)."""
    import stable_baselines3
    import torch

    cls = getattr(stable_baselines3, name.upper())
    net = {"net_arch": [8, 8], **({"squash_output": True} if squash else {})}
    extra = {"n_steps": 16, "batch_size": 16} if name == "ppo" else {"buffer_size": 64, "learning_starts": 0}
    if use_sde:
        extra["use_sde"] = True
    model = cls("MlpPolicy", env, policy_kwargs=net, seed=1, device="cpu", **extra)
    spread = 3.0 if name == "ppo" else 2.0  # tanh hidden layers (PPO) damp, ReLU ones (the others) do not
    generator = torch.Generator().manual_seed(0)
    with torch.no_grad():
        for module in model.policy.modules():
            if isinstance(module, torch.nn.Linear):
                gain = spread / module.in_features**0.5
                module.weight.copy_(torch.randn(module.weight.shape, generator=generator) * gain)
    return model


@pytest.mark.parametrize(
    "name, use_sde, squash",
    [("ppo", False, False), ("ppo", True, True), ("sac", False, False), ("td3", False, False), ("ddpg", False, False)],
    ids=["ppo", "ppo_squashed_gsde", "sac", "td3", "ddpg"],
)
def test_fresh_tiny_model_of_each_family_exports_exactly(name, use_sde, squash, observations, tmp_path):
    from thermalsoar.envs.soaring_env import ThermalSoaringEnv

    options = env_options_for(str(AGENT))
    model = _tiny_model(name, ThermalSoaringEnv(**options), use_sde, squash)
    model.save(tmp_path / "model.zip")
    info = export_onnx(tmp_path / "model.zip", tmp_path / "tiny.onnx", env_options=options, algorithm=name)
    assert info["algorithm"] == name.upper() and info["max_action_difference"] <= TOL
    got = OnnxPolicy(tmp_path / "tiny.onnx").predict_batch(observations)
    want = torch_actions(load_model(tmp_path / "model.zip"), observations)
    assert np.abs(got - want).max() <= TOL, name
    clipped = name == "ppo" and not squash
    assert info["action_output"]["kind"] == ("clip" if clipped else "unscale")
    assert np.mean(np.abs(got) > 0.999) > 0.05  # outputs reach the bounds: clip and tanh exercised
    assert np.mean(np.abs(got) < 0.99) > 0.03  # and not only the bounds


class AsymmetricBoxEnv(gym.Env):
    """Spaces only: an action space away from [-1, 1] shows the unscaling and clipping."""

    observation_space = gym.spaces.Box(-3.0, 3.0, shape=(4,), dtype=np.float32)
    action_space = gym.spaces.Box(np.array([-2.0, 0.0], np.float32), np.array([3.0, 0.5], np.float32))

    def reset(self, seed=None, options=None):
        return np.zeros(4, np.float32), {}

    def step(self, action):
        return np.zeros(4, np.float32), 0.0, True, False, {}


@pytest.mark.parametrize("name", ["ppo", "sac", "td3"])
def test_actor_graph_maps_to_an_asymmetric_action_space(name):
    import onnxruntime

    from thermalsoar.training.policies.export import actor_to_onnx, deterministic_actor

    model = _tiny_model(name, AsymmetricBoxEnv())
    data = actor_to_onnx(deterministic_actor(model.policy), 4, {"format": "test"})
    session = onnxruntime.InferenceSession(data, providers=["CPUExecutionProvider"])
    obs = np.random.default_rng(3).uniform(-3.0, 3.0, size=(500, 4)).astype(np.float32)
    got = session.run(["action"], {"observation": obs})[0]
    want, _ = model.predict(obs, deterministic=True)
    assert np.abs(got - want).max() <= TOL
    assert got[:, 0].min() < -1.5 and got[:, 0].max() > 2.5
    assert 0.0 <= got[:, 1].min() < 0.1 and 0.4 < got[:, 1].max() <= 0.5


def test_vec_normalize_observation_statistics_are_built_in(tmp_path, observations):
    import stable_baselines3
    from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

    from thermalsoar.envs.soaring_env import ThermalSoaringEnv

    options = env_options_for(str(AGENT))
    normalizer = VecNormalize(DummyVecEnv([lambda: ThermalSoaringEnv(**options)]), norm_obs=True, clip_obs=2.0)
    rng = np.random.default_rng(5)
    normalizer.obs_rms.mean = rng.uniform(-0.5, 0.5, 54)
    normalizer.obs_rms.var = rng.uniform(0.01, 0.5, 54)
    normalizer.save(str(tmp_path / "vecnormalize.pkl"))
    model = stable_baselines3.PPO(
        "MlpPolicy", normalizer, n_steps=16, batch_size=16, seed=2, device="cpu", policy_kwargs={"net_arch": [16]}
    )
    model.save(tmp_path / "model.zip")
    info = export_onnx(
        tmp_path / "model.zip", tmp_path / "norm.onnx", env_options=options, vec_normalize=tmp_path / "vecnormalize.pkl"
    )
    assert info["observation_normalization"]["kind"] == "vec_normalize"
    got = OnnxPolicy(tmp_path / "norm.onnx").predict_batch(observations)
    want = torch_actions(model, normalizer.normalize_obs(observations))  # SB3's own normalisation
    assert np.abs(got - want).max() <= TOL
    assert np.abs(got - torch_actions(model, observations)).max() > 1e-2  # it mattered


def test_export_cli_takes_the_env_config_and_refuses_a_mismatch(tmp_path, capsys):
    import stable_baselines3

    from thermalsoar.envs.soaring_env import ThermalSoaringEnv

    model = stable_baselines3.TD3(
        "MlpPolicy", ThermalSoaringEnv(memory=2), buffer_size=64, seed=0, device="cpu", policy_kwargs={"net_arch": [8]}
    )
    model.save(tmp_path / "m.zip")
    assert main(["export", str(tmp_path / "m.zip"), "--onnx", str(tmp_path / "a.onnx")]) == 2
    err = capsys.readouterr().err
    assert "(18,)" in err and "(54,)" in err and not (tmp_path / "a.onnx").exists()
    (tmp_path / "env.yaml").write_text("env: {memory: 2, bank_limit_deg: 40}\n")
    assert (
        main(
            [
                "export",
                str(tmp_path / "m.zip"),
                "--onnx",
                str(tmp_path / "a.onnx"),
                "--env-config",
                str(tmp_path / "env.yaml"),
            ]
        )
        == 0
    )
    assert "max |onnx - torch|" in capsys.readouterr().out
    config = OnnxPolicy(tmp_path / "a.onnx").env_config
    assert config.memory == 2 and config.bank_limit_deg == 40.0
    assert main(["export", str(tmp_path / "m.zip"), "--onnx", str(tmp_path / "a.pt")]) == 2


def test_foreign_broken_or_rescaled_files_are_refused(shipped, tmp_path):
    import onnx
    import torch

    from thermalsoar.training.policies.export import actor_to_onnx

    (tmp_path / "junk.onnx").write_bytes(b"not a model")
    with pytest.raises(ConfigError, match="cannot load"):
        OnnxPolicy(tmp_path / "junk.onnx")
    (tmp_path / "plain.onnx").write_bytes(actor_to_onnx(torch.nn.Linear(54, 2), 54, {}))
    with pytest.raises(ConfigError, match="not a thermalsoar policy"):
        load_policy(str(tmp_path / "plain.onnx"))
    with pytest.raises(ConfigError, match="does not exist"):
        OnnxPolicy(tmp_path / "missing.onnx")
    model = onnx.load(str(shipped))
    for prop in model.metadata_props:
        if prop.key == "thermalsoar.observation_scales":
            scales = json.loads(prop.value)
            scales["wind"] = [5.0, 10.0]
            prop.value = json.dumps(scales)
    onnx.save(model, str(tmp_path / "rescaled.onnx"))
    with pytest.raises(ConfigError, match="'wind'"):
        OnnxPolicy(tmp_path / "rescaled.onnx")
    from thermalsoar.envs.config import EnvConfig

    with pytest.raises(ConfigError, match="expects observations of shape"):
        load_policy(str(shipped), EnvConfig(memory=3))


def test_stored_spec_wins_over_changed_defaults():
    """A field the run's options left to the defaults is pinned to its exported value."""
    meta = {
        "env_options": {"plant": "pointmass"},
        "plant": "pointmass",
        "glider": "nominal",
        "dynamics": "paper",
        "observed_velocity": "ground",
        "observation": ["climb", "bank"],
        "memory": 3,
        "actions": ["bank"],
        "bank_step_deg": 15.0,
        "alpha_step_deg": 10.0,
        "sideslip_step_deg": 5.0,
        "bank_limit_deg": 50.0,
        "alpha_limit_deg": 30.0,
        "sideslip_limit_deg": 10.0,
        "decision_s": 1.0,
    }
    options = env_options_from_metadata(meta)
    assert options == {"plant": "pointmass", "observation": ["climb", "bank"], "memory": 3, "actions": ["bank"]}


@pytest.mark.slow
def test_onnx_policy_flies_and_loads_without_importing_torch(shipped, observations, tmp_path):
    """A fresh interpreter loads the policy through every loader and flies ``thermalsoar
    fly --agent POLICY.onnx``; torch and SB3 never enter sys.modules. Its actions and its
    flight equal the zip's."""
    np.save(tmp_path / "obs.npy", observations)
    script = textwrap.dedent(f"""
        import json, sys
        import numpy as np
        from thermalsoar.hil.policy import load_agent as bridge_policy
        from thermalsoar.training.cli import main
        from thermalsoar.training.policies.policy import env_config_for, load_policy
        obs = np.load({str(tmp_path / "obs.npy")!r})
        policy = load_policy({str(shipped)!r}, env_config_for({str(shipped)!r}))
        np.save({str(tmp_path / "actions.npy")!r}, np.array([policy(o, {{}}) for o in obs]))
        flown, config, description = bridge_policy({str(shipped)!r})
        assert np.array_equal(flown(obs[0], {{}}), policy(obs[0], {{}}))
        rc = main(["fly", "--agent", {str(shipped)!r}, "--wind-mps", "3", "--episodes", "1", "--episode-s", "30",
                   "--out", {str(tmp_path / "onnx")!r}])
        print(json.dumps({{"rc": rc, "description": description, "dynamics": config.dynamics,
                          "torch": "torch" in sys.modules, "sb3": "stable_baselines3" in sys.modules}}))
    """)
    env = {**os.environ, "MPLBACKEND": "Agg"}
    run = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120, env=env)
    assert run.returncode == 0, run.stderr
    result = json.loads(run.stdout.strip().splitlines()[-1])
    assert result["torch"] is False and result["sb3"] is False, result
    assert result["rc"] == 0 and result["dynamics"] == "air"
    assert result["description"].startswith("ONNX PPO policy pointmass_air.onnx")
    want = torch_actions(load_model(AGENT), observations)
    assert np.abs(np.load(tmp_path / "actions.npy") - want).max() <= TOL
    zip_run = ["fly", "--agent", str(AGENT), "--wind-mps", "3", "--episodes", "1", "--episode-s", "30"]
    assert main([*zip_run, "--out", str(tmp_path / "zip")]) == 0
    onnx_flight = json.loads((tmp_path / "onnx" / "metrics_pointmass.json").read_text())["episodes"][0]
    zip_flight = json.loads((tmp_path / "zip" / "metrics_pointmass.json").read_text())["episodes"][0]
    assert onnx_flight["mean_climb_mps"] == pytest.approx(zip_flight["mean_climb_mps"], abs=1e-3)
    assert onnx_flight["mean_distance_m"] == pytest.approx(zip_flight["mean_distance_m"], abs=0.05)


def test_evaluate_flies_an_exported_policy_as_its_zip(shipped, tmp_path):
    """`thermalsoar evaluate POLICY.onnx` takes the env options from the file's metadata
    and scores exactly what the zip scores on the same seeded episodes."""
    rows = {}
    for name, model in (("zip", AGENT), ("onnx", shipped)):
        out = tmp_path / name
        assert (
            main(
                [
                    "evaluate",
                    str(model),
                    "--episodes",
                    "2",
                    "--winds",
                    "3",
                    "--workers",
                    "1",
                    "--no-figures",
                    "--out",
                    str(out),
                ]
            )
            == 0
        )
        rows[name] = json.loads((out / "evaluation.json").read_text())["table"][0]
    assert rows["onnx"]["climb_mean_mps"] == pytest.approx(rows["zip"]["climb_mean_mps"], abs=1e-4)
    assert rows["onnx"]["terminations"] == rows["zip"]["terminations"]


def test_env_config_reads_the_whole_run_config_plant_included(tmp_path, capsys):
    """issue 23 item 9: `export MODEL --env-config RUN/config.yaml` read only the env
    section and dropped the run's `plant: jsbsim`."""
    jsbsim = AGENT.parents[1] / "jsbsim_vulture"
    import shutil

    shutil.copy(jsbsim / "model.zip", tmp_path / "model.zip")  # no run config beside it
    out = tmp_path / "p.onnx"
    assert (
        main(["export", str(tmp_path / "model.zip"), "--onnx", str(out), "--env-config", str(jsbsim / "config.yaml")])
        == 0
    )
    capsys.readouterr()
    policy = OnnxPolicy(out)
    assert policy.env_config.plant == "jsbsim" and policy.metadata["plant"] == "jsbsim"
    assert policy.metadata["training_wind_range_mps"] == [0.0, 6.0]  # the run's curriculum, recorded


def test_a_model_with_nan_weights_is_refused_everywhere(tmp_path, capsys):
    """issue 23 item 12: fly, evaluate and export raised deep inside torch/the env."""
    import shutil

    import torch

    agent = tmp_path / "broken"
    agent.mkdir()
    shutil.copy(AGENT.parent / "config.yaml", agent / "config.yaml")
    model = load_model(AGENT)
    with torch.no_grad():
        next(model.policy.parameters()).fill_(float("nan"))
    model.save(agent / "model.zip")
    for argv in (
        [
            "fly",
            "--agent",
            str(agent / "model.zip"),
            "--episodes",
            "1",
            "--wind-mps",
            "3",
            "--out",
            str(tmp_path / "fly"),
        ],
        [
            "evaluate",
            str(agent / "model.zip"),
            "--episodes",
            "1",
            "--winds",
            "3",
            "--workers",
            "1",
            "--out",
            str(tmp_path / "ev"),
        ],
        ["export", str(agent / "model.zip"), "--onnx", str(tmp_path / "x.onnx")],
    ):
        assert main(argv) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and "non-finite (NaN or infinite) weights" in err[0], (argv[0], err)
    assert not (tmp_path / "x.onnx").exists()


def test_an_onnx_whose_output_breaks_its_metadata_is_refused(shipped, tmp_path):
    """issue 23 item 12: thermalsoar metadata on a graph of the wrong output size, or one
    giving NaN, failed mid-flight instead of when loaded."""
    import torch

    from thermalsoar.training.policies.export import actor_to_onnx

    metadata = OnnxPolicy(shipped).metadata
    (tmp_path / "wide.onnx").write_bytes(actor_to_onnx(torch.nn.Linear(54, 3), 54, metadata))
    with pytest.raises(ConfigError, match=r"gives actions of shape \(3,\), its metadata says \(2,\)"):
        OnnxPolicy(tmp_path / "wide.onnx")
    nan = torch.nn.Linear(54, 2)
    with torch.no_grad():
        nan.bias.fill_(float("nan"))
    (tmp_path / "nan.onnx").write_bytes(actor_to_onnx(nan, 54, metadata))
    with pytest.raises(ConfigError, match="non-finite"):
        OnnxPolicy(tmp_path / "nan.onnx")
