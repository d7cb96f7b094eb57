"""Where the viewer's flights come from: env episodes, results folders, logs, IGC files.

Each function returns :class:`~thermalsoar.training.view_data.ViewSource` records for
:mod:`thermalsoar.training.view_page`. Episodes are flown through the one episode runner
(:func:`~thermalsoar.training.episodes.run_episode`) with the seeds ``fly`` and
``evaluate`` use, so a page shows the very episode a table reports; results folders
record their policy, options and seeds, so their episodes are flown again rather than
stored; the commands that write figures hand over what they have just flown
(:func:`recorded_source`, :func:`plant_flight_source`).
"""

from __future__ import annotations

import csv
import json
import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from thermalsoar.envs.errors import ConfigError, TrackError
from thermalsoar.training.analysis.flight_file import read_flight
from thermalsoar.training.episodes import episode_seed, run_episode
from thermalsoar.training.evaluation.search_eval import case_names, case_options
from thermalsoar.training.view_data import EpisodeRecorder, ViewSource, agent_label, from_trajectory

#: winds of an evaluation folder viewed when none are asked for (those of its figures)
FOLDER_WINDS = (1.0, 3.0, 5.0)


def fly_source(spec: str, env_options: dict[str, Any], wind_mps: float, seed: int, label: str) -> ViewSource:
    """One env episode of policy ``spec`` reset with ``seed`` (an episode seed), as a source."""
    # lazy: load numba, which importing this module does not need
    from thermalsoar.envs.soaring_env import ThermalSoaringEnv
    from thermalsoar.training.policies.policy import load_policy

    env = ThermalSoaringEnv(**env_options)
    try:
        policy = load_policy(spec, env.config)
        recorder = EpisodeRecorder()
        _, trajectory = run_episode(env, policy, seed, {"wind_mps": float(wind_mps)}, recorder)
        return from_trajectory(trajectory, label, atmosphere=env.atmosphere, extra=recorder.series())
    finally:
        env.close()


def agent_sources(
    agent: str, winds_mps: Sequence[float], seed: int, env_options: dict[str, Any], plant: str | None = None
) -> list[ViewSource]:
    """``agent`` flown at each wind from the start of episode 0 of ``fly --seed``, in its
    own world (``plant`` None: its own plant; options besides ``episode_s`` are reported
    overrides, :func:`~thermalsoar.training.policies.agent_world.world_options`)."""
    # lazy: loads numba, which importing this module does not need
    from thermalsoar.training.policies.agent_world import world_options

    protocol = {k: v for k, v in env_options.items() if k == "episode_s"}
    overrides = {k: v for k, v in env_options.items() if k != "episode_s"}
    options = world_options(agent, plant=plant, overrides=overrides, protocol=protocol)
    options.pop("wind_range_mps", None)
    return [
        fly_source(agent, options, u, episode_seed(seed, u, 0), f"{agent_label(agent)} u={u:g} m/s") for u in winds_mps
    ]


def _policy_path(spec: str, folder: Path) -> str:
    """A policy recorded in a results file: a controller, or a model path as written (from
    where the command ran), else found from the folder upwards."""
    # lazy: loads numba, which importing this module does not need
    from thermalsoar.training.policies.policy import CONTROLLERS

    if spec in CONTROLLERS or Path(spec).is_file():
        return spec
    for base in (folder, *folder.resolve().parents):
        if (base / spec).is_file():
            return str(base / spec)
    raise ConfigError(f"{folder}: the policy it records, {spec!r}, is not found (run view from where it was made)")


def _winds_of(folder: Path, flown: Sequence[float], winds_mps: Sequence[float] | None) -> list[float]:
    if winds_mps:
        missing = [u for u in winds_mps if float(u) not in flown]
        if missing:
            raise ConfigError(f"--wind-mps {missing[0]:g} is not among {folder}'s winds {sorted(flown)}")
        return [float(u) for u in winds_mps]
    chosen = [u for u in FOLDER_WINDS if u in flown]
    return chosen or [sorted(flown)[0]]


def folder_sources(folder: Path, winds_mps: Sequence[float] | None, episode: int) -> list[ViewSource]:
    """Episodes of an evaluation, task or experiment folder flown again from what it records."""
    if (folder / "search_eval.json").is_file():
        return _task_sources(folder, winds_mps, episode)
    if (folder / "results.json").is_file() and not (folder / "evaluation.json").is_file():
        return _experiment_sources(folder, winds_mps, episode)
    if not (folder / "evaluation.json").is_file():
        raise TrackError(f"{folder}: no evaluation.json or search_eval.json (not an evaluation folder)")
    result = json.loads((folder / "evaluation.json").read_text(encoding="utf-8"))
    source = result["source"]
    spec = source["name"] if source["kind"] == "controller" else _policy_path(source["path"], folder)
    rows = [r for r in result["episodes"] if int(r.get("index", -1)) == episode]
    if not rows:
        raise ConfigError(f"--episode must be in [0, {result['episodes_per_wind'] - 1}] for {folder}, got {episode}")
    seeds = {float(r["wind_mps"]): int(r["seed"]) for r in rows}
    return [
        fly_source(spec, dict(result["env_options"]), u, seeds[u], f"{agent_label(spec)} u={u:g} m/s #{episode}")
        for u in _winds_of(folder, list(seeds), winds_mps)
    ]


def _experiment_sources(folder: Path, winds_mps: Sequence[float] | None, episode: int) -> list[ViewSource]:
    """A training experiment's final policies, one per variant (its first seed's), each in
    its own world (the ONNX metadata), on the same episode: the variants side by side."""
    result = json.loads((folder / "results.json").read_text(encoding="utf-8"))
    policies = result.get("policies") if isinstance(result, dict) else None
    if not policies:
        raise TrackError(
            f"{folder}: its results.json has no trained policies (an evaluation-only experiment: "
            "view the agent it evaluated instead)"
        )
    if episode < 0:
        raise ConfigError(f"--episode must be >= 0, got {episode}")
    winds = [float(u) for u in winds_mps] if winds_mps else [3.0]
    first: dict[str, dict[str, Any]] = {}
    for p in sorted(policies, key=lambda p: int(p["seed"])):
        first.setdefault(p["variant"], p)
    # lazy: loads numba, which importing this module does not need
    from thermalsoar.training.policies.agent_world import world_options

    experiment = result.get("experiment", folder.name)
    sources = []
    for name, p in first.items():
        path = folder / p["path"]
        if not path.is_file():
            raise TrackError(f"{folder}: policy {p['path']} of variant {name!r} is missing")
        options = world_options(str(path))
        options.pop("wind_range_mps", None)
        for u in winds:
            sources.append(
                fly_source(
                    str(path),
                    options,
                    u,
                    episode_seed(0, u, episode),
                    f"{experiment} {name} s{p['seed']} u={u:g} m/s #{episode}",
                )
            )
    return sources


def _task_sources(folder: Path, winds_mps: Sequence[float] | None, episode: int) -> list[ViewSource]:
    result = json.loads((folder / "search_eval.json").read_text(encoding="utf-8"))
    task, case = result["task"], case_names(result["task"])[0]
    rows = [r for r in result["rows"] if r["case"] == case and int(r["index"]) == episode]
    if not rows:
        raise ConfigError(f"--episode must be in [0, {result['episodes'] - 1}] for {folder}, got {episode}")
    winds = _winds_of(folder, sorted({float(r["wind_mps"]) for r in rows}), winds_mps)
    if not winds_mps:
        winds = winds[len(winds) // 2 :][:1]  # one wind: every source of the folder on one episode
    options = {**result["env_options"], **case_options(task, 0, result.get("episode_s"))}
    sources = []
    for src in result["sources"]:
        spec = _policy_path(src["spec"], folder)
        for u in winds:
            row = next(r for r in rows if r["source"] == src["label"] and float(r["wind_mps"]) == u)
            sources.append(fly_source(spec, options, u, int(row["seed"]), f"{src['label']} {task} u={u:g} m/s"))
    return sources


def igc_source(path: Path) -> ViewSource:
    """An IGC file as a source, with the thermals ``thermalsoar track`` finds in it."""
    # lazy: loads numba, which importing this module does not need
    from thermalsoar.training.analysis.tracks import find_thermals, read_igc

    track = read_igc(path)
    return track_source(track, find_thermals(track))


def track_source(track: Any, thermals: Sequence[Any]) -> ViewSource:
    """A recorded track (:class:`~thermalsoar.training.analysis.tracks.Track`) and its thermals as a
    source: each thermal marked (start, end, climb, gain, radius, bank), the wind the one
    drifted in them (their duration-weighted mean) and the clock of its first fix."""
    marked = []
    for th in thermals:
        i, j = np.searchsorted(track.time_s, [th.start_s, th.end_s])
        j = min(j, len(track.time_s) - 1)
        marked.append(
            {
                "start_s": th.start_s,
                "end_s": th.end_s,
                "climb_mps": th.climb_mps,
                "gain_m": float(track.height_m[j] - track.height_m[i]),
                "radius_m": th.radius_m,
                "bank_rad": math.radians(th.bank_deg),
            }
        )
    wind = None
    if thermals:
        weights = np.array([th.duration_s for th in thermals])
        wind = (
            float(np.average([th.wind_north_mps for th in thermals], weights=weights)),
            float(np.average([th.wind_east_mps for th in thermals], weights=weights)),
        )
    start = track.start_utc_s if math.isfinite(track.start_utc_s) else None
    return ViewSource(
        track.name,
        "igc",
        track.time_s,
        track.north_m,
        track.east_m,
        track.height_m,
        wind_ne_mps=wind,
        thermals=marked,
        start_utc_s=start,
    )


def _columns(path: Path) -> dict[str, Any]:
    """A .npz's arrays or a CSV's columns (numbers as float arrays, text as lists)."""
    if path.suffix == ".npz":
        with np.load(path) as data:
            return {k: data[k] for k in data.files}
    with open(path, newline="", encoding="utf-8") as fh:
        rows = list(csv.DictReader(fh))
    if not rows:
        raise TrackError(f"{path}: no rows")
    out: dict[str, Any] = {}
    for key in rows[0]:
        values = [r[key] for r in rows]
        try:
            out[key] = np.array([float(v) if v not in ("", None) else math.nan for v in values])
        except ValueError:
            out[key] = values
    return out


def flight_file_source(path: Path, bridge_velocity: str = "air") -> ViewSource:
    """A trajectory file, a SITL log or a bridge decision log as a source."""
    columns = _columns(path)
    commands = {"bank_cmd_rad": "cmd_bank_rad", "alpha_cmd_rad": "cmd_alpha_rad"}
    if "kind" in columns and "vehicle_time_s" in columns:  # bridge log: no positions, dead-reckoned
        flight = read_flight(path, bridge_velocity)
        decision = np.array([k == "decision" for k in columns["kind"]])
        times = np.asarray(columns["vehicle_time_s"], float)[decision]
        rows = np.clip(np.searchsorted(times, flight.time_s), 0, len(times) - 1)
        series = {
            "time_s": flight.time_s,
            "north_m": flight.north_m,
            "east_m": flight.east_m,
            "height_m": flight.height_m,
            "bank_rad": flight.roll_rad,
            "alpha_rad": flight.alpha_rad,
            **{k: np.asarray(columns[c], float)[decision][rows] for k, c in commands.items() if c in columns},
        }
        for key in ("climb_mps", "wind_north_mps", "wind_east_mps"):
            series[key] = np.asarray(columns[key], float)[decision][rows]
        kind = "bridge"
    else:
        series = {**columns, **{k: columns[c] for k, c in commands.items() if c in columns}}
        kind = "sitl" if "mode" in columns else "trajectory"
    source = from_trajectory(series, path.stem, kind=kind)
    if "wind_north_mps" in series and "wind_east_mps" in series:
        wn, we = (float(np.nanmean(series[k])) for k in ("wind_north_mps", "wind_east_mps"))
        source.wind_ne_mps = (wn, we) if math.isfinite(wn) and math.isfinite(we) else None
    return source


def plant_flight_source(label: str, flight: Any, atmosphere: Any) -> ViewSource:
    """A flight of ``thermalsoar compare`` (plant states and the commands held), with the
    centre, lean and profile of the atmosphere it flew in."""
    # lazy: loads numba, which importing this module does not need
    from thermalsoar.training.analysis.compare_flights import aero_alpha_rad

    states = flight.states
    t, h = np.array([s.time_s for s in states]), np.array([s.height_m for s in states])
    n, e = np.array([s.north_m for s in states]), np.array([s.east_m for s in states])
    centres = np.array([atmosphere.centre_ne_m(z, time) for z, time in zip(h, t)])
    columns = {
        "time_s": t,
        "north_m": n,
        "east_m": e,
        "height_m": h,
        "climb_mps": [s.climb_mps for s in states],
        "bank_rad": [s.bank_rad for s in states],
        "alpha_rad": [aero_alpha_rad(s) for s in states],
        "bank_cmd_rad": [c[0] for c in flight.commanded],
        "alpha_cmd_rad": [c[1] for c in flight.commanded],
        "centre_north_m": centres[:, 0],
        "centre_east_m": centres[:, 1],
        "distance_m": np.hypot(n - centres[:, 0], e - centres[:, 1]),
    }
    return from_trajectory(columns, label, atmosphere=atmosphere, kind="compare")
