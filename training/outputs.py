"""Where commands write: one ``--out`` convention, never the source tree by default.

Every command that writes results takes ``--out FOLDER``; without it the folder is
``runs/COMMAND/NAME`` (:func:`default_out`), NAME made from the agent
(:func:`thermalsoar.training.policies.agent_world.agent_name`) and what the command was asked, so
evaluating a shipped agent never rewrites ``training/agents/NAME/``, two models of one
folder (``model.zip``, ``best_model.zip``) get two folders, and an experiment's committed
results in ``training/experiments/`` change only when ``--out`` names them.

A folder written again is first cleared of the files the same command wrote there
before (:func:`clear_outputs`, by the command's own file patterns), so a figure of an
earlier run (another set of winds, a plant no longer flown) never sits beside the new
tables. Files the command does not write are left alone.
"""

from __future__ import annotations

import re
from collections.abc import Iterable
from pathlib import Path

#: the folder every command's default output goes under (ignored by git)
RUNS = Path("runs")


def safe_name(text: str) -> str:
    """A name usable as one path component: letters, digits, '.', '_' and '-' only."""
    cleaned = re.sub(r"[^A-Za-z0-9._-]+", "_", str(text)).strip("._")
    return cleaned or "unnamed"


def default_out(command: str, *parts: str) -> Path:
    """``runs/COMMAND/PART1-PART2...`` (empty parts left out)."""
    name = "-".join(safe_name(p) for p in parts if p)
    return RUNS / command / name if name else RUNS / command


def clear_outputs(folder: Path, patterns: Iterable[str]) -> list[Path]:
    """Remove the files in ``folder`` (not below it) matching ``patterns`` (globs of the
    names a command writes); returns what was removed. A missing folder is nothing to clear."""
    folder = Path(folder)
    if not folder.is_dir():
        return []
    removed = []
    for pattern in patterns:
        for path in sorted(folder.glob(pattern)):
            if path.is_file() and path.parent == folder:
                path.unlink()
                removed.append(path)
    return removed


def wind_tag(wind_mps: float) -> str:
    """A wind speed in file names and table keys: one decimal ("3.0") where that is exact,
    else up to three ("3.04"), so two winds the commands tell apart never share a name."""
    u = float(wind_mps)
    if abs(u * 10.0 - round(u * 10.0)) < 1e-9:
        return f"{u:.1f}"
    return f"{u:.3f}".rstrip("0")
