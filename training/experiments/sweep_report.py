"""A sweep's report: the trials ranked (results.json, results.csv), the metric against each
hyperparameter (sweep.png), README.md with the best config, and the best trial's config
(best.yaml, unsized: the full curriculum) and final policy (best.onnx).

Everything is recomputed from the trials' ``result.json`` files, so the report always
covers every trial of the sweep finished so far. The ranking is here too (:data:`METRICS`,
:func:`scores`, :func:`ranking`); :mod:`.sweep` logs each trial's score with it.
"""

from __future__ import annotations

import csv
import json
import math
import shutil
from pathlib import Path
from typing import TYPE_CHECKING, Any

import yaml

from thermalsoar.training.config import from_dict
from thermalsoar.training.experiments import space as sp
from thermalsoar.training.experiments.job import finite
from thermalsoar.training.experiments.registry import shown_path

if TYPE_CHECKING:
    from thermalsoar.training.experiments.sweep import Sweep

#: what a trial is ranked by (higher is better), from its evaluation
METRICS = {
    "eta": "soaring efficiency eta",
    "climb": "climb rate (m/s)",
    "in_thermal": "time within 80 m (fraction)",
    "length": "episode length / episode duration",
}


# -- scores ----------------------------------------------------------------------------------------
def scores(result: dict[str, Any]) -> dict[str, float | None]:
    """A trial's figures over its evaluation winds (each metric's mean over the winds)."""
    table = result["evaluation"]["table"]

    def mean(key: str) -> float | None:
        xs = [r.get(key) for r in table]
        xs = [x for x in xs if isinstance(x, (int, float)) and math.isfinite(x)]
        return sum(xs) / len(xs) if xs else None

    episodes = result["evaluation"]["episodes"]
    length = [r["duration_s"] / result["episode_s"] for r in episodes if r.get("duration_s") is not None]
    return {
        "eta": mean("eta_mean"),
        "climb": mean("climb_mean_mps"),
        "in_thermal": mean("time_in_thermal_mean"),
        "length": sum(length) / len(length) if length else None,
    }


def ranking(s: Sweep, results: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """One row per finished trial of this sweep, best first (trials without a score last)."""
    by_name = {r["variant"]: r for r in results}
    rows = []
    for t in s.trials:
        r = by_name.get(t["name"])
        if r is None:
            continue
        training = r.get("training") or {}
        rows.append(
            {
                "trial": t["name"],
                "params": t["params"],
                **scores(r),
                "per_wind": [
                    {"wind_mps": w["wind_mps"], "eta": w.get("eta_mean"), "climb_mps": w.get("climb_mean_mps")}
                    for w in r["evaluation"]["table"]
                ],
                "simulated_s": training.get("simulated_s"),
                "train_wall_s": training.get("wall_s"),
                "budget_s": r.get("budget_s"),
                "episodes_per_wind": r["evaluation"].get("episodes_per_wind"),
            }
        )
    rows.sort(key=lambda row: (row[s.metric] is None, -(row[s.metric] or 0.0)))
    for rank, row in enumerate(rows, 1):
        row["rank"] = rank
    return rows


def shown_value(v: Any) -> str:
    """A trial's value as tables and logs show it."""
    if isinstance(v, float):
        return f"{v:.4g}"
    return json.dumps(v) if isinstance(v, (list, dict)) else str(v)


def figure(s: Sweep, rows: list[dict[str, Any]], path: Path) -> Path | None:
    """The metric against each hyperparameter, one panel each, the best trial marked."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    from matplotlib.ticker import NullFormatter

    scored = [r for r in rows if r[s.metric] is not None]
    if not scored:
        return None
    fig, axes = plt.subplots(1, len(s.space), figsize=(4.2 * len(s.space), 3.8), squeeze=False)
    y = np.array([r[s.metric] for r in scored], float)
    for ax, d in zip(axes[0], s.space):
        numbers = all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in d.values)
        if d.form == "choice" and not numbers:  # names or lists: one position each
            labels = [shown_value(v) for v in d.values]
            x = np.array([labels.index(shown_value(r["params"][d.key])) for r in scored], float)
            ax.set_xticks(range(len(labels)), labels, rotation=20 if len(labels) > 3 else 0)
            ax.set_xlim(-0.5, len(labels) - 0.5)
        else:
            x = np.array([r["params"][d.key] for r in scored], float)
            ticks = np.array(sorted(d.values), float) if d.form == "choice" else None
            if d.form == "loguniform" or (d.form == "choice" and ticks[0] > 0 and ticks[-1] / ticks[0] >= 20):
                ax.set_xscale("log")
                ax.xaxis.set_minor_formatter(NullFormatter())
                if ticks is None:
                    ticks = np.geomspace(*d.values, 4)
            if ticks is not None:
                ax.set_xticks(ticks, [f"{t:.2g}" for t in ticks])
            if d.form != "choice":  # the whole searched range, a little margin either side
                low, high = d.values
                pad = (high / low) ** 0.05 if d.form == "loguniform" else None
                ax.set_xlim(
                    *((low / pad, high * pad) if pad else (low - 0.05 * (high - low), high + 0.05 * (high - low)))
                )
        ax.scatter(x, y, color="C0", alpha=0.8)
        ax.scatter(x[:1], y[:1], color="C3", marker="*", s=160, zorder=3, label="best")
        ax.set_xlabel(d.key)
        ax.set_ylabel(METRICS[s.metric])
    axes[0][0].legend(fontsize=8)
    fig.suptitle(
        f"sweep {s.out.name}: {len(scored)} trial(s), {s.budget_s:g} s each, u = "
        f"{', '.join(f'{u:g}' for u in s.winds)} m/s"
    )
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def _readme(s: Sweep, rows: list[dict[str, Any]], meta: dict[str, Any], has_figure: bool, has_policy: bool) -> str:
    keys = [d.key for d in s.space]
    winds = " ".join(f"{u:g}" for u in s.winds)
    lines = [
        f"# Sweep `{s.out.name}`: {shown_path(s.config)}",
        "",
        f"{len(s.trials)} trial(s) ({'grid' if s.grid else f'random, seed {s.seed}'}), each trained for "
        f"{s.budget_s:g} s of wall-clock time and evaluated on {s.episodes} seeded episodes per wind speed at "
        f"u = {', '.join(f'{u:g}' for u in s.winds)} m/s; ranked by {METRICS[s.metric]} (mean over the winds). "
        f"Ran on {meta['workers']} slot(s) ({meta['backend']}); this command took {meta['command_wall_s']:.0f} s.",
        "",
        "Reproduce (resumes, skipping finished trials):",
        "",
        f"    thermalsoar sweep {shown_path(s.config)} --space {meta['space_file']} --trials {len(s.trials)} "
        f"--budget-s {s.budget_s:g} --episodes {s.episodes} --winds {winds} --metric {s.metric} --seed {s.seed}",
        "",
        "## Space",
        "",
        "| key | searched |",
        "|---|---|",
        *(f"| `{d.key}` | {d.describe()} |" for d in s.space),
    ]
    if meta["failed"]:
        lines += ["", f"**Failed trials** (rerun the command to retry): {', '.join(meta['failed'])}"]
    if rows and rows[0][s.metric] is not None:
        best = rows[0]
        lines += ["", "## Best trial", "", f"`{best['trial']}`: {s.metric} {best[s.metric]:+.3f}", ""]
        lines += [f"- `{k}`: {shown_value(best['params'][k])}" for k in keys]
        lines += ["", "Its whole config (unsized, the full curriculum) is `best.yaml`: `thermalsoar train best.yaml`."]
        if has_policy:
            lines[-1] += " Its final policy is `best.onnx`."
    lines += ["", "## Trials", ""]
    head = ["rank", "trial", *keys, "eta", "climb (m/s)", "within 80 m", "length", "simulated s"]
    lines += ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in rows:
        cells = [str(r["rank"]), f"`{r['trial']}`", *(shown_value(r["params"][k]) for k in keys)]
        cells += [shown_value(r[m]) if r[m] is not None else "n/a" for m in METRICS]
        cells.append(f"{r['simulated_s']:.3g}" if r["simulated_s"] else "n/a")
        lines.append("| " + " | ".join(cells) + " |")
    if len(rows) < len(s.trials):
        lines += ["", f"{len(s.trials) - len(rows)} trial(s) not finished yet."]
    if has_figure:
        lines += ["", "## Figure", "", "![sweep](sweep.png)"]
    lines += [
        "",
        "## Files",
        "",
        "- `results.json`, `results.csv`: the trials ranked, with their values and figures",
        "- `best.yaml`, `best.onnx`: the best trial's config and final policy",
        "- `runs/TRIAL/`: the trials' run folders (config.yaml sized to the budget, model.zip, policy.onnx, "
        "curve.csv, result.json); not kept in git",
        "",
        "Trials are Ray Tune trials (or local processes with `--address local`), as the experiments' jobs "
        "are; Tune's own trial logs are in `runs/tune/`. See `training/experiments/sweep.py` and `engine.py`.",
        "",
    ]
    return "\n".join(lines)


def write(s: Sweep, results: list[dict[str, Any]], meta: dict[str, Any]) -> dict[str, Any]:
    """Write every report file; returns the results (as in results.json)."""
    s.out.mkdir(parents=True, exist_ok=True)
    rows = ranking(s, results)
    best = rows[0] if rows and rows[0][s.metric] is not None else None
    data = finite(
        {
            "config": shown_path(s.config),
            "space": sp.as_mapping(s.space),
            "sampling": "grid" if s.grid else "random",
            "seed": s.seed,
            "metric": s.metric,
            "budget_s": s.budget_s,
            "episodes": s.episodes,
            "winds": s.winds,
            "trials_total": len(s.trials),
            **meta,
            "best": best,
            "trials": rows,
        }
    )
    (s.out / "results.json").write_text(json.dumps(data, indent=1, allow_nan=False))
    keys = [d.key for d in s.space]
    with (s.out / "results.csv").open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["rank", "trial", *keys, *METRICS, "simulated_s", "train_wall_s", "budget_s"])
        for r in rows:
            w.writerow(
                [r["rank"], r["trial"], *(shown_value(r["params"][k]) for k in keys)]
                + [r[m] for m in METRICS]
                + [r["simulated_s"], r["train_wall_s"], r["budget_s"]]
            )
    has_policy = False
    if best is not None:
        trial = next(t for t in s.trials if t["name"] == best["trial"])
        cfg = from_dict({**trial["config"], "name": f"{s.out.name}-best"})
        header = f"# the best trial ({best['trial']}, {s.metric} {best[s.metric]:+.3f}) of the sweep in this folder\n"
        (s.out / "best.yaml").write_text(header + yaml.safe_dump(cfg.to_dict(), sort_keys=False))
        policy = s.out / "runs" / best["trial"] / "policy.onnx"
        if policy.is_file():
            shutil.copyfile(policy, s.out / "best.onnx")
            has_policy = True
    has_figure = figure(s, rows, s.out / "sweep.png") is not None
    (s.out / "README.md").write_text(_readme(s, rows, meta, has_figure, has_policy))
    return data
