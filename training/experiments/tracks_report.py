"""The tracks experiment's report: results.json, results.csv (one row per segment), the
figures (:mod:`.plots`) and README.md with the paper's claims beside the measured figures."""

from __future__ import annotations

import csv
import json
from pathlib import Path
from typing import Any

from thermalsoar.training.experiments import track_segments as ts
from thermalsoar.training.experiments.job import finite
from thermalsoar.training.experiments.registry import Experiment, shown_path
from thermalsoar.training.experiments.report_readme import HELD


def aggregate(
    experiment: Experiment, agent: dict[str, Any], reference: dict[str, Any], meta: dict[str, Any]
) -> dict[str, Any]:
    results = {
        "experiment": experiment.name,
        "title": experiment.title,
        "figure": experiment.figure,
        "summary": experiment.summary,
        "notes": list(experiment.notes),
        "model": agent["model"],
        **meta,
        "agent": agent,
        "reference": reference,
    }
    verdicts = []
    for claim in experiment.claims:
        v = claim.check(results)
        verdicts.append({"paper": claim.paper, "test": claim.test, "held": v.held, "measured": v.measured})
    return finite({**results, "claims": verdicts})


def _cell(side: dict[str, Any], key: str) -> str:
    s = side["stats"][key]
    if s["mean"] is None:
        return "n/a"
    spread = "" if s["std"] is None else f" ± {s['std']:.2f}"
    return f"{s['mean']:.2f}{spread}" + (f" ({s['n']})" if side["source"] != "paper" else " (paper)")


def _peak(value: float | None) -> str:
    return "n/a" if value is None else f"{value:+.0f} deg"


def readme(r: dict[str, Any], figures: list[Path]) -> str:
    agent, ref = r["agent"], r["reference"]
    paper = ref["source"] == "paper"
    command = f"thermalsoar experiment {r['experiment']} --episodes {r['episodes']}"
    if r.get("plant") == "jsbsim":  # its own output folder, NAME-jsbsim/
        command += " --plant jsbsim"
    if r["model"] != r["default_model"]:
        command += f" --model {r['model']}"
    lines = [
        f"# Experiment `{r['experiment']}`: {r['title']} (paper: {r['figure']})",
        "",
        r["summary"],
        "",
        "Reproduce (finished jobs are reused):",
        "",
        f"    {command}" + ("" if paper else " --igc LOGS"),
        "",
    ]
    if paper:
        lines.append(
            "**No flight logs were given (`--igc`): the agent is compared with the vulture figures the paper "
            f"states in its text** ({ref['citation']}). The text gives no values for V, v_z or sigma (only Fig. 9's "
            "bars), so those comparisons are not measured; `--igc FILES_OR_FOLDER` compares with recorded flights."
        )
    else:
        lines.append(
            f"Reference: {len(ref['segments'])} thermalling segments of >= {ts.MIN_SEGMENT_S:g} s from "
            f"{len(ref['files'])} IGC log(s) (listed below; LOGS above); left out: {ref['windy']} in wind above "
            f"{ts.MAX_WIND_MPS:g} m/s, {ref['unresolved']} with fixes too far apart for radius and bank, "
            f"{len(ref['skipped'])} file(s) skipped. The reference is whatever flew these logs: where the claims "
            "below say 'vultures', read these flights."
        )
    terms = ", ".join(f"{k} {n}" for k, n in sorted(agent["terminations"].items()))
    lines += [
        "",
        f"Agent: `{r['model']}`, {len(agent['episodes'])} seeded episodes (u = "
        f"{', '.join(f'{u:g}' for u in r['winds'])} m/s; {terms}); {len(agent['segments'])} thermalling "
        f"segments of >= {ts.MIN_SEGMENT_S:g} s in {agent['episodes_with_segments']} of them. Ran on "
        f"{r['workers']} slot(s) ({r['backend']}); this command took {r['command_wall_s']:.0f} s.",
    ]
    if r.get("failed"):
        lines += ["", f"**Failed jobs** (rerun the command to retry): {', '.join(r['failed'])}"]
    lines += ["", "## The paper's claims", "", "| paper | tested here | measured | held |", "|---|---|---|---|"]
    lines += [f"| {c['paper']} | {c['test']} | {c['measured']} | {HELD[c['held']]} |" for c in r["claims"]]
    lines += [
        "",
        "## Per segment: mean ± std (segments)",
        "",
        f"| figure | reference ({'paper' if paper else 'IGC'}) | agent |",
        "|---|---|---|",
    ]
    lines += [f"| {label} | {_cell(ref, key)} | {_cell(agent, key)} |" for key, label in ts.STATS]
    lines += [
        f"| theta peak, ground velocity (the paper's) | {_peak(ref.get('theta_peak_deg'))} | "
        f"{_peak(agent['theta_peak_deg'])} |",
        f"| theta peak, drift removed | {_peak(ref.get('theta_air_peak_deg'))} | "
        f"{_peak(agent['theta_air_peak_deg'])} |",
    ]
    if figures:
        lines += ["", "## Figures", ""] + [f"![{p.stem}]({p.name})" for p in figures]
    if not paper:
        lines += ["", "## Reference logs", "", "| file | fix interval (s) | segments | unresolved | windy |"]
        lines += ["|---|---|---|---|---|"]
        lines += [
            f"| {f['file']} | {f['fix_interval_s']:g} | {f['segments']} | {f['unresolved']} | {f['windy']} |"
            for f in ref["files"]
        ]
        lines += [f"| {s['file']} | skipped: {s['why']} | | | |" for s in ref["skipped"]]
    lines += ["", "## Notes", ""] + [f"- {n}" for n in r["notes"]]
    lines += [
        "",
        "## Files",
        "",
        "- `results.json`: everything above, every segment and episode, the theta histograms (10 deg bins)",
        "- `results.csv`: one row per thermalling segment, agent and reference",
        "- `runs/agent/chunk_K/result.json`: the agent's jobs (reused by a rerun with the same model, winds and seeds)",
        "",
    ]
    return "\n".join(lines)


def write(
    experiment: Experiment, out: Path, agent: dict[str, Any], reference: dict[str, Any], meta: dict[str, Any]
) -> dict[str, Any]:
    """Write every report file into ``out``; returns the results."""
    # lazy: loads matplotlib, which importing this module does not need
    from thermalsoar.training.experiments import plots, registry

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    default = registry.jsbsim_model(experiment) if meta.get("plant") == "jsbsim" else experiment.model
    results = aggregate(experiment, agent, reference, {**meta, "default_model": shown_path(default)})
    (out / "results.json").write_text(json.dumps(results, indent=1, allow_nan=False))
    with (out / "results.csv").open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=ts.SEGMENT_FIELDS)
        w.writeheader()
        for row in [*reference["segments"], *agent["segments"]]:
            w.writerow({k: row.get(k) for k in ts.SEGMENT_FIELDS})
    figures = [plots.FIGURES[name](results, {}, out / f"{name}.png") for name in experiment.figures]
    (out / "README.md").write_text(readme(results, [p for p in figures if p is not None]))
    return results
