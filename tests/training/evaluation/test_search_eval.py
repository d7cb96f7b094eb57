"""evaluate --task search|field: seeded episodes shared by every source, the thermals-used
count, the outputs and the command line."""

from __future__ import annotations

import json

import numpy as np
import pytest

from thermalsoar.envs.errors import ConfigError
from thermalsoar.envs.metrics import thermals_used
from thermalsoar.training.evaluation.search_eval import (
    SEARCH_BANDS_M,
    case_options,
    evaluate_task,
    paired,
    task_seed,
    write_results,
)


def test_a_thermal_is_used_when_one_stay_near_it_gains_the_height() -> None:
    tr = {
        "thermal_id": [0, 0, 0, 0, 0, 3, 3, 3, 3, 0, 0],
        "distance_m": [50, 50, 50, 90, 50, 40, 40, 40, 40, 40, 40],
        "height_m": [500, 520, 525, 540, 540, 500, 520, 540, 560, 600, 601],
    }

    # thermal 0: 25 m in its first stay (broken by 90 m), 1 m in its last; thermal 3: 60 m
    def used(in_thermal_m: float, gain_m: float) -> int:
        return thermals_used(tr["thermal_id"], tr["distance_m"], tr["height_m"], in_thermal_m, gain_m)

    assert used(80.0, gain_m=30.0) == 1
    assert used(80.0, gain_m=20.0) == 2
    assert used(100.0, gain_m=30.0) == 2  # within 100 m thermal 0's stay is unbroken


def test_the_cases_and_their_seeds() -> None:
    assert case_options("search", 1)["start_distance_m"] == SEARCH_BANDS_M[1] == (150.0, 300.0)
    assert case_options("field", 0)["thermals"] == "field" and case_options("field", 0)["episode_s"] == 1800.0
    seeds = {
        task_seed(0, t, c, u, i)
        for t, c in (("search", 0), ("search", 1), ("field", 0))
        for u in (0.0, 3.0)
        for i in range(3)
    }
    assert len(seeds) == 18
    with pytest.raises(ConfigError, match="task"):
        case_options("race", 0)


def test_every_source_flies_the_same_episodes(tmp_path) -> None:
    result = evaluate_task(
        "search",
        [("ardusoar", "ardusoar"), ("circling", "circling")],
        {"episode_s": 50.0},
        [3.0],
        episodes=1,
        base_seed=4,
    )
    rows = result["rows"]
    assert len(rows) == 2 * 2 and all(r["duration_s"] == pytest.approx(200.0) for r in rows)  # the task's length
    for case in ("80-150 m", "150-300 m"):
        by_source = {
            s: sorted(r["seed"] for r in rows if r["source"] == s and r["case"] == case)
            for s in ("ardusoar", "circling")
        }
        assert by_source["ardusoar"] == by_source["circling"]
    table = {(r["source"], r["case"]): r for r in result["table"]}
    assert table[("ardusoar", "80-150 m")]["climb_mean_mps"] > table[("circling", "80-150 m")]["climb_mean_mps"]
    (near,) = [p for p in result["paired"] if p["case"] == "80-150 m"]
    assert near["source"] == "circling" and near["reference"] == "ardusoar" and near["episodes"] == 1
    assert near["difference_mean"] == pytest.approx(
        table[("circling", "80-150 m")]["climb_mean_mps"] - table[("ardusoar", "80-150 m")]["climb_mean_mps"]
    )
    write_results(result, tmp_path, figures=False)
    saved = json.loads((tmp_path / "search_eval.json").read_text())
    assert saved["task"] == "search" and len(saved["table"]) == 4 and "trajectory" not in saved["rows"][0]
    assert (tmp_path / "search_paired.csv").read_text().startswith("source,reference,case")


def test_the_paired_comparison_matches_episodes_by_their_index() -> None:
    rows = [
        {"source": s, "case": "field", "wind_mps": 0.0, "index": i, "height_kept_m": h}
        for s, hs in (("ardusoar", [10.0, -50.0, 30.0]), ("agent", [40.0, -20.0, 20.0]))
        for i, h in enumerate(hs)
    ]
    result = {
        "task": "field",
        "sources": [{"label": "ardusoar"}, {"label": "agent"}],
        "rows": rows,
        "table": [{"case": "field", "wind_mps": 0.0}],
    }
    (p,) = paired(result, "ardusoar")
    assert p["quantity"] == "height_kept_m" and p["episodes"] == 3
    assert p["difference_mean"] == pytest.approx((30.0 + 30.0 - 10.0) / 3)
    assert p["difference_se"] == pytest.approx(np.std([30.0, 30.0, -10.0], ddof=1) / np.sqrt(3))
    assert (p["wins"], p["losses"]) == (2, 1)


@pytest.mark.slow
def test_the_field_task_counts_thermals_and_height(tmp_path) -> None:
    result = evaluate_task("field", [("ardusoar", "ardusoar")], {}, [0.0], episodes=1, base_seed=1)
    (row,) = result["rows"]
    assert row["duration_s"] == pytest.approx(1800.0) or row["termination"] != "time_limit"
    assert row["thermals_used"] >= 1  # the start is next to the reference thermal
    if row["flying_at_end"]:
        assert row["height_kept_m"] == pytest.approx(row["mean_climb_mps"] * row["duration_s"], abs=1e-6)
    else:
        assert row["height_kept_m"] == -500.0
    assert result["table"][0]["kept_height_frac"] == float(row["height_kept_m"] >= 0.0)
    assert "field" in row["trajectory"] and np.asarray(row["trajectory"]["field"]).shape[1] == 5
    paths = write_results(result, tmp_path)
    assert (tmp_path / "climb.png") in paths and (tmp_path / "trajectory_ardusoar_field_u0.png") in paths


def test_bad_options_name_the_option() -> None:
    with pytest.raises(ConfigError, match="field_size_m"):
        evaluate_task("field", [("ardusoar", "ardusoar")], {"field_size_m": 1.0}, [0.0], episodes=1)
    with pytest.raises(ConfigError, match="episodes"):
        evaluate_task("search", [("ardusoar", "ardusoar")], {}, [0.0], episodes=0)


def test_the_command_line(tmp_path, capsys) -> None:
    from thermalsoar.training.cli import main

    out = tmp_path / "search"
    assert (
        main(
            [
                "evaluate",
                "--task",
                "search",
                "--controller",
                "ardusoar",
                "--baselines",
                "--episodes",
                "1",
                "--winds",
                "2",
                "--workers",
                "1",
                "--no-figures",
                "--out",
                str(out),
            ]
        )
        == 0
    )
    saved = json.loads((out / "search_eval.json").read_text())
    assert [s["label"] for s in saved["sources"]] == ["ardusoar"] and len(saved["rows"]) == 2
    assert "80-150 m" in capsys.readouterr().out
    assert main(["evaluate", "--task", "search", "--baselines", "no-such-controller", "--out", str(out)]) == 2


def test_the_shipped_searching_agent_senses_only_what_an_aircraft_measures() -> None:
    """search_vulture flies over MAVLink: its observation has no distance or wing-updraft
    channel, and its search results name the baseline it was measured against."""
    from pathlib import Path

    from thermalsoar.envs.observation import NOMINAL_VARIABLES
    from thermalsoar.training.config import load_config

    agent = Path(__file__).resolve().parents[3] / "training" / "agents" / "search_vulture"
    env = load_config(agent / "config.yaml").env_config()
    assert set(env.observation) <= set(NOMINAL_VARIABLES)
    assert "center" not in env.reward_terms  # rewarded for climb alone (its config says why)
    for folder in ("search_task", "search_task_jsbsim"):
        table = json.loads((agent / folder / "search_eval.json").read_text())["table"]
        sources = {row["source"] for row in table}
        assert {"search_vulture", "ardusoar", "circling"} <= sources
        assert {row["wind_mps"] for row in table} == {float(u) for u in range(7)}


def test_the_command_lines_episode_length_is_flown_and_recorded(tmp_path, capsys):
    """issue 23 item 9: the search task recorded `--env episode_s` but flew 200 s."""
    from thermalsoar.training.cli import main

    out = tmp_path / "search"
    assert (
        main(
            [
                "evaluate",
                "--task",
                "search",
                "--baselines",
                "ardusoar",
                "--episodes",
                "1",
                "--winds",
                "3",
                "--env",
                "episode_s=20",
                "--workers",
                "1",
                "--no-figures",
                "--out",
                str(out),
            ]
        )
        == 0
    )
    capsys.readouterr()
    saved = json.loads((out / "search_eval.json").read_text())
    assert saved["episode_s"] == 20.0 and "episode_s" not in saved["env_options"]
    assert all(r["duration_s"] <= 20.0 + 1e-9 for r in saved["rows"]) and len(saved["rows"]) == 2


@pytest.mark.parametrize("task", ["search", "field"])
def test_a_model_flies_the_task_n_at_a_time_as_the_scalar_env_flies_it(task, monkeypatch) -> None:
    """The batched path's rows (thermals used, height kept, climb, ending) are the scalar
    env's, episode for episode; the recorded first episodes fly on the scalar env in both."""
    from thermalsoar.training.evaluation import search_eval

    sources = [("agent", "training/agents/search_vulture/model.zip"), ("ardusoar", "ardusoar")]
    args = (task, sources, {}, [0.0, 3.0])
    kwargs = {"episodes": 4, "base_seed": 2, "episode_s": 300.0 if task == "field" else 120.0}
    flown: list[int] = []
    real = search_eval._fly_batched

    def counted(*a):
        left, rows = real(*a)
        flown.append(len(rows))
        return left, rows

    monkeypatch.setattr(search_eval, "_fly_batched", counted)
    batched = evaluate_task(*args, **kwargs)
    assert flown == [2 * 3 * (2 if task == "search" else 1)]  # the agent's unrecorded episodes
    monkeypatch.setattr(search_eval, "_fly_batched", lambda t, s, o, e, jobs: (jobs, []))
    scalar = evaluate_task(*args, **kwargs)
    assert len(batched["rows"]) == len(scalar["rows"]) == 2 * 2 * 4 * (2 if task == "search" else 1)
    used = 0
    for b, s in zip(batched["rows"], scalar["rows"], strict=True):
        assert (b["source"], b["case"], b["wind_mps"], b["index"]) == (
            s["source"],
            s["case"],
            s["wind_mps"],
            s["index"],
        )
        assert b["termination"] == s["termination"] and b["thermals_used"] == s["thermals_used"]
        assert b["found"] == s["found"] and b["flying_at_end"] == s["flying_at_end"]
        # the same bits: a trained agent's circling flight would grow any rounding difference
        # of the policy's forward pass (training/policies/policy.py: MIN_ROWS) into metres
        assert b["height_kept_m"] == s["height_kept_m"] and b["mean_climb_mps"] == s["mean_climb_mps"]
        used += b["thermals_used"]
    assert used > 0  # the comparison saw thermals being used
    for a, b in zip(batched["table"], scalar["table"], strict=True):
        assert a["thermals_used_mean"] == b["thermals_used_mean"] and a["found_frac"] == b["found_frac"]
