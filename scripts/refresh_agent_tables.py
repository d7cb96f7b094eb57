"""Measure a shipped agent's tables again, by the commands its README states.

    python scripts/refresh_agent_tables.py training/agents/pointmass_paper [more agents]
    python scripts/refresh_agent_tables.py --all --skip-plant jsbsim

Every README section that says ``Reproduce: `thermalsoar evaluate ...``` is flown again
with exactly that command, its ``--out`` pointed at the agent's own folder (so the figures
and evaluation.json beside the table are the ones that made it), and its table and bounds
line rewritten from the result (thermalsoar.training.evaluation.agent_tables). Run it after a change
that moves the figures (a scoring rule, the simulator), then reread each README's prose:
the script prints what changed, section by section, and stamps the README with the version
that measured it.
"""

from __future__ import annotations

import argparse
import json
import shutil
import subprocess
import sys
import time
from importlib.metadata import version
from pathlib import Path
from typing import Any

from thermalsoar.training.evaluation.agent_tables import Section, refresh_readme, retarget
from thermalsoar.training.evaluation.wind_check import format_table as format_check

AGENTS = Path("training/agents")
STAMP = "_Tables measured with thermalsoar "


def _stamp(text: str, when: str) -> str:
    """``text`` with its measuring version line (after the title) written or replaced."""
    line = (
        f"{STAMP}{version('thermalsoar')} ({when}) by `scripts/refresh_agent_tables.py`: an episode that "
        "ends early scores as the aircraft lost (its start height lost over the episode)._"
    )
    body = [x for x in text.split("\n") if not x.startswith(STAMP)]
    head, rest = (body[:1], body[1:]) if body and body[0].startswith("# ") else ([], body)
    while rest and not rest[0].strip():
        rest.pop(0)
    return "\n".join([*head, *([""] if head else []), line, "", *rest])


def refresh(agent: Path, skip_plants: set[str], workers: int, dry_run: bool) -> list[str]:
    """Refresh one agent's README; returns the changes (or, with ``dry_run``, the commands)."""
    readme = agent / "README.md"
    exe = shutil.which("thermalsoar") or sys.exit("thermalsoar is not on PATH: run scripts/setup.sh first")
    planned: list[str] = []
    ran: list[str] = []

    def run(section: Section) -> dict[str, Any]:
        args = retarget(section.command, agent.as_posix())
        plant = args[args.index("--plant") + 1] if "--plant" in args else None
        skipped = plant in skip_plants or (plant is None and _own_plant(agent) in skip_plants)
        out = Path(args[args.index("--out") + 1])
        if dry_run or skipped:
            planned.append(("skip: " if skipped else "") + "thermalsoar " + " ".join(args))
            if (out / "evaluation.json").exists():
                return json.loads((out / "evaluation.json").read_text())
            raise SystemExit(f"{out}/evaluation.json is missing: cannot keep the table of {section.title!r}")
        if "--workers" not in args:
            args += ["--workers", str(workers)]
        start = time.monotonic()
        print(f"[{agent.name}] {section.title}: thermalsoar {' '.join(args)}", flush=True)
        subprocess.run([exe, *args], check=True, stdout=subprocess.DEVNULL)
        ran.append(section.title)
        print(f"[{agent.name}]   done in {time.monotonic() - start:.0f} s", flush=True)
        return json.loads((out / "evaluation.json").read_text())

    def block(result: dict[str, Any]) -> str:
        return format_check(result["wind_check"])

    text, changes = refresh_readme(readme.read_text(), run, block)
    if dry_run:
        return planned
    if ran:  # something was measured now
        text = _stamp(text, time.strftime("%Y-%m-%d"))
    readme.write_text(text)
    return planned + changes


def _own_plant(agent: Path) -> str:
    """The plant the agent was trained on (its config.yaml's ``plant``, default pointmass)."""
    from thermalsoar.training.config import load_config

    return load_config(agent / "config.yaml").env_options().get("plant", "pointmass")


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("agents", nargs="*", type=Path, help="agent folders (training/agents/NAME)")
    p.add_argument("--all", action="store_true", help="every folder under training/agents")
    p.add_argument(
        "--skip-plant",
        action="append",
        default=[],
        choices=("jsbsim", "pointmass"),
        help="keep the tables flown on this plant as they are (repeatable)",
    )
    p.add_argument("--workers", type=int, default=1, help="evaluation processes per command (default 1)")
    p.add_argument("--dry-run", action="store_true", help="print the commands and change nothing")
    args = p.parse_args()
    agents = sorted(d for d in AGENTS.iterdir() if (d / "README.md").exists()) if args.all else args.agents
    if not agents:
        p.error("name agent folders or pass --all")
    for agent in agents:
        if not (agent / "README.md").is_file():
            p.error(f"{agent} has no README.md: not a shipped agent folder")
        for line in refresh(agent, set(args.skip_plant), args.workers, args.dry_run):
            print(f"[{agent.name}] {line}", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
