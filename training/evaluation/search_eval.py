"""``thermalsoar evaluate --task search|field``: finding thermals, not only climbing in one.

The paper's protocol starts within reach of the thermal; these tasks ask whether a
policy finds lift. Every source (a trained agent, the rule-based ``ardusoar`` baseline,
the ``circling`` one, ...) flies the same seeded episodes: episode i of a case is reset
with a seed made only from (base seed, task, case, u, i), and all sources fly one set
of env options (the agent's run config, if an agent is given, with the task's start and
length and the command line's overrides), so the physics and the starts are the same.

- ``search``: the single thermal, 200 s episodes from a start 80-150 m and 150-300 m
  from its centre (a ring, any heading), at each u. Reported: the mean climb rate, eta,
  the time within ``in_thermal_m`` and the share of episodes that used the thermal.
- ``field``: a field of thermals (``thermals="field"``, the env's field options), 1800 s
  episodes from the env's default start. Reported: the height kept (final minus start
  height; an episode that ends early, on the ground or out of control, keeps minus the
  start height), the mean climb rate, the share of episodes still flying at the end, and
  the number of thermals used.

A thermal counts as *used* when the glider gained at least :data:`~thermalsoar.envs.metrics.USED_GAIN_M` (30 m) during
one stay within ``in_thermal_m`` of it (nearest living thermal, by instance: a thermal
replaced by a new one elsewhere is another thermal).

Every other source is also compared with ``ardusoar``, when it is flown, episode by
episode (:func:`paired`: the mean difference of climb, or of height kept in the field,
with its standard error and the episodes won), since two means alone cannot say which
of two close sources is better.

Outputs in the output folder: ``search_eval.json`` (table, paired comparison and episode
rows), ``search_eval.csv`` (the table), ``search_paired.csv`` (the paired comparison),
``climb.png`` (climb rate against u, per source and
case), ``trajectory_*.png`` (the first episode of each source at a few u; the field
drawn as its thermal centres over time, coloured by strength) and, at those u, the
viewer pages ``view_uU.html`` with every source's episode (``--no-view``: none).
"""

from __future__ import annotations

import csv
from collections import Counter
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from thermalsoar.envs.errors import ConfigError
from thermalsoar.training.episodes import run_episode, worker_count
from thermalsoar.training.json_io import dumps
from thermalsoar.training.outputs import clear_outputs
from thermalsoar.training.view_data import EpisodeRecorder, recorded_source
from thermalsoar.training.view_page import write_page

TASKS = ("search", "field")
SEARCH_BANDS_M = ((80.0, 150.0), (150.0, 300.0))
SEARCH_EPISODE_S = 200.0
FIELD_EPISODE_S = 1800.0
DEFAULT_BASELINES = ("ardusoar", "circling")
#: the source every other is compared with episode by episode, when it is flown
PAIRED_REFERENCE = "ardusoar"
#: winds whose first episode is drawn, per source and case
FIGURE_WINDS = (0.0, 3.0, 6.0)


def case_options(task: str, case: int, episode_s: float | None = None) -> dict[str, Any]:
    """The env options a task's case sets (cases: the search's start bands; the field has
    one); ``episode_s`` (``--env episode_s=...``) replaces the task's episode length."""
    if task == "search":
        return {
            "thermals": "single",
            "start_distance_m": SEARCH_BANDS_M[case],
            "start_shape": "ring",
            "start_heading_deg": (0.0, 360.0),
            "episode_s": episode_s or SEARCH_EPISODE_S,
        }
    if task == "field":
        return {"thermals": "field", "episode_s": episode_s or FIELD_EPISODE_S}
    raise ConfigError(f"task must be one of {list(TASKS)}, got {task!r}")


def case_names(task: str) -> list[str]:
    if task == "search":
        return [f"{lo:g}-{hi:g} m" for lo, hi in SEARCH_BANDS_M]
    return ["field"]


def task_seed(base_seed: int, task: str, case: int, wind_mps: float, index: int) -> int:
    """Seed of one episode: the same for every source."""
    key = [int(base_seed), TASKS.index(task), int(case), round(wind_mps * 1000), int(index)]
    return int(np.random.SeedSequence(key).generate_state(1)[0])


def run_task_episode(env: Any, policy: Any, wind_mps: float, seed: int, record: bool = False) -> dict[str, Any]:
    """One episode; the env's summary plus the task's figures (and the trajectory when
    ``record``)."""
    recorder = EpisodeRecorder() if record else None  # the commands, for the viewer
    row, tr = run_episode(env, policy, seed, {"wind_mps": float(wind_mps)}, recorder)
    task_figures(row)
    if record:
        keys = (
            "time_s",
            "north_m",
            "east_m",
            "height_m",
            "climb_mps",
            "bank_rad",
            "alpha_rad",
            "distance_m",
            "centre_north_m",
            "centre_east_m",
        )
        row["trajectory"] = {k: [float(x) for x in tr[k]] for k in keys}
        row["trajectory"].update(recorder.series())
        if "field" in tr:
            row["trajectory"]["field"] = [list(map(float, r)) for r in tr["field"]]
    return row


def task_figures(row: dict[str, Any]) -> dict[str, Any]:
    """Add the task's figures to an episode's summary row (the env's, from either env):
    found (a thermal used), flying at the end, and the height kept (final minus start
    height; an episode that ends early keeps minus the start height)."""
    flying = row["termination"] == "time_limit"
    start = float(row["start_height_m"])
    row.update(
        found=row["thermals_used"] > 0,
        flying_at_end=flying,
        height_kept_m=float(row["final_height_m"]) - start if flying else -start,
    )
    return row


def _fly_batched(
    task: str,
    sources: Sequence[tuple[str, str]],
    env_options: dict[str, Any],
    episode_s: float | None,
    jobs: list[tuple],
) -> tuple[list[tuple], list[dict[str, Any]]]:
    """Fly the jobs an SB3 model can fly N at a time on the batched point-mass env
    (training/evaluation/batch_eval.py: rows equal to the scalar env's, episode for episode); returns
    the jobs left for the scalar path (recorded episodes, controllers, ONNX and residual
    agents, JSBSim) and the rows flown."""
    # lazy: load numba, which importing this module does not need
    from thermalsoar.envs.config import EnvConfig
    from thermalsoar.training.evaluation.batch_eval import batched_episodes, can_batch, model_batch_policy
    from thermalsoar.training.policies.policy import CONTROLLERS, ModelPolicy, load_policy

    left, rows = list(jobs), []
    for label, spec in sources:
        if spec in CONTROLLERS:
            continue
        for case in range(len(case_names(task))):
            options = {**env_options, **case_options(task, case, episode_s)}
            flat = [j for j in left if j[0] == label and j[3] == case and not j[7]]
            if not flat or not can_batch(options):
                continue
            policy = load_policy(spec, EnvConfig().replace(**options))
            if not isinstance(policy, ModelPolicy):
                break  # ONNX or residual: their own per-env paths
            flown = batched_episodes(model_batch_policy(policy.model), options, [(j[4], j[6]) for j in flat])
            for j, row in zip(flat, flown, strict=True):
                rows.append(task_figures(row) | {"source": label, "case": case_names(task)[case], "index": j[5]})
            taken = set(map(id, flat))
            left = [j for j in left if id(j) not in taken]
    return left, rows


# -- workers ------------------------------------------------------------------------------------
_WORKER: dict[str, Any] = {}


def _init_worker(env_options: dict[str, Any], models: bool = True, episode_s: float | None = None) -> None:
    if models:  # one torch thread per worker process (controllers alone need no torch)
        import torch

        torch.set_num_threads(1)
    _WORKER.clear()
    _WORKER["options"] = env_options
    _WORKER["episode_s"] = episode_s


def _work(job: tuple[str, str, str, int, float, int, int, bool]) -> dict[str, Any]:
    label, spec, task, case, wind, index, seed, record = job
    key = (spec, case)
    if key not in _WORKER:
        # lazy: load numba, which importing this module does not need
        from thermalsoar.envs.soaring_env import ThermalSoaringEnv
        from thermalsoar.training.policies.policy import load_policy

        env = ThermalSoaringEnv(**{**_WORKER["options"], **case_options(task, case, _WORKER["episode_s"])})
        _WORKER[key] = (env, load_policy(spec, env.config))
    env, policy = _WORKER[key]
    row = run_task_episode(env, policy, wind, seed, record)
    row.update(source=label, case=case_names(task)[case], index=index)
    return row


def evaluate_task(
    task: str,
    sources: Sequence[tuple[str, str]],
    env_options: dict[str, Any],
    winds: Sequence[float],
    episodes: int,
    base_seed: int = 0,
    workers: int = 1,
    episode_s: float | None = None,
) -> dict[str, Any]:
    """Fly every source (label, controller name or model path) on the task's seeded
    episodes; ``episode_s`` replaces the task's episode length (None: the task's own)."""
    if task not in TASKS:
        raise ConfigError(f"task must be one of {list(TASKS)}, got {task!r}")
    if episodes < 1:
        raise ConfigError(f"episodes must be >= 1, got {episodes}")
    if isinstance(base_seed, bool) or not isinstance(base_seed, int) or base_seed < 0:
        raise ConfigError(f"seed must be an integer >= 0, got {base_seed!r}")
    # lazy: loads numba, which importing this module does not need
    from thermalsoar.envs.config import EnvConfig

    for case in range(len(case_names(task))):  # validate, naming the option
        EnvConfig().replace(**{**env_options, **case_options(task, case, episode_s)})
    figure_winds = {min(winds, key=lambda u, f=f: abs(u - f)) for f in FIGURE_WINDS}
    jobs = [
        (label, spec, task, case, float(u), i, task_seed(base_seed, task, case, u, i), i == 0 and u in figure_winds)
        for label, spec in sources
        for case in range(len(case_names(task)))
        for u in winds
        for i in range(episodes)
    ]
    # lazy: loads numba, which importing this module does not need
    from thermalsoar.training.policies.policy import CONTROLLERS

    models = any(spec not in CONTROLLERS for _, spec in sources)
    order = {(j[0], j[3], j[4], j[5]): k for k, j in enumerate(jobs)}
    jobs, rows = _fly_batched(task, sources, env_options, episode_s, jobs)  # what can fly N at a time does
    workers = worker_count(workers, max(1, len(jobs)))
    if workers > 1 and jobs:
        import multiprocessing as mp

        with mp.get_context("fork").Pool(workers, _init_worker, (env_options, models, episode_s)) as pool:
            rows += pool.map(_work, jobs, chunksize=max(1, len(jobs) // (8 * workers)))
    elif jobs:
        _init_worker(env_options, models, episode_s)
        rows += [_work(j) for j in jobs]
    names = case_names(task)  # the rows in the plan's order, whichever path flew them
    rows.sort(key=lambda r: order[(r["source"], names.index(r["case"]), float(r["wind_mps"]), r["index"])])
    table = []
    for label, _ in sources:
        for case in case_names(task):
            for u in map(float, winds):
                sel = [r for r in rows if r["source"] == label and r["case"] == case and r["wind_mps"] == u]
                table.append(summarize(label, case, u, sel))
    result = {
        "task": task,
        "sources": [{"label": a, "spec": b} for a, b in sources],
        "env_options": env_options,
        "episode_s": case_options(task, 0, episode_s)["episode_s"],
        "base_seed": base_seed,
        "episodes": episodes,
        "table": table,
        "rows": rows,
    }
    flown = [label for label, _ in sources]
    result["paired"] = paired(result, PAIRED_REFERENCE) if PAIRED_REFERENCE in flown else []
    return result


def summarize(label: str, case: str, wind_mps: float, rows: list[dict[str, Any]]) -> dict[str, Any]:
    def mean(key: str) -> float:
        return float(np.mean([float(r[key]) for r in rows]))

    climbs = [r["mean_climb_mps"] for r in rows]
    return {
        "source": label,
        "case": case,
        "wind_mps": wind_mps,
        "episodes": len(rows),
        "climb_mean_mps": mean("mean_climb_mps"),
        "climb_std_mps": float(np.std(climbs)),
        "climb_median_mps": float(np.median(climbs)),
        "eta_mean": mean("eta"),
        "time_in_thermal_mean": mean("time_in_thermal_frac"),
        "found_frac": mean("found"),
        "thermals_used_mean": mean("thermals_used"),
        "height_kept_mean_m": mean("height_kept_m"),
        "flying_at_end_frac": mean("flying_at_end"),
        "kept_height_frac": float(np.mean([float(r["height_kept_m"]) >= 0.0 for r in rows])),
        "terminations": dict(Counter(r["termination"] for r in rows)),
    }


def paired(result: dict[str, Any], reference: str) -> list[dict[str, Any]]:
    """Each other source against ``reference`` on the same episodes, per case and u.

    The sources fly identical starts, so the per-episode difference removes what the
    start contributes: its mean with a standard error, and the episodes won, say whether
    one source is better than another where the two means alone could not.
    """
    key = "height_kept_m" if result["task"] == "field" else "mean_climb_mps"
    rows = result["rows"]
    ref = {(r["case"], r["wind_mps"], r["index"]): float(r[key]) for r in rows if r["source"] == reference}
    groups: dict[tuple[str, str, float], list[float]] = {}  # in the rows' order: source, case, u
    for r in rows:
        episode = (r["case"], r["wind_mps"], r["index"])
        if r["source"] != reference and episode in ref:
            groups.setdefault((r["source"], r["case"], float(r["wind_mps"])), []).append(float(r[key]) - ref[episode])
    out = []
    for (label, case, u), values in groups.items():
        d = np.array(values)
        se = float(d.std(ddof=1) / np.sqrt(d.size)) if d.size > 1 else float("nan")
        out.append(
            {
                "source": label,
                "reference": reference,
                "case": case,
                "wind_mps": u,
                "episodes": int(d.size),
                "quantity": key,
                "difference_mean": float(d.mean()),
                "difference_se": se,
                "wins": int((d > 0).sum()),
                "losses": int((d < 0).sum()),
            }
        )
    return out


# -- output -------------------------------------------------------------------------------------
TABLE_FIELDS = (
    "source",
    "case",
    "wind_mps",
    "episodes",
    "climb_mean_mps",
    "climb_std_mps",
    "climb_median_mps",
    "eta_mean",
    "time_in_thermal_mean",
    "found_frac",
    "thermals_used_mean",
    "height_kept_mean_m",
    "flying_at_end_frac",
    "kept_height_frac",
    "terminations",
)
#: what write_results writes (cleared before it writes again)
OUTPUT_PATTERNS = (
    "search_eval.json",
    "search_eval.csv",
    "search_paired.csv",
    "climb.png",
    "trajectory_*.png",
    "view_u*.html",
)
PAIRED_FIELDS = (
    "source",
    "reference",
    "case",
    "wind_mps",
    "episodes",
    "quantity",
    "difference_mean",
    "difference_se",
    "wins",
    "losses",
)


def format_table(result: dict[str, Any]) -> str:
    field = result["task"] == "field"
    head = (
        "source        case         u   climb (mean, median)   height kept   thermals   flying   kept"
        if field
        else "source        case         u   climb (mean, median)   eta     in thermal  found"
    )
    lines = [f"task {result['task']}, {result['episodes']} episodes per case and u", head]
    for r in result["table"]:
        start = (
            f"{r['source'][:12]:12s}  {r['case']:10s} {r['wind_mps']:4.1f}   "
            f"{r['climb_mean_mps']:+.3f}, {r['climb_median_mps']:+.3f}     "
        )
        if field:
            lines.append(
                start + f"{r['height_kept_mean_m']:+8.0f} m    {r['thermals_used_mean']:5.2f}    "
                f"{r['flying_at_end_frac']:.2f}     {r['kept_height_frac']:.2f}"
            )
        else:
            lines.append(start + f"{r['eta_mean']:+.3f}   {r['time_in_thermal_mean']:.2f}        {r['found_frac']:.2f}")
    if result.get("paired"):
        unit = "m of height kept" if field else "m/s of climb"
        lines.append(f"paired with {result['paired'][0]['reference']} on the same episodes ({unit}):")
        for p in result["paired"]:
            lines.append(
                f"{p['source'][:12]:12s}  {p['case']:10s} {p['wind_mps']:4.1f}   "
                f"{p['difference_mean']:+.3f} +- {p['difference_se']:.3f} (se), "
                f"better in {p['wins']} of {p['episodes']}"
            )
    return "\n".join(lines)


def write_results(result: dict[str, Any], out: Path, figures: bool = True, view: bool = True) -> list[Path]:
    """The JSON, the CSV tables, the figures and (with ``view`` too) a viewer page per
    figure wind, ``view_uU.html``: every source's recorded episodes, flown from the same starts."""
    out.mkdir(parents=True, exist_ok=True)
    clear_outputs(out, OUTPUT_PATTERNS)  # an earlier run's figures (other sources or winds) go first
    slim = {**result, "rows": [{k: v for k, v in r.items() if k != "trajectory"} for r in result["rows"]]}
    (out / "search_eval.json").write_text(dumps(slim, indent=1))
    with (out / "search_eval.csv").open("w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=TABLE_FIELDS)
        writer.writeheader()
        for row in result["table"]:
            writer.writerow(
                {
                    k: ";".join(f"{a}:{b}" for a, b in sorted(v.items())) if isinstance(v, dict) else v
                    for k, v in row.items()
                }
            )
    paths = [out / "search_eval.json", out / "search_eval.csv"]
    if result.get("paired"):
        with (out / "search_paired.csv").open("w", newline="") as fh:
            writer = csv.DictWriter(fh, fieldnames=PAIRED_FIELDS)
            writer.writeheader()
            writer.writerows(result["paired"])
        paths.append(out / "search_paired.csv")
    if figures:
        paths += _figures(result, out)
    if figures and view:
        paths += _view_pages(result, out)
    return paths


def _view_pages(result: dict[str, Any], out: Path) -> list[Path]:
    names = case_names(result["task"])
    paths = []
    for u in sorted({float(r["wind_mps"]) for r in result["rows"] if "trajectory" in r}):
        rows = [r for r in result["rows"] if "trajectory" in r and float(r["wind_mps"]) == u]
        sources = [
            recorded_source(
                r["trajectory"],
                f"{r['source']}" + ("" if len(names) == 1 else f" {r['case']}"),
                {
                    **result["env_options"],
                    **case_options(result["task"], names.index(r["case"]), result.get("episode_s")),
                },
                u,
            )
            for r in rows
        ]
        paths.append(write_page(sources, out / f"view_u{u:g}.html", f"{result['task']} task, u = {u:g} m/s"))
    return paths


def _figures(result: dict[str, Any], out: Path) -> list[Path]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    # lazy: loads matplotlib, which importing this module does not need
    from thermalsoar.envs.rendering import trajectory_figure

    cases = sorted({r["case"] for r in result["table"]}, key=str)
    key = "height_kept_mean_m" if result["task"] == "field" else "climb_mean_mps"
    fig, axes = plt.subplots(1, len(cases), figsize=(5.5 * len(cases), 4.0), squeeze=False)
    for ax, case in zip(axes[0], cases):
        for src in result["sources"]:
            rows = [r for r in result["table"] if r["source"] == src["label"] and r["case"] == case]
            ax.plot([r["wind_mps"] for r in rows], [r[key] for r in rows], "o-", label=src["label"])
        ax.axhline(0.0, color="k", lw=0.8)
        ax.set(
            xlabel="wind u (m/s)",
            ylabel="height kept (m)" if key == "height_kept_mean_m" else "mean climb rate (m/s)",
            title=f"{result['task']}: {case}",
        )
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    paths = [out / "climb.png"]
    fig.savefig(paths[0], dpi=100)
    plt.close(fig)
    for r in result["rows"]:
        if "trajectory" not in r:
            continue
        name = f"trajectory_{r['source']}_{r['case'].replace(' ', '').replace('-', 'to')}_u{r['wind_mps']:g}.png"
        case = "" if r["case"] == result["task"] else f" {r['case']}"
        title = (
            f"{r['source']}, {result['task']}{case}, u = {r['wind_mps']:g} m/s: climb {r['mean_climb_mps']:+.2f} m/s"
        )
        fig = trajectory_figure(r["trajectory"], title=title)
        fig.savefig(out / name)
        plt.close(fig)
        paths.append(out / name)
    return paths
