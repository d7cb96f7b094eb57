"""``thermalsoar experiment``: the registry's configs, the claims, the report, the runner."""

from __future__ import annotations

import json
import math
import os
from pathlib import Path

import pytest
import yaml

from thermalsoar.envs.config import EnvConfig
from thermalsoar.envs.errors import ConfigError
from thermalsoar.training import cli
from thermalsoar.training.experiments import catalogue, engine, registry, report, runner
from thermalsoar.training.experiments import claims as c
from thermalsoar.training.experiments.job import eval_env_options, run_job
from thermalsoar.training.experiments.registry import HEADROOM, REFERENCE_RATE, job_config

EXPERIMENTS = catalogue.experiments()
TRAINING = [e for e in EXPERIMENTS.values() if e.trains]


def _cfg(name: str, variant: str, budget_s: float = 60.0):
    exp = EXPERIMENTS[name]
    return job_config(exp, exp.variant(variant), 0, budget_s)


def _flat(data: dict, prefix: str = "") -> dict:
    out = {}
    for k, v in data.items():
        if isinstance(v, dict) and k in ("env", "algorithm"):
            out.update(_flat(v, f"{k}."))
        else:
            out[prefix + k] = v
    return out


# -- registry --------------------------------------------------------------------------------------
def test_the_paper_experiments_are_registered():
    paper = ["rewards", "state-u", "memory", "actions", "curriculum", "algorithms", "robustness", "clusters"]
    assert list(EXPERIMENTS) == [*paper, "tracks"]


@pytest.mark.parametrize("exp", TRAINING, ids=lambda e: e.name)
def test_every_variant_is_a_valid_config_and_each_override_takes_effect(exp):
    base_cfg = job_config(exp, registry.Variant("base", "base"), 0, 60.0)
    base_env = base_cfg.env_config()
    for v in exp.variants:
        cfg = job_config(exp, v, 2, 60.0)
        assert cfg.seed == 2 and cfg.name == f"{exp.name}-{v.name}-s2" and cfg.monitor is None
        env = cfg.env_config()  # the env options build
        got = _flat(cfg.to_dict())
        for key, value in _flat(dict(v.overrides)).items():
            if key == "curriculum":  # stage lengths are sized to the budget; the ranges are the override's
                assert [(s.u_min, s.u_max) for s in cfg.curriculum] == [(s["u_min"], s["u_max"]) for s in value]
                assert [(s.u_min, s.u_max) for s in base_cfg.curriculum] != [(s.u_min, s.u_max) for s in cfg.curriculum]
            elif key.startswith("env."):  # what the env is built with, defaults included
                name = key.removeprefix("env.")
                want = tuple(value) if isinstance(value, list) else value
                assert getattr(env, name) == want, (v.name, key)
                assert getattr(base_env, name) != want, f"{exp.name}/{v.name}: {key} override changes nothing"
            elif key != "algorithm.buffer_size":  # a learner's recipe, whole (the buffer is sized: below)
                assert got[key] == value, (v.name, key)


def test_state_u_variant_lacks_the_wind_and_nothing_else_changes():
    with_u, without = _cfg("state-u", "with_u"), _cfg("state-u", "without_u")
    assert "wind" in with_u.env_config().observation
    assert "wind" not in without.env_config().observation
    assert without.env_config().observation == ("airspeed", "climb", "bank", "alpha", "theta")
    assert without.env_config().memory == with_u.env_config().memory == 8
    a, b = with_u.to_dict(), without.to_dict()
    a["env"].pop("observation", None), b["env"].pop("observation")
    a.pop("name"), b.pop("name")
    assert a == b


def test_reward_variants_match_the_shipped_reward_configs_and_fly_without_curriculum():
    files = {"vz": "vz_only", "vz_stab": "vz_stab", "vz_center": "vz_center", "vz_stab_center": "all"}
    for variant, name in files.items():
        shipped = yaml.safe_load((registry.CONFIG_DIR / f"{name}.yaml").read_text())["env"]["reward_terms"]
        cfg = _cfg("rewards", variant)
        assert list(cfg.env_config().reward_terms) == shipped
        assert [(s.u_min, s.u_max) for s in cfg.curriculum] == [(2.5, 3.5)]
        assert cfg.env_config().dynamics == "paper"  # the paper's formulation (paper.yaml)


def test_memory_actions_curriculum_and_algorithm_variants():
    for k in range(1, 10):
        cfg = _cfg("memory", f"memory_{k}")
        assert cfg.env_config().memory == k and [(s.u_min, s.u_max) for s in cfg.curriculum] == [(1.0, 3.0)]
    assert _cfg("actions", "bank").env_config().actions == ("bank",)
    assert _cfg("actions", "bank_alpha").env_config().actions == ("bank", "alpha")
    assert _cfg("actions", "bank_alpha_sideslip").env_config().actions == ("bank", "alpha", "sideslip")
    stages = _cfg("curriculum", "curriculum").curriculum
    assert len(stages) >= 3 and [s.u_max for s in stages] == sorted(s.u_max for s in stages)
    assert [(s.u_min, s.u_max) for s in _cfg("curriculum", "no_curriculum").curriculum] == [(0.0, stages[-1].u_max)]
    nominal = registry.load_recipe("nominal")["algorithm"]
    ddpg = _cfg("algorithms", "ddpg").to_dict()["algorithm"]
    assert {k: v for k, v in ddpg.items() if k != "buffer_size"} == {
        k: v for k, v in nominal.items() if k != "buffer_size"
    }
    envs = {name: _cfg("algorithms", name).to_dict()["env"] for name in ("ddpg", "ppo", "sac", "td3")}
    assert all(e == envs["ddpg"] for e in envs.values())  # one problem, four learners
    assert {n: _cfg("algorithms", n).algorithm.name for n in envs} == {n: n for n in envs}


def test_budget_sizing_keeps_the_stage_proportions_and_lets_the_wall_clock_end_the_run():
    cfg = _cfg("curriculum", "curriculum", budget_s=120.0)
    expected = 120.0 * REFERENCE_RATE["ppo"]
    steps = [s.steps for s in cfg.curriculum]
    assert sum(steps) == pytest.approx(expected, rel=1e-3)
    shipped = [s["steps"] for s in registry.load_recipe("paper")["curriculum"]]
    assert [s / steps[0] for s in steps] == pytest.approx([s / shipped[0] for s in shipped])
    assert cfg.total_steps == math.ceil(expected * HEADROOM)
    ddpg = _cfg("algorithms", "ddpg", budget_s=120.0)
    assert ddpg.algorithm.buffer_size == ddpg.total_steps  # never wraps, so it behaves as the 1e6 buffer
    assert sum(s.steps for s in ddpg.curriculum) == pytest.approx(120.0 * REFERENCE_RATE["ddpg"], rel=1e-2)
    with pytest.raises(ConfigError, match="budget"):
        _cfg("rewards", "vz", budget_s=0.0)


def test_robustness_variants_build_valid_evaluation_envs():
    from thermalsoar.training.experiments.robustness import SENSOR_STD
    from thermalsoar.training.policies.policy import env_options_for

    exp = EXPERIMENTS["robustness"]
    assert Path(exp.model).is_file()
    agent = env_options_for(exp.model)
    for v in exp.variants:
        EnvConfig().replace(**eval_env_options(agent, dict(v.eval_env)))
    noise = exp.variant("noise_theta_0.65").eval_env["sensor_noise_std"]
    assert noise == {"theta": pytest.approx(0.65 * SENSOR_STD["theta"])}
    assert exp.variant("gusts_3").eval_env["gust_std_mps"] == 3.0
    assert len([v for v in exp.variants if v.params.get("group") == "thermal"]) == 15


def test_bad_names_are_config_errors():
    with pytest.raises(ConfigError, match="unknown experiment"):
        catalogue.get("nope")
    with pytest.raises(ConfigError, match="no variant"):
        EXPERIMENTS["rewards"].variant("nope")
    with pytest.raises(ConfigError, match="duplicate"):
        registry.Experiment("x", "", "", "", (registry.Variant("a", "a"),) * 2, (3.0,), (), (), dict)


# -- claims ----------------------------------------------------------------------------------------
def _job(variant: str, seed: int, etas: dict[float, list[float]], length_s: float = 200.0) -> dict:
    episodes = [
        {
            "wind_mps": u,
            "index": i,
            "eta": e,
            "mean_climb_mps": e - 0.7,
            "time_in_thermal_frac": 0.9,
            "duration_s": length_s,
            "termination": "time_limit",
        }
        for u, es in etas.items()
        for i, e in enumerate(es)
    ]
    return {
        "experiment": "x",
        "variant": variant,
        "seed": seed,
        "episode_s": 200.0,
        "model": "m.zip",
        "training": {"simulated_s": 1000, "wall_s": 10.0},
        "budget_s": 10.0,
        "curve": [],
        "evaluation": {"bounds": {"v_base_mps": -0.75, "v_opt_mps": 0.73}, "episodes": episodes},
    }


def test_claims_compare_seed_means_and_pair_single_seeds():
    m = c.Measured(
        {
            "a": [_job("a", s, {3.0: [0.8 + 0.01 * s, 0.82]}) for s in range(3)],
            "b": [_job("b", s, {3.0: [0.2 + 0.02 * s, 0.25]}) for s in range(3)],
        }
    )
    assert c.greater(m, "a", "b").held is True
    assert c.greater(m, "b", "a").held is False
    assert c.not_greater(m, "b", "a").held is True
    e = m.value("a", "eta")
    assert e.seeds == 3 and e.episodes == 6 and e.mean == pytest.approx(0.815)
    assert e.se == pytest.approx(0.005 / math.sqrt(3))  # the spread of the seed means 0.81, 0.815, 0.82
    # one seed each: paired by episode; a constant offset over noisy starts is significant
    noisy = [0.1, 0.9, 0.4, 0.7, 0.2]
    m1 = c.Measured({"a": [_job("a", 0, {3.0: [x + 0.05 for x in noisy]})], "b": [_job("b", 0, {3.0: noisy})]})
    assert m1.difference("a", "b", "eta").mean == pytest.approx(0.05)
    assert c.greater(m1, "a", "b").held is True
    assert c.each(m1, ["a"], "length", ">=", 0.9).held is True
    assert c.each(m1, ["a"], "length", "<", 0.9).held is False
    assert c.greater(m1, "a", "missing").held is None
    assert c.both(c.each(m1, ["a"], "eta", ">", 0), c.MISSING).held is None


def test_memory_claims_test_the_memories_that_were_run():
    """A subset of the memory sweep (--variants) still tests both claims, on the memories run."""
    exp = EXPERIMENTS["memory"]
    etas = {1: 0.1, 3: 0.2, 5: 0.6, 9: 0.7}
    m = c.Measured(
        {f"memory_{k}": [_job(f"memory_{k}", s, {2.0: [e + 0.01 * s, e]}) for s in range(3)] for k, e in etas.items()}
    )
    stay, soar = (claim.check(m) for claim in exp.claims)
    assert soar.held is True and "memory_5" in soar.measured and "memory_2" not in soar.measured
    assert stay.held is not None and "memory_1" not in stay.measured
    only_long = c.Measured({"memory_9": m.jobs["memory_9"]})
    assert exp.claims[1].check(only_long).held is None  # nothing on the short side: not measured


# -- report ----------------------------------------------------------------------------------------
def test_report_of_robustness_results_writes_tables_figures_and_claims(tmp_path):
    exp = EXPERIMENTS["robustness"]
    jobs = [_job(v.name, 0, {3.0: [0.9 - 0.1 * i for i in range(3)]}) for v in exp.variants]
    results = report.write(
        exp,
        jobs,
        tmp_path,
        {
            "budget_s": 0,
            "seeds": 1,
            "episodes": 3,
            "backend": "local",
            "workers": 1,
            "command_wall_s": 1.0,
            "failed": [],
        },
    )
    for name in (
        "results.json",
        "results.csv",
        "curves.csv",
        "README.md",
        "thermal_grid.png",
        "sensor_noise.png",
        "wind_noise.png",
    ):
        assert (tmp_path / name).is_file(), name
    assert len(results["claims"]) == len(exp.claims) and all(v["held"] is not None for v in results["claims"])
    text = (tmp_path / "README.md").read_text()
    assert "| paper | tested here | measured | held |" in text
    assert all(claim.paper in text for claim in exp.claims)
    assert json.loads((tmp_path / "results.json").read_text())["variants"][0]["table"][0]["episodes"] == 3


# -- runner ----------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def tiny_experiment(tmp_path_factory):
    """rewards, two variants, 3 s of training each, one seed, two episodes, as Ray Tune trials."""
    out = tmp_path_factory.mktemp("exp") / "rewards"
    argv = [
        "experiment",
        "rewards",
        "--budget-s",
        "3",
        "--seeds",
        "1",
        "--episodes",
        "2",
        "--workers",
        "2",
        "--variants",
        "vz,vz_stab_center",
        "--curve-points",
        "2",
        "--curve-episodes",
        "1",
        "--out",
        str(out),
    ]
    assert cli.main(argv) == 0
    return out, argv


@pytest.mark.slow
def test_tiny_experiment_writes_results_figure_and_claims(tiny_experiment):
    out, _ = tiny_experiment
    for name in ("results.json", "results.csv", "curves.csv", "learning_curves.png", "README.md", ".gitignore"):
        assert (out / name).is_file(), name
    results = json.loads((out / "results.json").read_text())
    assert [v["name"] for v in results["variants"]] == ["vz", "vz_stab_center"]
    assert all(v["table"][0]["episodes"] == 2 and v["training"][0]["simulated_s"] > 0 for v in results["variants"])
    held = {cl["paper"]: cl["held"] for cl in results["claims"]}
    assert held["v_z + P_center does not overcome the stabilisation bottleneck"] is None  # not run
    assert held["v_z alone does not stabilise: the agent crashes early"] in (True, False)
    text = (out / "README.md").read_text()
    assert "| paper | tested here | measured | held |" in text and "not measured" in text
    run = out / "runs" / "vz" / "seed_0"
    for name in ("config.yaml", "model.zip", "curve.csv", "result.json", "checkpoints/state.json"):
        assert (run / name).is_file(), name
    assert len((out / "curves.csv").read_text().splitlines()) > 2
    assert results["backend"] == "ray"
    # each job was a Tune trial that reported its learning-curve points as they came
    progress = sorted((out / "runs" / "tune").glob("rewards-*/*/result.json"))
    assert sorted(p.parent.name for p in progress) == ["vz-s0", "vz_stab_center-s0"]
    for path in progress:
        rows = [json.loads(line) for line in path.read_text().splitlines()]
        assert len([r for r in rows if "eta_mean" in r]) >= 2 and rows[-1]["finished"] == 1


@pytest.mark.slow
def test_each_trained_job_leaves_its_final_policy_as_onnx_flying_as_the_model(tiny_experiment):
    import numpy as np

    from thermalsoar.training.evaluation.evaluate import make_env
    from thermalsoar.training.policies.onnx_policy import OnnxPolicy
    from thermalsoar.training.policies.policy import load_model

    out, _ = tiny_experiment
    results = json.loads((out / "results.json").read_text())
    assert sorted(p.name for p in (out / "policies").iterdir()) == ["vz-s0.onnx", "vz_stab_center-s0.onnx"]
    assert [(p["variant"], p["path"]) for p in results["policies"]] == [
        ("vz", "policies/vz-s0.onnx"),
        ("vz_stab_center", "policies/vz_stab_center-s0.onnx"),
    ]
    text = (out / "README.md").read_text()
    assert "## Final policies" in text and "(policies/vz-s0.onnx)" in text and "thermalsoar evaluate " in text
    for variant in ("vz", "vz_stab_center"):
        run = out / "runs" / variant / "seed_0"
        onnx = out / "policies" / f"{variant}-s0.onnx"
        assert onnx.stat().st_size < 0.5 * (run / "model.zip").stat().st_size  # the actor alone
        policy = OnnxPolicy(onnx)
        model = load_model(run / "model.zip", "ppo")
        assert (
            policy.env_options["reward_terms"]
            == yaml.safe_load((run / "config.yaml").read_text())["env"]["reward_terms"]
        )
        env = make_env(policy.env_options)
        obs, _ = env.reset(seed=7)
        seen = [obs]
        for _ in range(5):  # observations of a real flight, the zip flying
            action, _ = model.predict(obs, deterministic=True)
            obs, *_ = env.step(action)
            seen.append(obs)
        want, _ = model.predict(np.array(seen), deterministic=True)
        np.testing.assert_allclose(policy.predict_batch(np.array(seen)), want, atol=1e-5)


@pytest.mark.slow
def test_fly_on_flies_each_trained_policy_on_the_other_plant_without_training(tiny_experiment, tmp_path, capsys):
    out, _ = tiny_experiment
    exp = EXPERIMENTS["rewards"]
    flown = tmp_path / "rewards-on-jsbsim"
    p = runner.plan(
        exp,
        flown,
        seeds=1,
        budget_s=None,
        episodes=1,
        variants=["vz", "vz_stab_center"],
        fly_on="jsbsim",
        policies_from=out,
    )
    assert p.train_estimate_s() == 0.0
    for job in p.pending:
        assert job["config"] is None and job["env_options"]["plant"] == "jsbsim"
        assert job["model"] == str((out / "policies" / f"{job['variant']}-s0.onnx").resolve())
    results = runner.run(p, address="local", workers=1, log=lambda _: None)
    assert results["fly_on"] == "jsbsim" and results["policies_from"].endswith("rewards")
    job = json.loads((flown / "runs" / "vz" / "seed_0" / "result.json").read_text())
    assert job["training"] is None and job["env_options"]["plant"] == "jsbsim"
    assert job["env_options"]["reward_terms"] == ["climb"]  # the policy's own task, flown on JSBSim
    assert not (flown / "policies").exists()  # nothing trained, nothing placed
    text = (flown / "README.md").read_text()
    assert "--fly-on jsbsim --policies-from" in text and "nothing was trained here" in text
    assert "flown on the jsbsim plant without retraining" in text
    with pytest.raises(ConfigError, match=r"vz-s1\.onnx does not exist"):
        runner.plan(
            exp, tmp_path / "x", seeds=2, budget_s=None, episodes=1, variants=["vz"], fly_on="jsbsim", policies_from=out
        )
    with pytest.raises(ConfigError, match="trained on pointmass already"):
        runner.plan(exp, tmp_path / "x", seeds=1, budget_s=None, variants=["vz"], fly_on="pointmass", policies_from=out)
    with pytest.raises(ConfigError, match="has no policies/ folder"):
        runner.plan(
            exp, tmp_path / "x", seeds=1, budget_s=None, variants=["vz"], fly_on="jsbsim", policies_from=tmp_path
        )
    with pytest.raises(ConfigError, match="flies one agent: give it with --model"):
        runner.plan(EXPERIMENTS["robustness"], tmp_path / "x", fly_on="jsbsim", policies_from=out)
    # an experiment that flies one agent flies it on the other plant, in its own world there
    onnx = out / "policies" / "vz-s0.onnx"
    robust = runner.plan(
        EXPERIMENTS["robustness"], tmp_path / "r", episodes=1, model=str(onnx), fly_on="jsbsim", scenario="windy-plume"
    )
    assert robust.pending and all(
        j["env_options"]["plant"] == "jsbsim"
        and j["model"] == str(onnx.resolve())
        and j["env_options"]["thermal_drift"] == "mountain"
        for j in robust.pending
    )
    assert cli.main(["experiment", "rewards", "--policies-from", str(out)]) == 2
    assert "give --fly-on too" in capsys.readouterr().err


@pytest.mark.slow
def test_the_report_exports_the_policy_of_a_job_finished_without_one(tiny_experiment, tmp_path):
    import shutil

    from thermalsoar.training.experiments import policies

    out, _ = tiny_experiment
    copy = tmp_path / "rewards"
    shutil.copytree(out, copy, ignore=shutil.ignore_patterns("tb"))
    shutil.rmtree(copy / "policies")
    (copy / "runs" / "vz" / "seed_0" / "policy.onnx").unlink()  # as in runs made before policies were exported
    jobs = [json.loads((copy / "runs" / v / "seed_0" / "result.json").read_text()) for v in ("vz", "vz_stab_center")]
    placed = policies.place(jobs, copy)
    assert [p["path"] for p in placed] == ["policies/vz-s0.onnx", "policies/vz_stab_center-s0.onnx"]
    assert (copy / "runs" / "vz" / "seed_0" / "policy.onnx").is_file() and (copy / "policies" / "vz-s0.onnx").is_file()
    (copy / "runs" / "vz" / "seed_0" / "policy.onnx").unlink()
    (copy / "runs" / "vz" / "seed_0" / "model.zip").unlink()  # nothing to export from: listed, not placed anew
    assert policies.place(jobs, copy)[0] == {"variant": "vz", "seed": 0, "path": None, "sha256": None}


def test_policy_bytes_from_a_remote_worker_land_in_the_run_folder(tmp_path):
    from thermalsoar.training.experiments import policies

    run = tmp_path / "runs" / "a" / "seed_0"
    result = {"variant": "a", policies.PAYLOAD_KEY: b"onnx bytes"}
    policies.receive(result, run)
    assert policies.PAYLOAD_KEY not in result and (run / "policy.onnx").read_bytes() == b"onnx bytes"
    policies.receive({policies.PAYLOAD_KEY: b"other"}, run)  # the worker's own file is kept
    assert (run / "policy.onnx").read_bytes() == b"onnx bytes"
    assert policies.attach({"x": 1}, run) == {"x": 1, policies.PAYLOAD_KEY: b"onnx bytes"}
    assert policies.attach({"x": 1}, tmp_path) == {"x": 1}


@pytest.mark.slow
def test_rerun_skips_finished_jobs(tiny_experiment, capsys):
    out, argv = tiny_experiment
    model = out / "runs" / "vz" / "seed_0" / "model.zip"
    stamp = model.stat().st_mtime_ns
    before = json.loads((out / "results.json").read_text())
    p = runner.plan(EXPERIMENTS["rewards"], out, seeds=1, budget_s=3, episodes=2, variants=["vz", "vz_stab_center"])
    assert not p.pending and len(p.finished) == 2
    assert cli.main(argv) == 0
    assert "0 job(s) to run, 2 already finished" in capsys.readouterr().out
    assert model.stat().st_mtime_ns == stamp
    after = json.loads((out / "results.json").read_text())
    # the redrawn report keeps how the jobs were run, not the rerun's 0 s on no backend
    assert after["backend"] == before["backend"] and after["command_wall_s"] == before["command_wall_s"] > 0


@pytest.mark.slow
def test_a_killed_job_resumes_from_its_checkpoint(tiny_experiment, tmp_path):
    import shutil

    out, _ = tiny_experiment
    run = tmp_path / "seed_0"
    shutil.copytree(out / "runs" / "vz" / "seed_0", run)
    state = json.loads((run / "checkpoints" / "state.json").read_text())
    for name in ("result.json", "summary.json", "model.zip"):  # killed before the end
        (run / name).unlink()
    job = runner.plan(
        EXPERIMENTS["rewards"], tmp_path / "fresh", seeds=1, budget_s=state["wall_s"], episodes=1, variants=["vz"]
    ).pending[0]
    job["run_dir"] = str(run)
    result = run_job(job)  # no budget left: resumes, stops at once, evaluates
    assert result["training"]["num_timesteps"] >= state["num_timesteps"]
    assert (run / "result.json").is_file() and (run / "model.zip").is_file()
    assert all(r["step"] <= result["training"]["num_timesteps"] for r in result["curve"])


@pytest.mark.parametrize("address", ["local", pytest.param(None, marks=pytest.mark.slow, id="ray")])
def test_fan_out_reports_results_and_failures(address):
    got, failed = {}, []
    backend = engine.fan_out(
        math.factorial,
        [3, -1, 4],
        address=address,
        workers=2,
        on_result=lambda i, r: got.update({i: r}),
        on_error=lambda i, tb: failed.append((i, tb)),
    )
    assert backend == ("local" if address == "local" else "ray")
    assert got == {3: 6, 4: 24}
    assert [i for i, _ in failed] == [-1] and "ValueError" in failed[0][1]


@pytest.mark.slow
def test_tune_trials_run_in_the_commands_folder():
    # jobs show paths relative to where the command runs, so Tune must not move a trial
    # into its own log folder
    got = {}
    assert engine.fan_out(os.path.abspath, ["."], workers=1, on_result=lambda i, r: got.update({i: r})) == "ray"
    assert got == {".": os.getcwd()}


def test_trial_results_travel_through_their_checkpoint(tmp_path):
    # a Tune trial's result comes back to the driver as a checkpoint folder: JSON, with
    # bytes (an exported policy) as files, so a trial on another node returns its policy
    result = {"variant": "vz", "eta": 0.25, "policy_bytes": b"\x00onnx\xff"}
    engine.write_checkpoint(result, tmp_path)
    assert engine.read_checkpoint(tmp_path) == result
    (tmp_path / "other").mkdir()
    engine.write_checkpoint(24, tmp_path / "other")
    assert engine.read_checkpoint(tmp_path / "other") == 24


def test_cli_lists_plans_and_refuses_bad_input(tmp_path, capsys):
    assert cli.main(["experiment", "--list"]) == 0
    listed = capsys.readouterr().out
    assert all(name in listed for name in EXPERIMENTS)
    assert cli.main(["experiment", "memory", "--dry-run", "--seeds", "2", "--out", str(tmp_path)]) == 0
    assert "18 job(s) to run" in capsys.readouterr().out
    assert cli.main(["experiment", "rewards", "--variants", "nope", "--out", str(tmp_path)]) == 2
    assert "no variant" in capsys.readouterr().err
    assert not os.listdir(tmp_path)  # nothing written by a dry run or a refused command


def test_one_rule_picks_the_plant_and_the_agent_to_evaluate(tmp_path):
    from thermalsoar.training.experiments import catalogue
    from thermalsoar.training.experiments.runner import plan

    robustness, memory = catalogue.get("robustness"), catalogue.get("memory")
    assert registry.agent_for(robustness, "jsbsim", None) == registry.jsbsim_model(robustness)
    assert registry.agent_for(robustness, "jsbsim", "mine.zip") == "mine.zip"  # given: kept
    assert registry.agent_for(robustness, "pointmass", None) is None  # its own default model
    assert registry.agent_for(memory, "jsbsim", None) is None  # it trains on JSBSim instead
    with pytest.raises(ConfigError, match="--plant"):
        registry.agent_for(robustness, "xplane", None)
    with pytest.raises(ConfigError, match="--plant"):
        plan(memory, tmp_path, plant="xplane")
    with pytest.raises(ConfigError, match="--plant"):
        registry.variant_dict(memory, memory.variants[0], "xplane")


@pytest.mark.slow
def test_a_simulated_seconds_budget_flies_the_same_whatever_the_learners_speed(tmp_path, monkeypatch):
    """--sim-s fixes the env steps of a job (to the next whole PPO rollout of 128 x 128
    decisions), not its wall clock: a learner slowed down flies exactly as far, and the
    learning curve's points are at the same ages."""
    import time

    from stable_baselines3 import PPO

    exp = EXPERIMENTS["rewards"]

    def job(folder: str) -> dict:
        p = runner.plan(
            exp,
            tmp_path / folder,
            seeds=1,
            budget_s=None,
            sim_s=20_000,
            episodes=1,
            variants=["vz"],
            curve_points=2,
            curve_episodes=1,
        )
        assert p.sim_s == 20_000 and p.budget_s is None
        return p.pending[0]

    fast = run_job(job("fast"))
    original = PPO.train
    slowed = []

    def slow_train(self):
        slowed.append(self.num_timesteps)
        time.sleep(1.0)
        return original(self)

    monkeypatch.setattr(PPO, "train", slow_train)
    slow = run_job(job("slow"))
    assert fast["training"]["num_timesteps"] == slow["training"]["num_timesteps"] == 2 * 128 * 128
    assert len(slowed) == 2  # every update of the slow job waited a second
    assert fast["sim_s"] == 20_000 and fast["budget_s"] is None
    assert [r["step"] for r in fast["curve"]] == [r["step"] for r in slow["curve"]]
    # a folder trained for one budget is not reported as another's
    with pytest.raises(ConfigError, match="give another --out"):
        runner.plan(exp, tmp_path / "fast", seeds=1, budget_s=None, sim_s=40_000, episodes=1, variants=["vz"])


def test_sim_s_sizes_the_run_in_env_steps_with_no_headroom():
    exp = EXPERIMENTS["curriculum"]
    cfg = job_config(exp, exp.variant("curriculum"), 0, None, sim_s=1_000_000)
    assert cfg.budget == 1_000_000
    assert sum(s.steps for s in cfg.curriculum) == pytest.approx(1_000_000, rel=1e-5)
    with pytest.raises(ConfigError, match="--sim-s"):
        job_config(exp, exp.variant("curriculum"), 0, None, sim_s=-5)
    with pytest.raises(ConfigError, match="training budget"):
        runner.plan(exp, Path("unused"), seeds=1, budget_s=None, sim_s=None)


def test_welchs_test_gives_the_known_interval_on_a_synthetic_result():
    """Seed means 1.0, 1.2, 0.8 against 0.0, 0.2, -0.2: difference 1.0, standard error
    sqrt(0.04/3 + 0.04/3) = 0.1633, t = 6.124 with 4 degrees of freedom (equal variances
    and sizes), one-sided p = 0.0018 (Student's t table: t_0.995,4 = 4.604, t_0.999,4 = 7.173)."""
    r = c.welch([1.0, 1.2, 0.8], [0.0, 0.2, -0.2])
    assert r.difference == pytest.approx(1.0)
    assert r.se == pytest.approx(math.sqrt(0.08 / 3))
    assert r.t == pytest.approx(6.1237, abs=1e-3) and r.df == pytest.approx(4.0)
    assert 0.001 < r.p < 0.005
    # the same difference with a wide spread is not significant
    assert c.welch([2.0, 0.0, 1.0], [1.0, -1.0, 0.0]).p > 0.05
    d = c.paired([0.1, 0.3, 0.2, 0.2])
    assert d.difference == pytest.approx(0.2) and d.df == 3.0 and d.p < 0.01


def test_a_greater_claim_reports_welchs_p_value_across_seeds():
    def job(seed, etas):
        return {
            "seed": seed,
            "episode_s": 200.0,
            "evaluation": {
                "episodes": [
                    {
                        "wind_mps": 3.0,
                        "index": i,
                        "eta": e,
                        "mean_climb_mps": 0.0,
                        "time_in_thermal_frac": 1.0,
                        "duration_s": 200.0,
                    }
                    for i, e in enumerate(etas)
                ]
            },
        }

    m = c.Measured(
        {
            "a": [job(0, [1.0, 1.0]), job(1, [1.2, 1.2]), job(2, [0.8, 0.8])],
            "b": [job(0, [0.0, 0.0]), job(1, [0.2, 0.2]), job(2, [-0.2, -0.2])],
        }
    )
    v = c.greater(m, "a", "b")
    assert v.held and "df 4.0" in v.measured and "p = 0.00" in v.measured
    assert not c.greater(m, "b", "a").held


@pytest.mark.slow
def test_a_pool_worker_ends_when_its_command_is_killed(tmp_path):
    """A killed `thermalsoar experiment` must not leave its job training on in the folder
    (beside the next command's worker, both writing one run): workers watch their parent."""
    import signal
    import subprocess
    import sys
    import time

    script = tmp_path / "parent.py"
    script.write_text(
        "import os, sys, time, multiprocessing as mp\n"
        "from thermalsoar.training.experiments.engine import exit_with_parent\n"
        "def child(parent, path):\n"
        "    exit_with_parent(parent, 0.2)\n"
        "    open(path, 'w').write(str(os.getpid()))\n"
        "    time.sleep(120)\n"
        "if __name__ == '__main__':\n"
        "    p = mp.get_context('spawn').Process(target=child, args=(os.getpid(), sys.argv[1]))\n"
        "    p.start()\n"
        "    time.sleep(120)\n"
    )
    pid_file = tmp_path / "child.pid"
    parent = subprocess.Popen([sys.executable, str(script), str(pid_file)])
    deadline = time.monotonic() + 60
    while not (pid_file.is_file() and pid_file.read_text()) and time.monotonic() < deadline:
        time.sleep(0.1)
    child = int(pid_file.read_text())
    parent.send_signal(signal.SIGKILL)
    parent.wait()

    def alive(pid: int) -> bool:
        try:
            state = Path(f"/proc/{pid}/status").read_text()
        except FileNotFoundError:
            return False
        return "State:\tZ" not in state

    deadline = time.monotonic() + 20
    while alive(child) and time.monotonic() < deadline:
        time.sleep(0.2)
    assert not alive(child)


def test_a_scenario_reaches_every_training_and_evaluation_job(tmp_path):
    exp = EXPERIMENTS["state-u"]
    p = runner.plan(exp, tmp_path, seeds=1, budget_s=None, sim_s=1000, episodes=1, scenario="windy-plume")
    env = p.pending[0]["config"]["env"]
    assert env["thermal_drift"] == "mountain" and env["wind_profile"] == "power" and env["dynamics"] == "air"
    assert env["glider"] == "vulture"  # the JSBSim aircraft's twin, so its policies fly on JSBSim as themselves
    assert (
        "wind"
        not in job_config(exp, exp.variant("without_u"), 0, None, sim_s=1000, scenario="windy-plume")
        .env_config()
        .observation
    )
    robustness = runner.plan(EXPERIMENTS["robustness"], tmp_path / "r", episodes=1, scenario="windy-plume")
    assert all(j["eval_env"]["thermal_drift"] == "mountain" for j in robustness.pending)
    with pytest.raises(ConfigError, match="unknown scenario"):
        runner.plan(exp, tmp_path, seeds=1, budget_s=None, sim_s=1000, scenario="nope")


def test_a_truncated_job_result_is_a_one_line_error(tmp_path):
    exp = EXPERIMENTS["rewards"]
    run = tmp_path / "runs" / "vz" / "seed_0"
    run.mkdir(parents=True)
    (run / "result.json").write_text('{"experiment": "rewards", "evalu')
    with pytest.raises(ConfigError, match="not a complete job result"):
        runner.plan(exp, tmp_path, seeds=1, budget_s=None, sim_s=1000, episodes=1, variants=["vz"])


def test_convergence_tells_a_flat_learning_curve_from_a_rising_one():
    """The last fifth of each seed's curve, a line fitted to it: flat noise is converged,
    a curve still climbing by 0.3 in eta over that span is not."""
    import numpy as np

    from thermalsoar.training.experiments.convergence import last_fifth_change as convergence

    rng = np.random.default_rng(0)
    steps = np.linspace(0, 1e6, 21)

    def runs(rise):
        return [
            {"curve": [{"step": s, "eta_mean": 0.8 + rise * s / 1e6 + rng.normal(0, 0.01)} for s in steps]}
            for _ in range(5)
        ]

    flat = convergence(runs(0.0))
    assert flat["flat"] and abs(flat["eta_change"]) < 0.03 and flat["seeds"] == 5 and flat["from_step"] == 8e5
    rising = convergence(runs(1.5))  # +0.3 over the last fifth
    assert not rising["flat"] and rising["eta_change"] == pytest.approx(0.3, abs=0.03)
    assert convergence([{"curve": []}]) is None


def test_convergence_by_wind_finds_the_wind_still_being_learned():
    """The snapshots' rows at two winds: flat at u = 3, still rising by 0.4 over the last
    fifth at u = 6; the per-wind table says so, with the last snapshot's eta."""
    import numpy as np

    from thermalsoar.training.experiments.convergence import by_wind

    rng = np.random.default_rng(1)
    rows = [
        {"variant": "a", "seed": seed, "step": int(s), "wind_mps": u, "eta_mean": eta}
        for seed in range(3)
        for s in np.linspace(0, 1e6, 11)
        for u, eta in ((3.0, 0.85 + rng.normal(0, 0.01)), (6.0, -0.5 + 2.0 * s / 1e6 + rng.normal(0, 0.01)))
    ]
    table = {c["wind_mps"]: c for c in by_wind(rows)}
    assert table[3.0]["flat"] and table[3.0]["final_eta"] == pytest.approx(0.85, abs=0.03)
    assert not table[6.0]["flat"] and table[6.0]["eta_change"] == pytest.approx(0.4, abs=0.05)
    assert table[6.0]["final_eta"] == pytest.approx(1.5, abs=0.03) and table[6.0]["seeds"] == 3


@pytest.mark.slow
def test_snapshots_then_convergence_fly_every_saved_policy_at_every_wind(tmp_path, capsys):
    """--snapshots keeps the policy at each curve point; --convergence flies each at every
    wind of the experiment and puts the per-wind table and figure in the report. Without
    snapshots, --convergence says which flag makes them."""
    from thermalsoar.training.experiments import convergence

    exp = EXPERIMENTS["state-u"]
    base = ["experiment", "state-u", "--sim-s", "1000", "--seeds", "1", "--episodes", "1", "--variants", "with_u"]
    base += ["--curve-points", "2", "--curve-episodes", "2", "--address", "local", "--workers", "1"]
    assert cli.main([*base, "--out", str(tmp_path / "plain"), "--convergence"]) == 2
    assert "add --snapshots" in capsys.readouterr().err
    out = tmp_path / "snap"
    assert cli.main([*base, "--out", str(out), "--snapshots", "--convergence"]) == 0  # train, then fly them
    saved = convergence.snapshots(out / "runs" / "with_u" / "seed_0")
    assert len(saved) >= 2 and saved[0][0] == 0
    rows = convergence.read(out)
    assert len(rows) == len(saved) * len(exp.winds)
    assert {r["wind_mps"] for r in rows} == set(exp.winds) and all(r["episodes"] == 2 for r in rows)
    text = (out / "README.md").read_text()
    assert "### Converged at every wind?" in text and "![convergence](convergence.png)" in text
    assert (out / "convergence.png").is_file()
    results = json.loads((out / "results.json").read_text())
    assert len(results["convergence_by_wind"]) == len(exp.winds)
    # the redrawn report keeps how long the command's jobs took, not the redraw's few seconds
    assert results["command_wall_s"] >= results["variants"][0]["training"][0]["wall_s"]
    assert cli.main([*base, "--out", str(out), "--convergence"]) == 0  # again, on the finished runs
    assert convergence.read(out) == rows
