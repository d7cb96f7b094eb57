"""Outputs never land in the source tree by default, and never overwrite or mix results
(training/outputs.py and the commands that use it)."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

from thermalsoar.training.cli import main
from thermalsoar.training.outputs import clear_outputs, default_out, safe_name, wind_tag

AGENTS = Path(__file__).resolve().parents[2] / "training" / "agents"


def test_default_folders_are_under_runs_and_named_safely(tmp_path):
    folder = default_out("evaluate", "pointmass_paper", "", "wind-check")
    assert folder == Path("runs/evaluate/pointmass_paper-wind-check")
    assert default_out("track") == Path("runs/track")
    assert safe_name("../a b") == "a_b" and safe_name("") == "unnamed"
    assert [wind_tag(u) for u in (3.0, 3.04, 3.001, -2.5)] == ["3.0", "3.04", "3.001", "-2.5"]
    (tmp_path / "violins.png").write_text("old")
    (tmp_path / "notes.txt").write_text("mine")
    (tmp_path / "sub").mkdir()
    assert clear_outputs(tmp_path, ["*.png", "sub"]) == [tmp_path / "violins.png"]
    assert (tmp_path / "notes.txt").is_file() and (tmp_path / "sub").is_dir()


def test_evaluate_writes_under_runs_by_model_never_beside_it(tmp_path, monkeypatch, capsys):
    """issue 23 item 3: evaluating a shipped agent rewrote training/agents/NAME/evaluation/,
    and best_model.zip overwrote model.zip's tables."""
    run = tmp_path / "src" / "myrun"
    run.mkdir(parents=True)
    for name in ("config.yaml", "model.zip"):
        shutil.copy(AGENTS / "pointmass_air" / name, run / name)
    shutil.copy(AGENTS / "pointmass_air" / "model.zip", run / "best_model.zip")
    work = tmp_path / "work"
    work.mkdir()
    monkeypatch.chdir(work)
    base = ["--episodes", "1", "--winds", "3", "--workers", "1", "--no-figures"]
    assert main(["evaluate", str(run / "model.zip"), *base]) == 0
    assert main(["evaluate", str(run / "best_model.zip"), *base]) == 0
    assert main(["evaluate", str(run / "model.zip"), "--plant", "jsbsim", "--env", "episode_s=5", *base]) == 0
    capsys.readouterr()
    assert sorted(p.name for p in (work / "runs" / "evaluate").iterdir()) == [
        "myrun",
        "myrun-best_model",
        "myrun-on-jsbsim",
    ]
    assert sorted(p.name for p in run.iterdir()) == ["best_model.zip", "config.yaml", "model.zip"]


def test_a_reused_folder_loses_its_stale_figures(tmp_path, capsys):
    out = tmp_path / "ev"
    out.mkdir()
    for stale in ("violins.png", "view.html", "trajectories_3d.png"):
        (out / stale).write_text("from an earlier evaluation")
    (out / "mine.txt").write_text("not the command's")
    assert (
        main(
            [
                "evaluate",
                "--controller",
                "circling",
                "--episodes",
                "1",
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
    capsys.readouterr()
    assert sorted(p.name for p in out.iterdir()) == ["evaluation.csv", "evaluation.json", "mine.txt"]


def test_fly_gives_close_winds_their_own_files(tmp_path, capsys):
    """issue 23 item 10: `fly --wind-mps 3.0 3.04` overwrote the first wind's figure."""
    out = tmp_path / "fly"
    (out).mkdir()
    (out / "trajectory_pointmass_u5.0.png").write_text("an earlier run's wind")
    assert (
        main(
            ["fly", "--wind-mps", "3.0", "3.04", "--episodes", "1", "--episode-s", "5", "--no-view", "--out", str(out)]
        )
        == 0
    )
    capsys.readouterr()
    assert sorted(p.name for p in out.glob("trajectory_*.png")) == [
        "trajectory_pointmass_u3.0.png",
        "trajectory_pointmass_u3.04.png",
    ]
    assert set(json.loads((out / "metrics_pointmass.json").read_text())["per_wind"]) == {"3.0", "3.04"}


def test_fly_without_out_writes_under_runs(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(["fly", "--wind-mps", "3", "--episodes", "1", "--episode-s", "5", "--no-view"]) == 0
    assert "runs/fly/circling" in capsys.readouterr().out
    assert (tmp_path / "runs" / "fly" / "circling" / "metrics_pointmass.json").is_file()


def test_experiments_write_under_runs_unless_told(tmp_path, monkeypatch, capsys):
    """issue 23 item 3: an experiment's default output was its committed folder."""
    monkeypatch.chdir(tmp_path)
    assert main(["experiment", "rewards", "--dry-run", "--seeds", "1"]) == 0
    printed = capsys.readouterr().out
    assert "runs/experiments/rewards/" in printed and "training/experiments" not in printed
