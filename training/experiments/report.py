"""An experiment's report from its finished jobs: results.json, results.csv, curves.csv,
the figures and README.md (the measured numbers beside the paper's claims).

Everything here is recomputed from the jobs' ``result.json`` files, so a report can be
redrawn at any time and always covers every job finished so far.
"""

from __future__ import annotations

import csv
import json
from collections import Counter
from pathlib import Path
from typing import Any

from thermalsoar.training.experiments import policies
from thermalsoar.training.experiments.claims import Measured
from thermalsoar.training.experiments.convergence import FIGURE_NAME as CONVERGENCE_FIGURE
from thermalsoar.training.experiments.convergence import by_wind, last_fifth_change
from thermalsoar.training.experiments.convergence import figure as convergence_figure
from thermalsoar.training.experiments.convergence import read as convergence_rows
from thermalsoar.training.experiments.curve import CURVE_FIELDS
from thermalsoar.training.experiments.job import finite
from thermalsoar.training.experiments.registry import Experiment, shown_path
from thermalsoar.training.experiments.report_readme import readme

TABLE_FIELDS = (
    "variant",
    "label",
    "params",
    "wind_mps",
    "seeds",
    "episodes",
    "eta_mean",
    "eta_se",
    "climb_mean_mps",
    "climb_se",
    "time_in_thermal_frac",
    "time_in_thermal_se",
    "length_frac",
    "length_se",
    "v_base_mps",
    "v_opt_mps",
    "terminations",
)
_COLUMNS = {"eta": "eta", "climb": "climb", "in_thermal": "time_in_thermal", "length": "length"}


def by_variant(experiment: Experiment, jobs: list[dict[str, Any]]) -> dict[str, list[dict[str, Any]]]:
    """Job results grouped by variant, in the experiment's order, seeds in order."""
    out: dict[str, list[dict[str, Any]]] = {}
    for v in experiment.variants:
        mine = sorted((j for j in jobs if j["variant"] == v.name), key=lambda j: j["seed"])
        if mine:
            out[v.name] = mine
    return out


def _row(m: Measured, name: str, u: float | None) -> dict[str, Any]:
    winds = None if u is None else [u]
    row: dict[str, Any] = {}
    for metric, col in _COLUMNS.items():
        e = m.value(name, metric, winds)
        key = {
            "eta": "eta_mean",
            "climb": "climb_mean_mps",
            "in_thermal": "time_in_thermal_frac",
            "length": "length_frac",
        }[metric]
        row[key], row[f"{col}_se"] = e.mean, e.se
        row["seeds"], row["episodes"] = e.seeds, e.episodes
    return row


def aggregate(experiment: Experiment, jobs: list[dict[str, Any]], meta: dict[str, Any]) -> dict[str, Any]:
    """The experiment's results: per variant and wind the seed-averaged figures with their
    standard errors (:mod:`.claims`), training figures per seed, and the claims' verdicts."""
    grouped = by_variant(experiment, jobs)
    m = Measured(grouped, {v.name: v.label for v in experiment.variants})
    variants = []
    for name, runs in grouped.items():
        v = experiment.variant(name)
        table = []
        for u in experiment.winds:
            row = {"wind_mps": u, **_row(m, name, u)}
            at_u = [r for j in runs for r in j["evaluation"]["episodes"] if r["wind_mps"] == u]
            row["terminations"] = dict(Counter(r["termination"] for r in at_u))
            bounds = runs[0]["evaluation"]["bounds"]
            row.update(v_base_mps=bounds["v_base_mps"], v_opt_mps=bounds["v_opt_mps"])
            table.append(row)
        training = []
        for j in runs:
            t = j.get("training")
            if t:
                wall = float(t.get("wall_s") or 0.0)
                training.append(
                    {
                        "seed": j["seed"],
                        "simulated_s": t["simulated_s"],
                        "wall_s": wall,
                        "sim_s_per_wall_s": t["simulated_s"] / wall if wall > 0 else None,
                        "budget_s": j.get("budget_s"),
                        "sim_s": j.get("sim_s"),
                    }
                )
        variants.append(
            {
                "name": name,
                "label": v.label,
                "params": dict(v.params),
                "overrides": dict(v.overrides),
                "eval_env": dict(v.eval_env),
                "seeds": [j["seed"] for j in runs],
                "overall": _row(m, name, None),
                "table": table,
                "training": training,
                "convergence": last_fifth_change(runs),
                # an experiment's own analysis (clusters): its summary rows, one per seed and row
                "analysis": [
                    {"seed": j["seed"], **row} for j in runs for row in (j.get("analysis") or {}).get("table", ())
                ],
            }
        )
    verdicts = []
    for claim in experiment.claims:
        verdict = claim.check(m)
        verdicts.append({"paper": claim.paper, "test": claim.test, "held": verdict.held, "measured": verdict.measured})
    return finite(
        {
            "experiment": experiment.name,
            "title": experiment.title,
            "figure": experiment.figure,
            "summary": experiment.summary,
            "notes": list(experiment.notes),
            "winds": list(experiment.winds),
            "model": shown_path(jobs[0]["model"]) if jobs and not experiment.trains else None,
            **meta,
            "variants": variants,
            "claims": verdicts,
        }
    )


def write_tables(results: dict[str, Any], grouped: dict[str, list[dict[str, Any]]], out: Path) -> list[Path]:
    paths = [out / "results.json", out / "results.csv", out / "curves.csv"]
    paths[0].write_text(json.dumps(results, indent=1, allow_nan=False))
    with paths[1].open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=TABLE_FIELDS)
        w.writeheader()
        for v in results["variants"]:
            params = ";".join(f"{k}={x}" for k, x in v["params"].items())
            for row in v["table"]:
                terms = ";".join(f"{k}:{n}" for k, n in sorted(row["terminations"].items()))
                w.writerow({**row, "variant": v["name"], "label": v["label"], "params": params, "terminations": terms})
    with paths[2].open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=("variant", "seed", *CURVE_FIELDS))
        w.writeheader()
        for name, runs in grouped.items():
            for j in runs:
                for row in j.get("curve") or ():
                    w.writerow({"variant": name, "seed": j["seed"], **row})
    return paths


def write(experiment: Experiment, jobs: list[dict[str, Any]], out: Path, meta: dict[str, Any]) -> dict[str, Any]:
    """Write every report file into ``out``; returns the aggregated results."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    placed = policies.place(jobs, out) if experiment.trains else []
    results = aggregate(experiment, jobs, {**meta, "policies": placed})
    flown = convergence_rows(out)
    if flown:  # the snapshots flown at every wind (--convergence): a figure and a table
        results["convergence_by_wind"] = finite(by_wind(flown))
    grouped = by_variant(experiment, jobs)
    write_tables(results, grouped, out)
    figures: list[Path] = []
    if grouped:
        # lazy: loads matplotlib, which importing this module does not need
        from thermalsoar.training.experiments import plots

        for name in experiment.figures:
            path = plots.FIGURES[name](results, grouped, out / f"{name}.png")
            if path is not None:
                figures.append(path)
        labels = {v["name"]: v["label"] for v in results["variants"]}
        title = f"{experiment.name}: eta of the saved policies at every wind"
        drawn = convergence_figure(flown, labels, out / CONVERGENCE_FIGURE, title)
        if drawn is not None:
            figures.append(drawn)
    (out / "README.md").write_text(readme(results, figures, out, experiment))
    ignore = out / ".gitignore"
    if not ignore.exists():  # run folders: keep the small files, not checkpoints, models or logs
        ignore.write_text("runs/**/checkpoints/\nruns/**/tb/\nruns/**/*.zip\nruns/**/.*.tmp\n")
    return results
