"""What a resumed run keeps: its last complete checkpoint, and nothing written after it.

A run killed between two checkpoints has flown an interval that the resumed run flies
again. Everything that interval left must go, or the run folder would describe a run
that never happened:

- ``checkpoints/state.json`` is read strictly: a truncated or incomplete one, one naming
  files that are gone, a negative step count or one that contradicts the checkpoint's own
  file name (``model_STEP.zip``) is a :class:`ConfigError` saying so (not a JSON
  traceback, nor a run that wipes its curve and trains past its budget).
- Temporary files of a write cut short (``.NAME.tmp``, see
  :func:`~thermalsoar.training.learn.callbacks.write_atomic`) and checkpoint files the state does
  not name (a later checkpoint half written) are removed.
- ``learning_curve.csv`` keeps the rows at or before the checkpoint's step, so steps stay
  unique and ``wall_s`` never goes backwards.
- ``best_model.zip``/``.json`` become the best at or before the checkpoint: the copy the
  checkpoint kept of it (``state["best_model"]``), or, for a checkpoint written before
  that copy was kept, the checkpoint's own policy when its row is the best kept, else none.
"""

from __future__ import annotations

import csv
import json
import re
import shutil
from pathlib import Path
from typing import Any

from thermalsoar.envs.errors import ConfigError
from thermalsoar.training.learn.callbacks import LEARNING_CURVE_FIELDS, write_atomic

STATE_NAME = "state.json"
BEST_NAME = "best_model.zip"


def read_state(ckpt_dir: Path) -> dict[str, Any]:
    """The checkpoint's state, checked: counters present, the files it names on disk."""
    path = ckpt_dir / STATE_NAME
    run = ckpt_dir.parent
    if not path.is_file():
        raise ConfigError(f"resume: {run} has no checkpoints/{STATE_NAME} to continue from")
    try:
        state = json.loads(path.read_text(encoding="utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise ConfigError(
            f"resume: {path} is not a complete checkpoint state (truncated or damaged: {exc}); "
            "restore it or start a new run"
        ) from None
    if not isinstance(state, dict):
        raise ConfigError(f"resume: {path} must hold a mapping, got {type(state).__name__}")
    for key, kind in (("num_timesteps", int), ("model", str), ("curriculum", dict)):
        if not isinstance(state.get(key), kind) or isinstance(state.get(key), bool):
            raise ConfigError(f"resume: {path} lacks a valid {key!r} (got {state.get(key)!r})")
    step = state["num_timesteps"]
    if step < 0:
        raise ConfigError(f"resume: {path} has num_timesteps {step}; it must be >= 0 (the steps trained so far)")
    named = _step_in_name(state["model"])
    if named is not None and named != step:
        raise ConfigError(
            f"resume: {path} is inconsistent: num_timesteps {step}, but its model {state['model']!r} "
            f"was saved at step {named}; restore the state or start a new run"
        )
    for key in ("model", "replay_buffer", "vec_normalize", "best_model"):
        name = state.get(key)
        if name is not None and not (ckpt_dir / str(name)).is_file():
            raise ConfigError(f"resume: {path} names {key} {name!r}, which is missing from {ckpt_dir}")
    return state


def _step_in_name(name: str) -> int | None:
    """The step of a checkpoint file named ``model_STEP.zip`` (None for another name)."""
    match = re.fullmatch(r"model_(\d+)\.zip", name)
    return int(match.group(1)) if match else None


def tidy_resumed_run(run: Path, ckpt_dir: Path, state: dict[str, Any]) -> list[str]:
    """Remove what the lost interval left (see the module docstring); returns notes to print."""
    notes = []
    removed = remove_partial_writes(run, ckpt_dir, state)
    if removed:
        notes.append(
            f"removed {len(removed)} file(s) of the interval after the checkpoint: "
            + ", ".join(p.name for p in removed)
        )
    step = int(state["num_timesteps"])
    kept, dropped = trim_learning_curve(run / "learning_curve.csv", step)
    if dropped:
        notes.append(f"learning_curve.csv: dropped {dropped} row(s) after step {step}")
    note = restore_best(run, ckpt_dir, state, kept)
    if note:
        notes.append(note)
    return notes


def remove_partial_writes(run: Path, ckpt_dir: Path, state: dict[str, Any]) -> list[Path]:
    """Temporary files in the run and checkpoint folders, and checkpoint files the state does not name."""
    named = {
        STATE_NAME,
        *(str(state[k]) for k in ("model", "replay_buffer", "vec_normalize", "best_model") if state.get(k) is not None),
    }
    removed = []
    for folder in (run, ckpt_dir):
        for path in sorted(folder.iterdir()):
            stray = folder == ckpt_dir and path.name not in named and not path.name.startswith(".")
            if path.is_file() and (stray or (path.name.startswith(".") and path.name.endswith(".tmp"))):
                path.unlink()
                removed.append(path)
    return removed


def read_learning_curve(path: Path) -> list[dict[str, Any]]:
    """The rows of a learning curve (steps as int, climb as float); [] when there is none."""
    if not path.is_file():
        return []
    with path.open(newline="") as fh:
        rows = list(csv.DictReader(fh))
    try:
        for row in rows:
            row["step"] = int(float(row["step"]))
            row["climb_mean_mps"] = float(row["climb_mean_mps"])
    except (KeyError, TypeError, ValueError) as exc:
        raise ConfigError(f"resume: {path} has a damaged row ({exc}); delete the bad rows") from None
    return rows


def trim_learning_curve(path: Path, step: int) -> tuple[list[dict[str, Any]], int]:
    """Keep the rows at or before ``step``; returns (kept rows, number dropped)."""
    rows = read_learning_curve(path)
    kept = [r for r in rows if r["step"] <= step]
    if len(kept) < len(rows):

        def write(p: Path) -> None:
            with p.open("w", newline="") as fh:
                w = csv.DictWriter(fh, fieldnames=LEARNING_CURVE_FIELDS, extrasaction="ignore")
                w.writeheader()
                w.writerows(kept)

        write_atomic(path, write)
    return kept, len(rows) - len(kept)


def restore_best(run: Path, ckpt_dir: Path, state: dict[str, Any], kept: list[dict[str, Any]]) -> str | None:
    """Make best_model.zip/.json the best at or before the checkpoint; returns a note or None."""
    best_zip, best_json = run / BEST_NAME, run / "best_model.json"
    step = int(state["num_timesteps"])
    if "best_model" in state:  # the checkpoint kept its own copy of the best so far
        if state["best_model"] is None:
            _remove(best_zip, best_json)
            return None
        write_atomic(best_zip, lambda p: shutil.copyfile(ckpt_dir / state["best_model"], p))
        write_atomic(best_json, lambda p: p.write_text(json.dumps(state["best"], indent=2)))
        return None
    try:  # a checkpoint from before that copy was kept
        best_step = int(json.loads(best_json.read_text())["step"]) if best_json.is_file() else None
    except (OSError, ValueError, KeyError, TypeError):
        best_step = step + 1  # unreadable: treat as lost
    if best_step is None or best_step <= step:
        return None
    top = max(kept, key=lambda r: r["climb_mean_mps"], default=None)
    if top is not None and top["step"] == step:  # the checkpoint's own policy is the best kept
        write_atomic(best_zip, lambda p: shutil.copyfile(ckpt_dir / state["model"], p))
        write_atomic(best_json, lambda p: p.write_text(json.dumps(_row_json(top), indent=2)))
        return f"best_model.zip: reset to the checkpoint's policy (step {step})"
    _remove(best_zip, best_json)
    return (
        f"best_model.zip came from step {best_step}, after the checkpoint (step {step}), and the best "
        "before it was not kept: removed; the resumed run's monitor chooses a new one"
    )


def _row_json(row: dict[str, Any]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for k, v in row.items():
        try:
            out[k] = int(v) if k in ("step", "stage", "episodes") else float(v)
        except (TypeError, ValueError):
            out[k] = v
    return out


def _remove(*paths: Path) -> None:
    for p in paths:
        if p.is_file():
            p.unlink()
