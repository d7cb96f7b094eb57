"""A shipped agent's README tables are rewritten from the results of the commands it states."""

from __future__ import annotations

from typing import Any

import pytest

from thermalsoar.training.evaluation.agent_tables import (
    Section,
    find_sections,
    markdown_table,
    refresh_readme,
    retarget,
)

README = """# Shipped agent: demo

Prose that stays.

## Agent, 2 seeded episodes per wind speed

v_base = -0.755 m/s, v_opt = +0.728 m/s. Reproduce: `thermalsoar evaluate m.zip --out runs/demo/evaluation`

| u (m/s) | climb mean (m/s) | climb std | eta mean | time in thermal | bank std (deg) | terminations |
|---|---|---|---|---|---|---|
| 3 | +0.810 | 2.998 | +1.055 | 0.28 | 6.9 | diverged 2, time_limit 8 |

## The same policy elsewhere, a short table

Reproduce: `thermalsoar evaluate demo/model.zip --env dynamics="paper" --out runs/demo/evaluation_on_pointmass-paper`

| u (m/s) | climb mean (m/s) | eta mean | time in thermal | terminations |
|---|---|---|---|---|
| 3 | +0.100 | +0.500 | 0.50 | time_limit 2 |

## Wind check

Reproduce: `thermalsoar evaluate training/agents/demo/model.zip --wind-check --out runs/agents/demo/wind_check`

```
old block
```
## Verdict

A hand-written eta +1.055 stays as it is.
"""


def _result(climb: float, eta: float, terminations: dict[str, int]) -> dict[str, Any]:
    row = {
        "wind_mps": 3.0,
        "climb_mean_mps": climb,
        "climb_std_mps": 0.25,
        "eta_mean": eta,
        "time_in_thermal_mean": 0.9,
        "bank_std_deg": 4.0,
        "terminations": terminations,
    }
    return {"table": [row], "bounds": {"v_base_mps": -0.8, "v_opt_mps": 0.75}, "wind_check": {"n": 7}}


def test_sections_are_found_with_their_commands_and_bodies():
    lines = README.split("\n")
    found = find_sections(lines)
    assert [s.kind for s in found] == ["table", "table", "block"]
    assert found[0].title == "Agent, 2 seeded episodes per wind speed"
    assert found[1].command.endswith("--out runs/demo/evaluation_on_pointmass-paper")
    start, end = found[0].body
    assert lines[start].startswith("| u (m/s)") and end - start == 3
    start, end = found[2].body
    assert lines[start] == "```" and lines[end - 1] == "```"


def test_retarget_points_out_into_the_agent_folder_and_keeps_quoting_semantics():
    args = retarget(
        'thermalsoar evaluate m.zip --env dynamics="paper" --out runs/agents/demo/evaluation_on_x',
        "training/agents/demo",
    )
    assert args == ["evaluate", "m.zip", "--env", "dynamics=paper", "--out", "training/agents/demo/evaluation_on_x"]
    assert retarget("thermalsoar evaluate m.zip", "A")[-2:] == ["--out", "A/evaluation"]


def test_refresh_rewrites_tables_bounds_and_blocks_and_nothing_else():
    flown: list[Section] = []

    def run(section: Section) -> dict[str, Any]:
        flown.append(section)
        return _result(-0.35, 0.3, {"diverged": 2, "time_limit": 8})

    text, changes = refresh_readme(README, run, block=lambda r: f"new block {r['wind_check']['n']}\nsecond line")
    assert len(flown) == 3 and len(changes) == 3
    assert "| 3 | -0.350 | 0.250 | +0.300 | 0.90 | 4.0 | diverged 2, time_limit 8 |" in text
    # the short table keeps its own columns
    assert "| 3 | -0.350 | +0.300 | 0.90 | diverged 2, time_limit 8 |" in text
    assert "v_base = -0.800 m/s, v_opt = +0.750 m/s. Reproduce: `thermalsoar evaluate" in text
    assert "```\nnew block 7\nsecond line\n```\n## Verdict" in text
    assert "old block" not in text and "+1.055 | 0.28" not in text
    # prose, including a number a verdict quotes, is the author's to reread
    assert "A hand-written eta +1.055 stays as it is." in text and "Prose that stays." in text
    # a second refresh with the same results changes nothing
    again, changes = refresh_readme(text, run, block=lambda r: f"new block {r['wind_check']['n']}\nsecond line")
    assert again == text and changes == []


def test_blocks_are_kept_without_a_formatter_and_unknown_columns_are_named():
    text, changes = refresh_readme(README, lambda s: _result(0.5, 0.9, {"time_limit": 10}))
    assert "old block" in text and len(changes) == 2
    with pytest.raises(KeyError, match="unknown table column"):
        markdown_table(_result(0.5, 0.9, {}), ["u (m/s)", "altitude"])
