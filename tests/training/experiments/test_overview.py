"""``thermalsoar experiment --overview`` and ``--plant jsbsim``."""

from __future__ import annotations

import json
import os
from pathlib import Path

import pytest

from thermalsoar.envs.errors import ConfigError
from thermalsoar.training import cli
from thermalsoar.training.experiments import catalogue, overview, registry, runner

EXPERIMENTS = catalogue.experiments()


def _results(path: Path, claims: list[dict], **meta) -> None:
    path.mkdir(parents=True)
    data = {"claims": claims, "variants": [{"name": "a", "training": meta.pop("training", [])}], **meta}
    (path / "results.json").write_text(json.dumps(data))


def _rows(text: str) -> list[list[str]]:
    table = text.split("## Claims")[1].split("\n\n")[1]
    return [[c.strip() for c in line.strip("|").split(" | ")] for line in table.splitlines()[2:]]


def test_overview_lists_every_claim_of_every_experiment_and_marks_missing_ones_not_run(tmp_path):
    rewards, robustness = EXPERIMENTS["rewards"], EXPERIMENTS["robustness"]
    first, second = rewards.claims[0].paper, rewards.claims[1].paper
    _results(
        tmp_path / "rewards",
        [
            {"paper": first, "held": True, "measured": "length 0.04"},
            {"paper": second, "held": None, "measured": "vz_center not run"},
        ],
        seeds=2,
        budget_s=3.0,
        episodes=5,
        training=[{"seed": 0}],
    )
    third = rewards.claims[2].paper
    _results(
        tmp_path / "rewards-windy-plume",
        [{"paper": third, "held": True, "measured": "eta 0.5"}],
        seeds=3,
        sim_s=4e6,
        episodes=10,
        scenario="windy-plume",
        training=[{"seed": 0}],
    )
    _results(
        tmp_path / "rewards-windy-plume-on-jsbsim",
        [{"paper": third, "held": False, "measured": "eta -0.2"}],
        seeds=3,
        episodes=10,
        scenario="windy-plume",
        fly_on="jsbsim",
        policies_from="training/experiments/rewards-windy-plume",
    )
    gusts = robustness.claims[-1].paper
    _results(
        tmp_path / "robustness-jsbsim",
        [{"paper": gusts, "held": False, "measured": "climb | 0.1"}],
        episodes=20,
        model="training/agents/jsbsim_vulture/model.zip",
    )
    assert cli.main(["experiment", "--overview", "--out", str(tmp_path)]) == 0
    text = (tmp_path / "README.md").read_text()
    assert text.startswith("# The paper's experiments: measured results\n\nEach folder holds")
    rows = _rows(text)
    assert len(rows) == sum(max(1, len(e.claims)) for e in EXPERIMENTS.values())
    for exp in EXPERIMENTS.values():
        assert any(exp.name in r[0] for r in rows), exp.name
        for claim in exp.claims:
            assert any(r[2] == claim.paper for r in rows if exp.name in r[0]), claim.paper
    by_claim = {(r[0], r[2]): r[3:] for r in rows}
    # one verdict per setting: paper formulation, physical point mass, physical JSBSim, trained on JSBSim
    assert by_claim[("[`rewards`](rewards/README.md)", first)] == ["held", "not run", "not run", "not run"]
    assert by_claim[("[`rewards`](rewards/README.md)", second)] == ["not run"] * 4  # its variant was not run
    assert by_claim[("`robustness`", gusts)] == ["not run", "not run", "not run", "not held"]
    assert by_claim[("[`rewards`](rewards/README.md)", third)] == ["not run", "held", "not held", "not run"]
    untouched = [r for r in rows if "rewards" not in r[0] and r[2] != gusts]
    assert untouched and all(r[3:] == ["not run"] * 4 for r in untouched)
    measured = text.split("## Measured")[1].split("## Runs")[0]
    paper, point, flown, jsbsim = measured.split("\n### ")[1:]
    assert "| `rewards` | " + first + " | length 0.04 | held |" in paper
    assert "| `rewards-windy-plume` | " + third + " | eta 0.5 | held |" in point
    assert "| `rewards-windy-plume-on-jsbsim` | " + third + " | eta -0.2 | not held |" in flown
    assert "| `robustness-jsbsim` | " + gusts + " | climb \\| 0.1 | not held |" in jsbsim
    runs = text.split("## Runs")[1]
    assert (
        "| `rewards` | Fig. 4 | 2 seeds x 3 s (wall clock) of training per variant, 5 episodes per u, "
        "version 0.1.0 | 3 seeds x 4e+06 simulated s of training per variant" in runs
    )
    assert (
        "| `robustness` | Fig. 6 | not run | not run | not run | `jsbsim_vulture`, evaluated only, 20 episodes "
        "per u, version 0.1.0 |" in runs
    )
    assert (
        "the policies of 3 seeds per variant from `training/experiments/rewards-windy-plume`, flown untrained, "
        "10 episodes per u" in runs
    )


def test_overview_refuses_a_name_and_reports_broken_results(tmp_path, capsys):
    assert cli.main(["experiment", "rewards", "--overview", "--out", str(tmp_path)]) == 2
    assert "give no NAME" in capsys.readouterr().err
    (tmp_path / "memory").mkdir()
    (tmp_path / "memory" / "results.json").write_text("{not json")
    with pytest.raises(ConfigError, match=r"memory.*not valid JSON"):
        overview.write(tmp_path)


def test_plant_jsbsim_evaluates_the_jsbsim_agent_into_its_own_folder(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)  # the default output folder is relative: nothing may be written
    robustness = EXPERIMENTS["robustness"]
    assert registry.jsbsim_model(robustness) == str(registry.JSBSIM_AGENT)
    assert cli.main(["experiment", "robustness", "--plant", "jsbsim", "--dry-run"]) == 0
    printed = capsys.readouterr().out
    assert "runs/experiments/robustness-jsbsim/runs/nominal/eval" in printed
    p = runner.plan(robustness, tmp_path / "r", episodes=1, plant="jsbsim")
    assert {j["model"] for j in p.pending} == {str(registry.JSBSIM_AGENT.resolve())}
    assert p.plant == "jsbsim" and p.estimate_s(1) > runner.plan(robustness, tmp_path / "r", episodes=1).estimate_s(1)
    assert not os.listdir(tmp_path)
    # a point-mass agent is refused by name; a training experiment with the reason
    assert cli.main(["experiment", "robustness", "--plant", "jsbsim", "--model", robustness.model, "--dry-run"]) == 2
    assert "trained on 'pointmass'" in capsys.readouterr().err
    assert cli.main(["experiment", "algorithms", "--plant", "jsbsim", "--dry-run"]) == 2
    err = capsys.readouterr().err
    assert "does not train on JSBSim" in err and "off-policy" in err and len(err.splitlines()) == 1


def test_a_training_experiment_trains_its_question_on_jsbsim(tmp_path):
    """--plant jsbsim keeps what the experiment varies and swaps what belongs to the plant."""
    actions = EXPERIMENTS["actions"]
    p = runner.plan(actions, tmp_path / "a", seeds=2, budget_s=900, episodes=1, plant="jsbsim")
    assert len(p.pending) == 2 * len(actions.variants) and p.plant == "jsbsim"
    configs = {(j["variant"], j["seed"]): j["config"] for j in p.pending}
    bank = configs[("bank", 0)]
    assert bank["plant"] == "jsbsim" and bank["env"]["actions"] == ["bank"]
    assert "dynamics" not in bank["env"] and bank["env"]["alpha_limit_deg"] == 20.0
    assert bank["algorithm"]["name"] == "ppo" and bank["vec_env"] == "dummy"
    paper = runner.plan(actions, tmp_path / "b", seeds=1, budget_s=900, episodes=1).pending[0]["config"]
    assert bank["env"]["reward_terms"] == paper["env"]["reward_terms"]
    assert bank["env"]["start_distance_m"] == paper["env"]["start_distance_m"]
    # sized for JSBSim's rate: about 400 simulated s per wall-clock second, not the point mass's 10,000
    expected = 900 * registry.JSBSIM_REFERENCE_RATE["ppo"]
    assert sum(s["steps"] for s in bank["curriculum"]) == pytest.approx(expected, rel=0.01)
    assert "sideslip" in configs[("bank_alpha_sideslip", 1)]["env"]["actions"]
    assert not os.listdir(tmp_path)


def test_an_experiment_in_an_anchored_thermal_gets_the_anchored_jsbsim_agent():
    base = EXPERIMENTS["robustness"]
    anchored = registry.Experiment(
        "x",
        "",
        "",
        "",
        (registry.Variant("a", "a", eval_env={"thermal_drift": "anchored"}),),
        (3.0,),
        (),
        (),
        dict,
        trains=False,
        model=base.model,
    )
    assert registry.jsbsim_model(anchored) == str(registry.JSBSIM_ANCHORED_AGENT)
    assert Path(registry.JSBSIM_ANCHORED_AGENT).is_file() and Path(registry.JSBSIM_AGENT).is_file()


def test_overview_gives_each_miss_its_recorded_reason_and_refuses_stale_ones(tmp_path):
    """OUT/misses.yaml: the reason sits beside its miss; a miss without one says so, as does
    every miss of a folder without the file (the committed reasons describe the committed
    numbers); a folder or claim that no experiment has is refused, naming it."""
    robustness = EXPERIMENTS["robustness"]
    gusts, weak = robustness.claims[-1].paper, robustness.claims[1].paper
    _results(
        tmp_path / "robustness",
        [{"paper": gusts, "held": False, "measured": "m1"}, {"paper": weak, "held": False, "measured": "m2"}],
        episodes=20,
    )
    no_file = overview.render([robustness], tmp_path)  # the committed reasons are not another page's
    assert f"| `robustness` | {gusts} | m1 | not held | {overview.NO_REASON} |" in no_file
    (tmp_path / "misses.yaml").write_text(f"robustness:\n  {json.dumps(gusts)}: >-\n    the gusts are\n    weaker\n")
    text = overview.render([robustness], tmp_path)
    assert f"| `robustness` | {gusts} | m1 | not held | the gusts are weaker |" in text
    assert f"| `robustness` | {weak} | m2 | not held | {overview.NO_REASON} |" in text
    (tmp_path / "misses.yaml").write_text(f"robustnes:\n  {json.dumps(gusts)}: x\n")
    with pytest.raises(ConfigError, match="robustnes"):
        overview.render([robustness], tmp_path)
    (tmp_path / "misses.yaml").write_text('robustness:\n  "a claim nobody makes": x\n')
    with pytest.raises(ConfigError, match="a claim nobody makes"):
        overview.render([robustness], tmp_path)


def test_the_committed_reasons_name_real_folders_and_claims():
    """training/experiments/misses.yaml parses against the registry (a renamed claim fails here)."""
    reasons = overview.misses(Path(overview.__file__).parent, list(EXPERIMENTS.values()))
    assert reasons and all(text for text in reasons.values())
