"""``thermalsoar evaluate``: the paper's evaluation protocol for a model or a controller.

N episodes (default 100) with a random start at each wind speed u (default 0..6 m/s),
deterministic policy. Episode i at wind u is reset with a seed derived only from
(base_seed, u, i) (:func:`~thermalsoar.training.episodes.episode_seed`, which ``fly`` and
``compare`` use too), so two agents evaluated with the same base seed meet exactly the same
starts and can be compared episode by episode. A scripted controller
(``--controller circling``) goes through the same pipeline, as a baseline and so the
pipeline can be tested without training.

The agent flies in its own world (:mod:`thermalsoar.training.policies.agent_world`): its run
config's or ONNX metadata's plant, glider, formulation, sensors, limits and thermal;
``--plant`` and ``--env`` change it and say so in one line.

Outputs in the output folder (``--out``; default ``runs/evaluate/AGENT``, never beside the
model, :func:`default_folder`): ``evaluation.json`` (per-u table, bounds, per-episode
rows), ``evaluation.csv`` (the per-u table), the figures of :mod:`plots` and the viewer page
``view.html`` of episode 0 at u = 1, 3, 5 (:mod:`thermalsoar.training.analysis.view`; ``--no-view``: none).

``--wind-check [U]`` flies the same episodes again with the observation's wind channel
reporting U (default: the middle of the training wind range) and again with theta = 0
in every frame, and reports the paired losses (:mod:`thermalsoar.training.evaluation.wind_check`):
``wind_check`` in the JSON, its columns in the CSV, a second printed table.
"""

from __future__ import annotations

import csv
from collections import Counter
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from thermalsoar.envs.config import EnvConfig
from thermalsoar.envs.errors import ConfigError
from thermalsoar.envs.soaring_env import ThermalSoaringEnv
from thermalsoar.training.episodes import Policy, episode_plan, episode_row, episode_seed, worker_count
from thermalsoar.training.evaluation.batch_eval import batched_episodes, can_batch, model_batch_policy
from thermalsoar.training.evaluation.wind_check import csv_fields, summarize, variant_envs, variants_for
from thermalsoar.training.json_io import dumps
from thermalsoar.training.outputs import clear_outputs
from thermalsoar.training.policies.policy import (
    ModelPolicy,
    algorithm_of,
    controller_policy,
    is_onnx,
    load_policy,
)
from thermalsoar.training.view_data import agent_label, recorded_source
from thermalsoar.training.view_page import write_page

__all__ = [
    "controller_actor",
    "episode_row",
    "episode_seed",
    "evaluate",
    "format_table",
    "make_env",
    "policy_actor",
    "source_actor",
    "summarize_wind",
    "write_results",
]

TRAJECTORY_WINDS = (1.0, 3.0, 5.0)
#: what write_results writes (the figures' names are those of plots.evaluation_figures)
OUTPUT_PATTERNS = (
    "evaluation.json",
    "evaluation.csv",
    "violins.png",
    "trajectories_3d.png",
    "position_hist.png",
    "climb_theta_hist.png",
    "attitude_std.png",
    "view.html",
)
TABLE_FIELDS = (
    "wind_mps",
    "episodes",
    "climb_mean_mps",
    "climb_std_mps",
    "climb_median_mps",
    "eta_mean",
    "eta_std",
    "time_in_thermal_mean",
    "time_in_thermal_std",
    "bank_std_deg",
    "alpha_std_deg",
    "v_base_mps",
    "v_opt_mps",
    "terminations",
)


def make_env(options: dict[str, Any]):
    return ThermalSoaringEnv(**options)


def policy_actor(model: Any) -> Policy:
    """A deterministic SB3 policy as an actor(obs, info) -> action."""
    return ModelPolicy(model)


def controller_actor(name: str, env: Any) -> Policy:
    """A scripted controller within the env's action set and limits."""
    return controller_policy(name, env.config)


def source_actor(source: dict[str, Any], env: Any) -> Policy:
    """The actor a source describes, for ``env``. A model goes through the one loader of
    fly and evaluate, which refuses a model of another observation shape by name."""
    if source["kind"] == "controller":
        return controller_actor(source["name"], env)
    if source["kind"] == "callable":  # tests and experiments: source["make"](env) -> actor
        return source["make"](env)
    return load_policy(source["path"], env.unwrapped.config)


# -- workers -----------------------------------------------------------------------------------
_WORKER: dict[str, Any] = {}


def _init_worker(source: dict[str, Any], env_options: dict[str, Any], check: tuple | None = None) -> None:
    import torch

    torch.set_num_threads(1)
    env = make_env(env_options)
    envs = {"normal": env}
    if check is not None:
        envs.update(variant_envs(env, *check))
    _WORKER.update(env=env, envs=envs, act=source_actor(source, env))


def _init_pool_worker(*args: Any) -> None:
    """A pool's initialiser: a failure is kept and raised by the first job, so the pool
    reports it to the parent instead of restarting the worker without end."""
    try:
        _init_worker(*args)
    except Exception as exc:  # re-raised, with its type, by the first job (_work)
        _WORKER["error"] = exc


def _work(job: tuple[float, int, int, bool, str]) -> dict[str, Any]:
    if "error" in _WORKER:
        raise _WORKER["error"]
    wind, index, seed, record, variant = job
    row = episode_row(_WORKER["envs"][variant], _WORKER["act"], wind, seed, record)
    row["index"] = index
    if variant != "normal":
        row["variant"] = variant
    return row


def _fly_batched(
    source: dict[str, Any], env_options: dict[str, Any], jobs: list[tuple[float, int, int, bool, str]]
) -> tuple[list[tuple], list[dict[str, Any]]]:
    """Fly the jobs a plain SB3 model can fly on the batched point-mass env all at once
    (training/evaluation/batch_eval.py: rows equal to the scalar env's); returns the jobs left for
    the scalar path (recorded episodes, the wind check's variants, anything else) and the
    rows flown."""
    if source.get("kind") != "model" or not can_batch(env_options):
        return jobs, []
    env = make_env(env_options)
    try:
        policy = source_actor(source, env)
    finally:
        env.close()
    if not isinstance(policy, ModelPolicy):  # ONNX or residual: their own per-env paths
        return jobs, []
    flat = [j for j in jobs if not j[3] and j[4] == "normal"]
    if not flat:
        return jobs, []
    rows = batched_episodes(model_batch_policy(policy.model), env_options, [(u, seed) for u, _, seed, _, _ in flat])
    for (_, index, _, _, _), row in zip(flat, rows, strict=True):
        row["index"] = index
    return [j for j in jobs if j[3] or j[4] != "normal"], rows


def evaluate(
    source: dict[str, Any],
    env_options: dict[str, Any],
    winds: Sequence[float],
    episodes: int,
    base_seed: int = 0,
    workers: int = 1,
    record_episodes: int = 5,
    wind_check: float | None = None,
) -> dict[str, Any]:
    """Run the protocol; ``source`` is {"kind": "controller", "name"}, {"kind": "model",
    "path", "algorithm"} or {"kind": "callable", "name", "make"} (``make(env)`` -> actor).

    The first ``record_episodes`` episodes at each u keep their samples (positions,
    climb rate, theta, trajectory) for the figures. ``wind_check`` (a reported u, m/s)
    also flies every episode with the wind channel reporting it and with theta = 0,
    adding ``result["wind_check"]`` (see :mod:`thermalsoar.training.evaluation.wind_check`).
    """
    jobs = [(u, i, seed, i < record_episodes, "normal") for u, i, seed in episode_plan(base_seed, winds, episodes)]
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise ConfigError(f"workers must be an integer >= 1, got {workers!r}")
    check = None
    if wind_check is not None:
        check = (float(wind_check), variants_for(EnvConfig().replace(**env_options).observation))
        jobs += [(u, i, seed, False, v) for v in check[1] for (u, i, seed, _, _) in jobs]
    jobs, batched = _fly_batched(source, env_options, jobs)  # what can fly N at a time does
    workers = worker_count(workers, len(jobs))  # never more processes than episodes left to fly
    if workers > 1:
        import multiprocessing as mp

        env = make_env(env_options)  # bad options, a bad model or one of another shape fail here, once
        try:
            bounds = env.bounds
            source_actor(source, env)
        finally:
            env.close()
        with mp.get_context("fork").Pool(workers, _init_pool_worker, (source, env_options, check)) as pool:
            rows = pool.map(_work, jobs, chunksize=max(1, len(jobs) // (4 * workers)))
    else:  # in this process: the worker's env and actor are the check
        _init_worker(source, env_options, check)
        try:
            bounds = _WORKER["env"].bounds
            rows = [_work(j) for j in jobs]
        finally:
            _WORKER["env"].close()
    checked = [r for r in rows if "variant" in r]
    order = {float(u): k for k, u in enumerate(winds)}
    rows = sorted([r for r in rows if "variant" not in r] + batched, key=lambda r: (order[r["wind_mps"]], r["index"]))
    table = [summarize_wind(u, [r for r in rows if r["wind_mps"] == u], bounds) for u in map(float, winds)]
    result = {
        "source": {k: str(v) for k, v in source.items()},
        "env_options": env_options,
        "base_seed": base_seed,
        "episodes_per_wind": episodes,
        "bounds": {
            "v_base_mps": bounds.v_base_mps,
            "v_opt_mps": bounds.v_opt_mps,
            "circle": bounds.circle.as_dict(),
            "glide": bounds.glide.as_dict(),
        },
        "table": table,
        "episodes": rows,
    }
    if check is not None:
        result["wind_check"] = summarize(rows, checked, winds, *check)
    return result


def summarize_wind(u: float, rows: list[dict[str, Any]], bounds: Any) -> dict[str, Any]:
    def stat(key: str, f: Callable = np.mean) -> float:
        return float(f([r[key] for r in rows]))

    return {
        "wind_mps": u,
        "episodes": len(rows),
        "climb_mean_mps": stat("mean_climb_mps"),
        "climb_std_mps": stat("mean_climb_mps", np.std),
        "climb_median_mps": stat("mean_climb_mps", np.median),
        "eta_mean": stat("eta"),
        "eta_std": stat("eta", np.std),
        "time_in_thermal_mean": stat("time_in_thermal_frac"),
        "time_in_thermal_std": stat("time_in_thermal_frac", np.std),
        "bank_std_deg": stat("bank_std_deg"),
        "alpha_std_deg": stat("alpha_std_deg"),
        "v_base_mps": bounds.v_base_mps,
        "v_opt_mps": bounds.v_opt_mps,
        "terminations": dict(Counter(r["termination"] for r in rows)),
    }


def write_results(result: dict[str, Any], out: Path, figures: bool = True, view: bool = True) -> list[Path]:
    """evaluation.json (without bulky samples), evaluation.csv, the figures and, with
    ``view`` too, the viewer page ``view.html`` of the first recorded episode at the
    figures' winds."""
    out.mkdir(parents=True, exist_ok=True)
    clear_outputs(out, OUTPUT_PATTERNS)  # an earlier evaluation's figures never stay beside these tables
    slim = {**result, "episodes": [{k: v for k, v in r.items() if k != "samples"} for r in result["episodes"]]}
    (out / "evaluation.json").write_text(dumps(slim, indent=1))
    fields, extra = list(TABLE_FIELDS), {}
    if "wind_check" in result:  # its columns after the table's, row by row
        fields += csv_fields(result["wind_check"]["variants"])
        extra = {r["wind_mps"]: r for r in result["wind_check"]["table"]}
    with (out / "evaluation.csv").open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=fields, extrasaction="ignore")
        w.writeheader()
        for row in result["table"]:
            merged = {**extra.get(row["wind_mps"], {}), **row}
            w.writerow(
                {
                    k: ";".join(f"{a}:{b}" for a, b in sorted(v.items())) if isinstance(v, dict) else v
                    for k, v in merged.items()
                }
            )
    paths = [out / "evaluation.json", out / "evaluation.csv"]
    if figures:
        # lazy: loads matplotlib, which importing this module does not need
        from thermalsoar.training.evaluation.plots import evaluation_figures

        paths += evaluation_figures(result, out)
    if figures and view:
        paths += _view_page(result, out)
    return paths


def _view_page(result: dict[str, Any], out: Path) -> list[Path]:
    rows = [r for r in result["episodes"] if r.get("index") == 0 and "samples" in r]
    shown = [r for r in rows if float(r["wind_mps"]) in TRAJECTORY_WINDS] or rows
    name = agent_label(result["source"].get("name") or result["source"].get("path", "policy"))
    sources = [
        recorded_source(
            r["samples"]["trajectory"], f"{name} u={r['wind_mps']:g} m/s", result["env_options"], float(r["wind_mps"])
        )
        for r in shown
    ]
    return [write_page(sources, out / "view.html", f"{name}: evaluation episode 0")] if sources else []


def format_table(result: dict[str, Any]) -> str:
    lines = [
        f"v_base = {result['bounds']['v_base_mps']:+.3f} m/s, v_opt = {result['bounds']['v_opt_mps']:+.3f} m/s",
        "  u   climb (mean+-std)   eta    in-thermal  terminations",
    ]
    for r in result["table"]:
        lines.append(
            f"{r['wind_mps']:4.1f}  {r['climb_mean_mps']:+.3f} +- {r['climb_std_mps']:.3f}   "
            f"{r['eta_mean']:+.3f}   {r['time_in_thermal_mean']:.2f}      {r['terminations']}"
        )
    return "\n".join(lines)


def model_algorithm(path: Path, asked: str | None) -> str:
    """The algorithm of a model file: "onnx" for an exported policy, else the one its run
    config or zip names. ``asked`` (``--algorithm``) is needed only where neither says, and
    is refused where it contradicts them (it would be recorded, not flown)."""
    if is_onnx(path):
        if asked:
            raise ConfigError(f"--algorithm is for SB3 model zips; {path.name} is an exported ONNX policy")
        return "onnx"
    found = algorithm_of(path)
    if found is None:
        if asked is None:
            raise ConfigError("no run config next to the model: give --algorithm (ddpg, td3, sac, ppo)")
        return asked
    if asked is not None and asked.upper() != found and {asked.upper(), found} != {"TD3", "DDPG"}:
        raise ConfigError(
            f"--algorithm {asked}: model {str(path)!r} was saved by {found} (its run config or zip "
            f"says so); give --algorithm {found.lower()} or none"
        )
    return found.lower()
