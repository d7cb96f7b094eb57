"""An experiment's README.md from its aggregated results (:func:`.report.aggregate`): the
paper's claims beside the measured numbers, the results per variant and wind, whether
training converged (at the curve's wind, and at every wind where the saved policies were
flown), the training figures, the final policies, the figures and the notes.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from thermalsoar.training.experiments.registry import Experiment, folder_name, shown_path

HELD = {True: "yes", False: "no", None: "not measured"}


def _fmt(x: Any, digits: int = 3) -> str:
    if x is None:
        return "n/a"
    return f"{x:+.{digits}f}" if isinstance(x, float) else str(x)


def _pm(mean: Any, se: Any) -> str:
    return "n/a" if mean is None else f"{mean:+.3f} ± {'n/a' if se is None else f'{se:.3f}'}"


def _by_wind(r: dict[str, Any]) -> list[str]:
    """The "Converged at every wind?" table, where the saved policies were flown there."""
    rows = r.get("convergence_by_wind") or []
    if not rows:
        return []
    labels = {v["name"]: v["label"] for v in r["variants"]}
    lines = [
        "",
        "### Converged at every wind?",
        "",
        "The policies saved along each run (`--snapshots`) flown at every wind (`--convergence`, "
        "convergence.csv): the same test per wind, and the last policy's eta (mean over seeds).",
        "",
        "| variant | u (m/s) | change in eta over the last fifth | flat | eta at the end |",
        "|---|---|---|---|---|",
    ]
    for c in rows:
        flat = {True: "yes", False: "no: still changing", None: "too few points"}[c["flat"]]
        lines.append(
            f"| {labels.get(c['variant'], c['variant'])} | {c['wind_mps']:g} | "
            f"{_pm(c['eta_change'], c['eta_change_se'])} | {flat} | {_fmt(c['final_eta'])} |"
        )
    return lines


def _analysis(r: dict[str, Any]) -> list[str]:
    """The README's table of an experiment's own analysis (the variants' ``analysis`` rows)."""
    rows = [{"variant": v["label"], **row} for v in r["variants"] for row in v.get("analysis") or ()]
    if not rows:
        return []
    keys = list(rows[0])
    lines = ["", "## Analysis", "", "| " + " | ".join(keys) + " |", "|" + "---|" * len(keys)]
    for row in rows:
        cells = ["n/a" if x is None else f"{x:.3f}" if isinstance(x, float) else str(x) for x in map(row.get, keys)]
        lines.append("| " + " | ".join(cells) + " |")
    return lines


def _policies(r: dict[str, Any], out: Path | None) -> list[str]:
    """The README's list of the final policies and how to re-check one."""
    placed = r.get("policies") or []
    if not placed:
        return []
    labels = {v["name"]: v["label"] for v in r["variants"]}
    lines = [
        "",
        "## Final policies",
        "",
        "The final policy of each trained job: its deterministic actor alone (no optimiser state, no replay "
        "buffer) as ONNX, with the env options and the observation/action specification in its metadata, its "
        "actions checked against the trained model's when exported.",
        "",
        "| variant | seed | policy |",
        "|---|---|---|",
    ]
    for p in placed:
        cell = f"[`{p['path']}`]({p['path']})" if p["path"] else "not on this machine (its run folder lacks it)"
        lines.append(f"| {labels.get(p['variant'], p['variant'])} | {p['seed']} | {cell} |")
    first = next((p for p in placed if p["path"]), None)
    if first is not None:
        where = first["path"]  # from this folder, or from the project's root when the folder is below it
        if out is not None and Path(out).resolve().is_relative_to(Path.cwd().resolve()):
            where = shown_path(Path(out) / first["path"])
        stem = Path(first["path"]).stem
        lines += [
            "",
            "Re-check a number without torch (the same seeded starts as above):",
            "",
            f"    thermalsoar evaluate {where} --wind-mps {' '.join(f'{u:g}' for u in r['winds'])} "
            f"--episodes {r['episodes']} --out runs/recheck-{stem}",
        ]
    return lines


def _folder(r: dict[str, Any]) -> str:
    """The folder name of a run's results (registry.folder_name of its settings)."""
    return folder_name(r["experiment"], r.get("plant") or "pointmass", r.get("scenario"), r.get("fly_on"))


def _other_agent(results: dict[str, Any], known: Experiment | None) -> bool:
    """Whether an evaluation-only run flew another agent than its experiment's default."""
    default = getattr(known, "model", None)
    model = results.get("model")
    return bool(model and default) and Path(str(model)).resolve() != Path(str(default)).resolve()


def _variants_flag(results: dict[str, Any], known: Experiment | None) -> str:
    """``--variants`` naming the variants run, when they are not all of the experiment's."""
    ran = [v["name"] for v in results.get("variants") or ()]
    if known is None or ran == [v.name for v in known.variants]:
        return ""
    return f" --variants {','.join(ran)}"


def budget_flags(results: dict[str, Any]) -> str:
    """The command-line flags of a run's training budget."""
    sim, wall = results.get("sim_s"), results.get("budget_s")
    flags = [f"--sim-s {sim:g}"] if isinstance(sim, (int, float)) else []
    if isinstance(wall, (int, float)):
        flags.append(f"--budget-s {wall:g}")
    return " ".join(flags)


def budget_text(results: dict[str, Any]) -> str:
    """A run's training budget per job, in words: simulated seconds (with any wall-clock
    cap), or wall-clock seconds."""
    sim, wall = results.get("sim_s"), results.get("budget_s")
    if isinstance(sim, (int, float)):
        cap = f" (wall-clock cap {wall:g} s)" if isinstance(wall, (int, float)) else ""
        return f"{sim:.3g} simulated s{cap}"
    return f"{wall:g} s (wall clock)" if isinstance(wall, (int, float)) else "n/a"


def readme(
    results: dict[str, Any], figures: list[Path], out: Path | None = None, known: Experiment | None = None
) -> str:
    """The README of an experiment's results; ``known``: the experiment as registered (its
    default agent and variants, which the reproducing command's flags differ from)."""
    r = results
    exp = r["experiment"]
    jsbsim = r.get("plant") == "jsbsim"
    scenario, fly_on = r.get("scenario"), r.get("fly_on")
    flags = budget_flags(r)
    if fly_on:
        flags = f"--fly-on {fly_on}" + (
            f" --policies-from {r['policies_from']}" if r.get("policies_from") else f" --model {r.get('model')}"
        )
    lines = [
        f"# Experiment `{exp}`: {r['title']} (paper: {r['figure']})",
        "",
        r["summary"],
        "",
        "Reproduce into a new folder (rerunning it resumes, skipping finished jobs; "
        f"`--out training/experiments/{_folder(r)}` would add to the committed results):",
        "",
        f"    thermalsoar experiment {exp} --seeds {r['seeds']} {flags} "
        f"--episodes {r['episodes']}"
        + _variants_flag(r, known)
        + (" --plant jsbsim" if jsbsim else "")
        + (f" --scenario {scenario}" if scenario else "")
        + f" --out runs/experiments/{_folder(r)}",
        "",
    ]
    trains = any(v["training"] for v in r["variants"])
    if trains:
        lines.append(f"Each variant: {r['seeds']} seed(s), {budget_text(r)} of training each; ")
    elif fly_on and r.get("policies_from"):
        lines.append(
            f"Each variant: the final policies of its {r['seeds']} seed(s) from `{r.get('policies_from')}` "
            f"(trained on the {r.get('plant') or 'pointmass'} plant"
            + (f" in the {scenario} scenario" if scenario else "")
            + f"), flown on the {fly_on} plant without retraining; "
        )
    else:
        lines.append(f"One trained agent, evaluated only: `{r.get('model')}`; ")
    lines[-1] += (
        f"evaluation {r['episodes']} seeded episodes per wind speed (the same starts for every "
        f"variant), u = {', '.join(f'{u:g}' for u in r['winds'])} m/s. Ran on {r['workers']} "
        f"slot(s) ({r['backend']}); this command took {r['command_wall_s']:.0f} s."
    )
    if r.get("failed"):
        lines += ["", f"**Failed jobs** (rerun the command to retry): {', '.join(r['failed'])}"]
    lines += ["", "## The paper's claims", "", "| paper | tested here | measured | held |", "|---|---|---|---|"]
    for c in r["claims"]:
        lines.append(f"| {c['paper']} | {c['test']} | {c['measured']} | {HELD[c['held']]} |")
    lines += [
        "",
        "Errors are standard errors over seeds (over episodes, paired, with one seed); "
        "'significantly' means by more than two of them.",
        "",
        "## Results",
        "",
        "| variant | u (m/s) | seeds | episodes | eta | climb (m/s) | time within 80 m | episode length / 200 s "
        "| terminations |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for v in r["variants"]:
        for row in v["table"]:
            terms = ", ".join(f"{k} {n}" for k, n in sorted(row["terminations"].items()))
            lines.append(
                f"| {v['label']} | {row['wind_mps']:g} | {row['seeds']} | {row['episodes']} | "
                f"{_pm(row['eta_mean'], row['eta_se'])} | {_pm(row['climb_mean_mps'], row['climb_se'])} | "
                f"{_pm(row['time_in_thermal_frac'], row['time_in_thermal_se'])} | "
                f"{_pm(row['length_frac'], row['length_se'])} | {terms} |"
            )
    if trains:
        lines += [
            "",
            "## Converged?",
            "",
            "The change in eta over the last fifth of training (a straight line fitted to each seed's "
            "learning curve at the curve's wind, mean ± s.e. over seeds; flat: within two standard errors "
            "of 0 or under 0.05):",
            "",
            "| variant | from step | change in eta | flat |",
            "|---|---|---|---|",
        ]
        for v in r["variants"]:
            c = v.get("convergence")
            if c:
                lines.append(
                    f"| {v['label']} | {c['from_step']:.3g} | {_pm(c['eta_change'], c['eta_change_se'])} | "
                    f"{'yes' if c['flat'] else 'no: still changing'} |"
                )
        lines += _by_wind(r)
        lines += [
            "",
            "## Training",
            "",
            "| variant | seed | simulated s | wall-clock s | simulated s per wall s |",
            "|---|---|---|---|---|",
        ]
        for v in r["variants"]:
            for t in v["training"]:
                rate = "n/a" if t["sim_s_per_wall_s"] is None else f"{t['sim_s_per_wall_s']:.0f}"
                lines.append(f"| {v['label']} | {t['seed']} | {t['simulated_s']:.3g} | {t['wall_s']:.0f} | {rate} |")
    lines += _analysis(r)
    lines += _policies(r, out)
    if figures:
        lines += ["", "## Figures", ""] + [f"![{p.stem}]({p.name})" for p in figures]
    notes = list(r["notes"])
    if not trains and r.get("plant") != "jsbsim" and _other_agent(r, known):
        notes.insert(
            0,
            f"The agent evaluated here is `{r.get('model')}` (`--model`), not the experiment's default; "
            "where the notes below name an agent, they describe the default run.",
        )
    if r.get("plant") == "jsbsim" and trains:
        notes.insert(
            0,
            "Run with --plant jsbsim: every variant trained and flew on the JSBSim glider (registry.on_jsbsim: "
            "the variants' reward terms, observation, actions, curriculum and start kept; the learner is "
            "jsbsim_ppo.yaml's PPO with 8 FDMs in one process, AoA commands within +-20 deg); the notes "
            "below describe the point-mass run, where they name the plant or the learner.",
        )
    elif r.get("plant") == "jsbsim":
        notes.insert(
            0,
            f"Run with --plant jsbsim: the agent is `{r.get('model')}` on the JSBSim plant, whatever agent "
            "the notes below name for the default run.",
        )
    if r.get("fly_on"):
        notes.insert(
            0,
            f"Run with --fly-on {r['fly_on']}: nothing was trained here; every number is a flight on the "
            f"{r['fly_on']} plant"
            + (f", in the same {r['scenario']} scenario," if r.get("scenario") else "")
            + f" of a policy trained on the {r.get('plant') or 'pointmass'} plant "
            f"(`{r.get('policies_from') or r.get('model')}`), with its sensors and actions as trained; the notes "
            "below describe the training run.",
        )
    lines += ["", "## Notes", ""] + [f"- {n}" for n in notes]
    lines += [
        "",
        "## Files",
        "",
        "- `results.json`: everything above (per variant and wind, the claims, the training figures)",
        "- `results.csv`: one row per variant and wind speed",
        "- `curves.csv`: the learning curves, one row per evaluation point and seed "
        f"({', '.join(f'`{k}`' for k in ('length_frac', 'time_in_thermal_frac', 'eta_mean'))} and the "
        "training episodes' `train_*`)",
        *(["- `policies/VARIANT-sSEED.onnx`: the final policies (above)"] if r.get("policies") else []),
        "- `runs/VARIANT/seed_K/`: the run folders (config.yaml, model.zip, policy.onnx, curve.csv, result.json "
        "with every evaluation episode, checkpoints, TensorBoard logs); not kept in git",
        "",
    ]
    return "\n".join(lines)
