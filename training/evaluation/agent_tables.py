"""The tables of a shipped agent's README, written from evaluation results and refreshed in place.

A shipped agent's README (``training/agents/NAME/README.md``) is a list of sections, each
naming the command that made it (``Reproduce: `thermalsoar evaluate ...```) and holding its
table (or, for the wind check, a printed block). When the scoring or the simulator changes,
the tables must be measured again, and by exactly the commands the README states, or the
README stops being a record. :func:`refresh_readme` finds every such section, has a caller
run its command (with ``--out`` pointed into the agent's folder instead of ``runs/``), and
rewrites the section's bounds line and table from the result, keeping the table's columns;
prose outside the tables is left alone (a hand-written verdict that quotes a number must be
reread by its author: :func:`refresh_readme` returns what changed).

Used by ``scripts/train_package_agent.py`` (writing a new README) and
``scripts/refresh_agent_tables.py`` (refreshing the shipped ones).
"""

from __future__ import annotations

import re
import shlex
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

#: the columns a table can have: header text -> cell of one row of ``result["table"]``
COLUMNS: dict[str, Callable[[dict[str, Any]], str]] = {
    "u (m/s)": lambda r: f"{r['wind_mps']:g}",
    "climb mean (m/s)": lambda r: f"{r['climb_mean_mps']:+.3f}",
    "climb std": lambda r: f"{r['climb_std_mps']:.3f}",
    "eta mean": lambda r: f"{r['eta_mean']:+.3f}",
    "time in thermal": lambda r: f"{r['time_in_thermal_mean']:.2f}",
    "bank std (deg)": lambda r: f"{r['bank_std_deg']:.1f}",
    "terminations": lambda r: ", ".join(f"{k} {v}" for k, v in sorted(r["terminations"].items())),
}

#: the columns of a new agent's tables
DEFAULT_COLUMNS = (
    "u (m/s)",
    "climb mean (m/s)",
    "climb std",
    "eta mean",
    "time in thermal",
    "bank std (deg)",
    "terminations",
)

_REPRODUCE = re.compile(r"Reproduce: `(thermalsoar evaluate [^`]+)`")
_BOUNDS = re.compile(r"^v_base = [+-]?[0-9.]+ m/s, v_opt = [+-]?[0-9.]+ m/s\. ")


def markdown_table(result: dict[str, Any], columns: Sequence[str] = DEFAULT_COLUMNS) -> list[str]:
    """The lines of a markdown table of ``result["table"]`` (an evaluation's rows, one per u)
    with ``columns`` (keys of :data:`COLUMNS`); a KeyError names an unknown column."""
    unknown = [c for c in columns if c not in COLUMNS]
    if unknown:
        raise KeyError(f"unknown table column(s) {unknown}; known: {list(COLUMNS)}")
    lines = ["| " + " | ".join(columns) + " |", "|" + "---|" * len(columns)]
    for row in result["table"]:
        lines.append("| " + " | ".join(COLUMNS[c](row) for c in columns) + " |")
    return lines


def bounds_text(result: dict[str, Any]) -> str:
    """``v_base = ... m/s, v_opt = ... m/s. `` for a section's first line."""
    b = result["bounds"]
    return f"v_base = {b['v_base_mps']:+.3f} m/s, v_opt = {b['v_opt_mps']:+.3f} m/s. "


@dataclass(frozen=True)
class Section:
    """One refreshable section: its title, its command (as written) and where its table is."""

    title: str
    command: str
    #: index of the Reproduce line, and the [start, end) lines of its table or block
    reproduce_line: int
    body: tuple[int, int]
    #: "table" (a markdown table) or "block" (a ``` block: the wind check's printed table)
    kind: str


def find_sections(lines: Sequence[str]) -> list[Section]:
    """The sections of a README that name a ``thermalsoar evaluate`` command and hold its
    table or block right after it (blank lines between allowed)."""
    sections: list[Section] = []
    title = ""
    for i, line in enumerate(lines):
        if line.startswith("## "):
            title = line[3:].strip()
        match = _REPRODUCE.search(line)
        if match is None:
            continue
        j = i + 1
        while j < len(lines) and not lines[j].strip():
            j += 1
        if j < len(lines) and lines[j].startswith("|"):
            end = j
            while end < len(lines) and lines[end].startswith("|"):
                end += 1
            sections.append(Section(title, match.group(1), i, (j, end), "table"))
        elif j < len(lines) and lines[j].startswith("```"):
            end = j + 1
            while end < len(lines) and not lines[end].startswith("```"):
                end += 1
            sections.append(Section(title, match.group(1), i, (j, end + 1), "block"))
    return sections


def retarget(command: str, folder: str) -> list[str]:
    """``command``'s arguments (after ``thermalsoar``) with its ``--out`` replaced by
    ``folder``/(the last part of its own --out), or ``--out folder/evaluation`` added."""
    args = shlex.split(command)[1:]
    if "--out" in args:
        k = args.index("--out")
        name = args[k + 1].rstrip("/").split("/")[-1]
        args[k + 1] = f"{folder}/{name}"
    else:
        args += ["--out", f"{folder}/evaluation"]
    return args


def refresh_readme(
    text: str, run: Callable[[Section], dict[str, Any]], block: Callable[[dict[str, Any]], str] | None = None
) -> tuple[str, list[str]]:
    """``text`` with every section's bounds line and table (or block) rewritten from
    ``run(section)`` (the evaluation result its command gives), and a line per section
    saying what changed. ``block`` formats a ``` block's result (the wind check's table);
    without it blocks are left as they are."""
    lines = text.split("\n")
    changes: list[str] = []
    # from the last section up, so that earlier indices stay valid
    for s in reversed(find_sections(lines)):
        if s.kind == "block" and block is None:
            continue
        result = run(s)
        start, end = s.body
        if s.kind == "table":
            header = [c.strip() for c in lines[start].strip().strip("|").split("|")]
            new = markdown_table(result, header)
        else:
            new = ["```", *block(result).rstrip("\n").split("\n"), "```"] if block is not None else lines[start:end]
        if new != lines[start:end]:
            old = lines[start:end]
            differ = sum(a != b for a, b in zip(new, old, strict=False)) + abs(len(new) - len(old))
            changes.append(f"{s.title}: {differ} of {len(new)} line(s) changed")
        lines[start:end] = new
        reproduce = lines[s.reproduce_line]
        if _BOUNDS.match(reproduce) and "bounds" in result:
            lines[s.reproduce_line] = _BOUNDS.sub(bounds_text(result), reproduce)
    changes.reverse()
    return "\n".join(lines), changes
