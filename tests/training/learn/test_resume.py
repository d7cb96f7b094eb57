"""A resumed run keeps its last checkpoint and nothing the lost interval after it wrote."""

from __future__ import annotations

import csv
import json
import shutil
from pathlib import Path

import pytest

from thermalsoar.training import cli
from thermalsoar.training.learn.callbacks import LEARNING_CURVE_FIELDS
from thermalsoar.training.learn.resume import tidy_resumed_run


def _rows(path: Path) -> list[dict]:
    return list(csv.DictReader(path.open()))


def _write_rows(path: Path, rows: list[dict]) -> None:
    with path.open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=LEARNING_CURVE_FIELDS)
        w.writeheader()
        w.writerows(rows)


def _row(step: int, climb: float, wall_s: float) -> dict:
    return {
        "step": step,
        "wall_s": wall_s,
        "stage": 0,
        "wind_mps": 3.0,
        "episodes": 1,
        "climb_mean_mps": climb,
        "climb_std_mps": 0.0,
        "eta_mean": 0.0,
        "time_in_thermal_frac": 0.0,
        "stable_frac": 1.0,
    }


@pytest.mark.slow
def test_the_checkpoint_keeps_a_copy_of_the_best_policy(tiny_run):
    state = json.loads((tiny_run / "checkpoints" / "state.json").read_text())
    assert state["best"] == json.loads((tiny_run / "best_model.json").read_text())
    kept = tiny_run / "checkpoints" / state["best_model"]
    assert kept.read_bytes() == (tiny_run / "best_model.zip").read_bytes()


@pytest.mark.slow
def test_resume_drops_what_the_lost_interval_wrote(tiny_run, tmp_path, capsys):
    """The run was killed after its checkpoint at 1200: the interval after it had written
    learning-curve rows, a better 'best' policy and temporary files of a checkpoint in
    progress. The resumed run must look as if that interval never happened."""
    from stable_baselines3 import DDPG

    run = tmp_path / "run"
    shutil.copytree(tiny_run, run)
    curve = run / "learning_curve.csv"
    lost = [_row(1300, 9.0, 1e5), _row(1400, 9.5, 1e5 + 60)]
    _write_rows(curve, _rows(curve) + lost)
    (run / "best_model.json").write_text(json.dumps(lost[1]))
    (run / "best_model.zip").write_bytes(b"policy of the lost interval")
    for junk in (
        run / ".model.zip.tmp",
        run / "checkpoints" / ".model_1500.zip.tmp",
        run / "checkpoints" / "model_1500.zip",
        run / "checkpoints" / "best_model_1400.zip",
    ):
        junk.write_bytes(b"half written")
    assert cli.main(["train", "--resume", str(run), "--total-steps", "1300", "--no-progress"]) == 0
    assert "dropped 2 row(s) after step 1200" in capsys.readouterr().out
    rows = _rows(curve)
    steps, walls = [int(r["step"]) for r in rows], [float(r["wall_s"]) for r in rows]
    assert steps == sorted(set(steps)) and steps[-1] == 1300  # unique, increasing, the new final row
    assert walls == sorted(walls) and walls[-1] < 1e5  # wall-clock time never goes backwards
    best = json.loads((run / "best_model.json").read_text())
    assert best["climb_mean_mps"] == pytest.approx(max(float(r["climb_mean_mps"]) for r in rows))
    assert int(best["step"]) in steps and best["climb_mean_mps"] < 9.0
    DDPG.load(run / "best_model.zip", device="cpu")
    leftovers = [p.name for p in [*run.iterdir(), *(run / "checkpoints").iterdir()] if p.name.endswith(".tmp")]
    assert leftovers == [] and not (run / "checkpoints" / "model_1500.zip").exists()


@pytest.mark.slow
def test_a_finished_run_killed_while_writing_its_model_resumes(tiny_run, tmp_path):
    run = tmp_path / "run"
    shutil.copytree(tiny_run, run)
    (run / "model.zip").unlink()
    rows = len(_rows(run / "learning_curve.csv"))
    assert cli.main(["train", "--resume", str(run), "--no-progress"]) == 0
    assert (run / "model.zip").is_file() and len(_rows(run / "learning_curve.csv")) == rows


def _run_folder(tmp_path: Path, state_extra: dict, best_step: int) -> tuple[Path, dict]:
    """A run checkpointed at step 600 whose lost interval went on to step 700."""
    run = tmp_path / "run"
    (run / "checkpoints").mkdir(parents=True)
    (run / "checkpoints" / "model_600.zip").write_bytes(b"policy at 600")
    state = {
        "num_timesteps": 600,
        "model": "model_600.zip",
        "replay_buffer": None,
        "vec_normalize": None,
        "curriculum": {"index": 0, "stage_start_step": 0},
        **state_extra,
    }
    (run / "checkpoints" / "state.json").write_text(json.dumps(state))
    _write_rows(run / "learning_curve.csv", [_row(500, -1.0, 10.0), _row(600, 0.5, 12.0), _row(700, 2.0, 14.0)])
    (run / "best_model.json").write_text(json.dumps(_row(best_step, 2.0, 14.0)))
    (run / "best_model.zip").write_bytes(f"policy at {best_step}".encode())
    return run, state


def test_the_best_is_put_back_from_the_checkpoints_copy(tmp_path):
    run, state = _run_folder(tmp_path, {"best_model": "best_model_500.zip", "best": _row(500, -1.0, 10.0)}, 700)
    (run / "checkpoints" / "best_model_500.zip").write_bytes(b"policy at 500")
    tidy_resumed_run(run, run / "checkpoints", state)
    assert (run / "best_model.zip").read_bytes() == b"policy at 500"
    assert json.loads((run / "best_model.json").read_text())["step"] == 500
    assert [int(r["step"]) for r in _rows(run / "learning_curve.csv")] == [500, 600]


def test_a_checkpoint_without_a_best_removes_a_later_one(tmp_path):
    run, state = _run_folder(tmp_path, {"best_model": None, "best": None}, 700)
    tidy_resumed_run(run, run / "checkpoints", state)
    assert not (run / "best_model.zip").exists() and not (run / "best_model.json").exists()


def test_older_checkpoints_fall_back_to_the_checkpoints_own_policy(tmp_path):
    """A checkpoint written before it kept a copy of the best: when its own row is the best
    kept, its policy is the best at or before it; otherwise the lost best is removed."""
    run, state = _run_folder(tmp_path, {}, 700)
    notes = tidy_resumed_run(run, run / "checkpoints", state)
    assert (run / "best_model.zip").read_bytes() == b"policy at 600"
    assert json.loads((run / "best_model.json").read_text())["step"] == 600
    assert any("dropped 1 row" in n for n in notes)
    run2 = tmp_path / "second"
    run2.mkdir()
    run, state = _run_folder(run2, {}, 700)
    _write_rows(run / "learning_curve.csv", [_row(500, 1.0, 10.0), _row(600, 0.5, 12.0), _row(700, 2.0, 14.0)])
    notes = tidy_resumed_run(run, run / "checkpoints", state)
    assert not (run / "best_model.zip").exists() and any("removed" in n for n in notes)
    run3 = tmp_path / "third"
    run3.mkdir()
    run, state = _run_folder(run3, {}, 500)  # a best at or before the checkpoint stays
    tidy_resumed_run(run, run / "checkpoints", state)
    assert (run / "best_model.zip").read_bytes() == b"policy at 500"


@pytest.mark.parametrize(
    "step, model, words",
    [
        (-5, "model_150000.zip", "num_timesteps -5; it must be >= 0"),
        (90000, "model_150000.zip", "inconsistent: num_timesteps 90000, but its model 'model_150000.zip'"),
    ],
)
def test_a_negative_or_contradicting_step_count_is_one_error(tmp_path, step, model, words):
    """issue 23 item 10: a negative num_timesteps wiped the curve and trained past --total-steps."""
    from thermalsoar.envs.errors import ConfigError
    from thermalsoar.training.learn.resume import read_state

    ckpt = tmp_path / "checkpoints"
    ckpt.mkdir()
    (ckpt / model).write_bytes(b"")
    state = {"num_timesteps": step, "model": model, "curriculum": {"index": 0, "stage_start_step": 0}}
    (ckpt / "state.json").write_text(json.dumps(state))
    with pytest.raises(ConfigError, match=words.replace("(", r"\(")):
        read_state(ckpt)
    (ckpt / "state.json").write_text(json.dumps({**state, "num_timesteps": 150000}))
    assert read_state(ckpt)["num_timesteps"] == 150000
