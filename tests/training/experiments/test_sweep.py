"""``thermalsoar sweep``: search spaces, sampling, and a sweep end to end on the local pool."""

from __future__ import annotations

import json
import math
import os
from pathlib import Path

import pytest
import yaml

from thermalsoar.envs.errors import ConfigError
from thermalsoar.training import cli
from thermalsoar.training.config import load_config
from thermalsoar.training.experiments import registry, sweep
from thermalsoar.training.experiments import space as sp

PAPER = registry.CONFIG_DIR / "paper.yaml"


def _space(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "space.yaml"
    path.write_text(text)
    return path


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("- algorithm.learning_rate\n", "must map config keys to search forms"),
        ("algorithm.lr: {choice: [1e-3]}\n", "unknown key 'algorithm.lr'"),
        ("learning_rate: {choice: [1e-3]}\n", "unknown key 'learning_rate'"),
        ("algorithm.learning_rate: [1.0e-4, 1.0e-3]\n", "'algorithm.learning_rate': [0.0001, 0.001] is not a search"),
        ("algorithm.learning_rate: {between: [1, 2]}\n", "is not a search form; allowed: {choice"),
        ("algorithm.learning_rate: {loguniform: [0, 1.0e-3]}\n", "loguniform needs 0 < low < high"),
        ("algorithm.gamma: {uniform: [0.99, 0.9]}\n", "'algorithm.gamma': uniform needs low < high"),
        ("algorithm.gamma: {uniform: [0.9]}\n", "uniform needs [low, high]"),
        ("env.memory: {randint: [1.5, 4]}\n", "'env.memory': randint needs integers"),
        ("network.width: {uniform: [16, 64]}\n", "'network.width': layer counts and sizes are integers"),
        ("network.layers: {choice: [2, two]}\n", "'network.layers': choices must be integers >= 1"),
        ("algorithm.learning_rate: {choice: [1.0e-3, 2.0]}\n", "value 2.0: algorithm.learning_rate must be in"),
        ("env.memory: {randint: [0, 80]}\n", "'env.memory', value 80: memory must be"),
        ("algorithm.name: {choice: [ppo, dqn]}\n", "value 'dqn': algorithm.name must be one of"),
        ("network.width: {choice: [64]}\nalgorithm.actor: {choice: [[64]]}\n", "drop algorithm.actor/critic"),
    ],
)
def test_bad_spaces_are_one_line_config_errors_naming_the_key(tmp_path, capsys, text, message):
    out = tmp_path / "out"
    argv = ["sweep", str(PAPER), "--space", str(_space(tmp_path, text)), "--out", str(out), "--dry-run"]
    assert cli.main(argv) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and message in err, err
    assert not out.exists()


def test_sampling_is_reproducible_in_range_and_a_prefix_of_a_larger_sweep():
    space = sp.parse(
        {
            "algorithm.learning_rate": {"loguniform": [1e-5, 1e-3]},
            "algorithm.gamma": {"uniform": [0.9, 0.999]},
            "env.memory": {"randint": [2, 4]},
            "algorithm.actor": {"choice": [[64, 64], [200, 200]]},
        }
    )
    a = sp.trials(space, 40, seed=3)
    assert a == sp.trials(space, 40, seed=3)
    assert a != sp.trials(space, 40, seed=4)
    assert sp.trials(space, 5, seed=3) == a[:5]
    assert all(1e-5 <= t["algorithm.learning_rate"] <= 1e-3 and 0.9 <= t["algorithm.gamma"] <= 0.999 for t in a)
    assert {t["env.memory"] for t in a} == {2, 3, 4} and {tuple(t["algorithm.actor"]) for t in a} == {
        (64, 64),
        (200, 200),
    }
    logs = [math.log10(t["algorithm.learning_rate"]) for t in a]
    assert min(logs) < -4 < max(logs)  # log-uniform: both decades are visited
    assert len(sp.trials(space, None, seed=0)) == sp.DEFAULT_TRIALS


def test_a_space_of_choices_is_a_grid_and_n_picks_a_seeded_subset_of_it():
    space = sp.parse({"algorithm.name": {"choice": ["ppo", "sac"]}, "network.width": {"choice": [32, 64, 128]}})
    grid = sp.trials(space, None, seed=0)
    assert len(grid) == 6 and len({json.dumps(t, sort_keys=True) for t in grid}) == 6
    four = sp.trials(space, 4, seed=1)
    assert four == sp.trials(space, 4, seed=1) and four[:2] == sp.trials(space, 2, seed=1)
    assert len({json.dumps(t, sort_keys=True) for t in four}) == 4 and all(t in grid for t in four)
    assert sp.trials(space, 50, seed=0) == grid


def test_a_learner_swap_takes_its_recipe_and_network_keys_set_both_networks():
    base = load_config(PAPER).to_dict()
    ddpg = sp.apply(base, {"algorithm.name": "ddpg", "algorithm.learning_rate": 5e-4, "network.layers": 3})
    nominal = registry.load_recipe("nominal")
    assert (
        ddpg["n_envs"] == nominal["n_envs"] and ddpg["algorithm"]["buffer_size"] == nominal["algorithm"]["buffer_size"]
    )
    assert ddpg["algorithm"]["learning_rate"] == 5e-4
    assert ddpg["algorithm"]["actor"] == ddpg["algorithm"]["critic"] == [200, 200, 200]
    assert ddpg["env"] == base["env"] and ddpg["curriculum"] == base["curriculum"]  # the problem is the config's
    same = sp.apply(base, {"algorithm.name": "ppo", "network.width": 64})
    assert same["n_envs"] == base["n_envs"] and same["algorithm"]["actor"] == [64, 64]


def test_the_shipped_spaces_are_valid_and_the_paper_one_is_the_papers_search():
    for shipped in registry.CONFIG_DIR.glob("sweep_*.yaml"):
        sp.check(load_config(PAPER).to_dict(), sp.load(shipped))
    path = registry.CONFIG_DIR / "sweep_paper.yaml"
    space = sp.load(path)
    assert [d.key for d in space] == ["algorithm.learning_rate", "algorithm.name", "network.layers", "network.width"]
    s = sweep.plan(PAPER, path, Path("unused"), trials=8, budget_s=60.0)
    assert len(s.pending) == 8 and len({j["run_dir"] for j in s.pending}) == 8
    assert {j["config"]["algorithm"]["name"] for j in s.pending} <= {"ppo", "ddpg"}


@pytest.fixture(scope="module")
def tiny_sweep(tmp_path_factory):
    """Two PPO trials of paper.yaml, 2 s of training each, one evaluation episode, on the local pool."""
    tmp = tmp_path_factory.mktemp("sweep")
    space = tmp / "space.yaml"
    space.write_text("algorithm.learning_rate: {loguniform: [1.0e-4, 1.0e-3]}\nnetwork.width: {choice: [16, 32]}\n")
    argv = ["sweep", str(PAPER), "--space", str(space), "--trials", "2", "--budget-s", "2", "--episodes", "1"]
    argv += ["--address", "local", "--workers", "2", "--curve-points", "1", "--curve-episodes", "1"]
    argv += ["--out", str(tmp / "out")]
    assert cli.main(argv) == 0
    return tmp / "out", argv


@pytest.mark.slow
def test_a_tiny_sweep_writes_its_ranking_figure_readme_and_best_config(tiny_sweep):
    out, _ = tiny_sweep
    for name in ("results.json", "results.csv", "sweep.png", "README.md", "best.yaml", "best.onnx"):
        assert (out / name).is_file(), name
    results = json.loads((out / "results.json").read_text())
    trials = results["trials"]
    assert len(trials) == 2 and results["trials_total"] == 2 and results["metric"] == "eta"
    assert trials[0]["eta"] >= trials[1]["eta"] and [t["rank"] for t in trials] == [1, 2]
    assert results["best"]["trial"] == trials[0]["trial"] and results["winds"] == [3.0]  # paper.yaml's monitor wind
    assert all(t["simulated_s"] > 0 and t["episodes_per_wind"] == 1 for t in trials)
    rows = (out / "results.csv").read_text().splitlines()
    assert len(rows) == 3 and rows[0].startswith("rank,trial,algorithm.learning_rate,network.width,eta")
    best = load_config(out / "best.yaml")
    params = trials[0]["params"]
    assert best.algorithm.learning_rate == params["algorithm.learning_rate"]
    assert best.algorithm.actor == best.algorithm.critic == (params["network.width"],) * 2
    assert best.curriculum == load_config(PAPER).curriculum  # unsized: the config's whole curriculum
    text = (out / "README.md").read_text()
    assert "## Best trial" in text and f"`{trials[0]['trial']}`" in text and "![sweep](sweep.png)" in text
    for t in trials:
        run = out / "runs" / t["trial"]
        assert (run / "result.json").is_file() and (run / "policy.onnx").is_file()


@pytest.mark.slow
def test_a_rerun_skips_finished_trials(tiny_sweep, capsys):
    out, argv = tiny_sweep
    model = next((out / "runs").glob("*/model.zip"))
    stamp = model.stat().st_mtime_ns
    assert cli.main(argv) == 0
    assert "0 trial(s) to run, 2 already finished" in capsys.readouterr().out
    assert model.stat().st_mtime_ns == stamp
    assert len(json.loads((out / "results.json").read_text())["trials"]) == 2
    # a third trial with the same seed keeps the first two and adds one
    i = argv.index("--trials")
    assert cli.main([*argv[: i + 1], "3", *argv[i + 2 :], "--dry-run"]) == 0
    assert "3 trial(s) (random), 1 to run, 2 finished" in capsys.readouterr().out


def test_dry_run_writes_nothing(tmp_path, capsys):
    space = _space(tmp_path, "algorithm.learning_rate: {loguniform: [1.0e-5, 1.0e-3]}\n")
    out = tmp_path / "out"
    assert cli.main(["sweep", str(PAPER), "--space", str(space), "--trials", "3", "--out", str(out), "--dry-run"]) == 0
    printed = capsys.readouterr().out
    assert "3 trial(s) (random), 3 to run" in printed and printed.count("algorithm.learning_rate=") == 3
    assert not out.exists() and os.listdir(tmp_path) == ["space.yaml"]
    with pytest.raises(ConfigError, match="--metric"):
        sweep.plan(PAPER, space, out, metric="speed")
    assert yaml.safe_load(space.read_text())  # untouched


def test_a_truncated_trial_result_is_one_error_naming_it(tmp_path, capsys):
    """issue 23 item 12: a truncated runs/TRIAL/result.json raised a JSON traceback, even with --dry-run."""
    space = registry.CONFIG_DIR / "sweep_paper.yaml"
    out = tmp_path / "sweep"
    (first,) = sweep.plan(PAPER, space, out, trials=1, budget_s=60.0).pending
    Path(first["run_dir"]).mkdir(parents=True)
    (Path(first["run_dir"]) / "result.json").write_text('{"trial": 0, "evalua')
    argv = [
        "sweep",
        str(PAPER),
        "--space",
        str(space),
        "--trials",
        "1",
        "--budget-s",
        "60",
        "--out",
        str(out),
        "--dry-run",
    ]
    assert cli.main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "result.json is not a complete trial result" in err[0]
