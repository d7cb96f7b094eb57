"""Fly one command sequence or one policy through JSBSim and both point-mass formulations.

The point-mass glider is what agents are trained on cheaply, in one of two formulations
(:mod:`thermalsoar.envs.pointmass_dynamics`): "air" (state and attitude air-relative,
as an aircraft's aerodynamic angles are) and "paper" (ground-relative, the paper's
published simulator). JSBSim adds attitude dynamics, an inner loop and a real atmosphere.
The report puts the three side by side in one thermal, so a user sees where the paper's
model departs from 6-DOF physics: the AoA the wing actually meets against the commanded
one, climb rate, airspeed, the track relative to the moving thermal centre and bank, with
per-plant summaries and their differences from the reference (JSBSim when flown):
``report.json``, ``report.md``, ``trajectories.png`` and the viewer page ``view.html``
(every plant's flight in 3-D, ``--no-view``: none).

Plants are chosen by name: "jsbsim", "air", "paper" (reported as ``jsbsim``,
``pointmass-air``, ``pointmass-paper``), or given as a ``{label: Plant}`` mapping.

Equivalent starts: every plant starts from the same physical state, i.e. the same
position and the same velocity *through the air* (speed, flight-path angle and course of
the air-relative velocity), with the same commands. JSBSim and "air" read an
:class:`InitialCondition` that way; "paper" reads its speed, flight path and heading as
those of the ground velocity, so it is given the air velocity plus the wind (horizontal
wind and updraft) at the start point and time (:func:`equivalent_initial`). The attitude
cannot be equal as well: "paper" sets the commanded AoA about the ground velocity, so its
wing meets the air at another AoA from the first instant, which is the point of the report.

Commands are either a list of ``(time_s, bank_rad, alpha_rad)`` steps (each held until
the next) or a callable ``policy(state) -> (bank_rad, alpha_rad)`` evaluated once per
``step_s``. Figures are drawn by :func:`thermalsoar.training.evaluation.plots.compare_figure`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import asdict
from pathlib import Path
from typing import Any

import numpy as np

from thermalsoar.envs.atmosphere import Atmosphere
from thermalsoar.envs.config import EnvConfig
from thermalsoar.envs.errors import ConfigError
from thermalsoar.envs.plant import InitialCondition, Plant
from thermalsoar.envs.soaring_env import ThermalSoaringEnv
from thermalsoar.envs.starts import sample_start
from thermalsoar.training.analysis.compare_flights import (
    LABELS,
    PLANT_KINDS,
    Commands,
    FlightSummary,
    PlantFlight,
    equivalent_initial,
    fly,
    fly_plant,
    make_plants,
    plant_kinds,
    series,
    summarise,
)
from thermalsoar.training.analysis.view_sources import plant_flight_source
from thermalsoar.training.episodes import episode_seed, run_episode
from thermalsoar.training.json_io import dumps
from thermalsoar.training.outputs import clear_outputs
from thermalsoar.training.policies.agent_world import world_options
from thermalsoar.training.policies.policy import load_policy
from thermalsoar.training.view_page import write_page

__all__ = [
    "LABELS",
    "PLANT_KINDS",
    "FlightSummary",
    "PlantFlight",
    "compare_plants",
    "compare_policy",
    "equivalent_initial",
    "fly",
    "make_plants",
    "write_report",
]


#: the fixed commands flown without --agent, deg
DEFAULT_BANK_DEG = 30.0
DEFAULT_ALPHA_DEG = 12.0
#: what write_report writes (cleared before it writes again)
OUTPUT_PATTERNS = ("report.json", "report.md", "trajectories.png", "view.html")


def _check_times(duration_s: float, step_s: float) -> None:
    if not (isinstance(duration_s, (int, float)) and 1.0 <= duration_s <= 3600.0):
        raise ConfigError(f"duration_s must be in [1, 3600] s, got {duration_s!r}")
    if not (isinstance(step_s, (int, float)) and 0.01 <= step_s <= 10.0):
        raise ConfigError(f"step_s must be in [0.01, 10] s, got {step_s!r}")


def compare_plants(
    commands: Commands,
    out_dir: str | Path,
    initial: InitialCondition | None = None,
    atmosphere: Atmosphere | None = None,
    duration_s: float = 60.0,
    step_s: float = 1.0,
    settle_s: float = 10.0,
    plants: dict[str, Plant] | Sequence[str] | None = None,
    view: bool = True,
) -> dict[str, Any]:
    """Fly ``commands`` through the plants from one physical start; write the report.

    ``initial`` is read as air-relative and converted for "paper" plants
    (:func:`equivalent_initial`). ``plants``: names from :data:`PLANT_KINDS` (default
    all three, vulture glider) or a ``{label: Plant}`` mapping (the caller closes those).
    Returns the report (as written to report.json).
    """
    _check_times(duration_s, step_s)
    if not callable(commands) and not commands:
        raise ConfigError("commands must be a non-empty list of (time, bank, alpha) or a callable")
    initial = initial if initial is not None else InitialCondition()
    atmosphere = atmosphere if atmosphere is not None else Atmosphere()
    own = not isinstance(plants, dict)
    chosen = make_plants(plants) if own else plants
    flights: dict[str, PlantFlight] = {}
    try:
        for name, plant in chosen.items():
            start = equivalent_initial(initial, atmosphere, getattr(plant, "dynamics", None))
            flights[name] = fly_plant(plant, start, atmosphere, commands, duration_s, step_s)
    finally:
        if own:
            for plant in chosen.values():
                plant.close()
    return write_report(Path(out_dir), flights, atmosphere, initial, duration_s, settle_s, view)


def write_report(
    out: Path,
    flights: dict[str, PlantFlight],
    atmosphere: Atmosphere,
    initial: InitialCondition,
    duration_s: float,
    settle_s: float = 10.0,
    view: bool = True,
) -> dict[str, Any]:
    """Summarise flights already flown; write report.json, report.md, trajectories.png
    and (with ``view``) view.html.

    ``differences`` holds each plant minus the reference (JSBSim if flown, else the
    first); with exactly two plants ``difference`` is the last minus the first, as before.
    """
    out.mkdir(parents=True, exist_ok=True)
    clear_outputs(out, OUTPUT_PATTERNS)  # an earlier comparison's page never stays beside this report
    atm = {n: f.atmosphere if f.atmosphere is not None else atmosphere for n, f in flights.items()}
    summaries = {
        n: summarise(n, f.states, atm[n], f.ended, settle_s, [c[1] for c in f.commanded]) for n, f in flights.items()
    }
    names = list(summaries)
    ref = "jsbsim" if "jsbsim" in summaries else names[0]
    differences = {f"{n} - {ref}": _diff(summaries[ref], summaries[n]) for n in names if n != ref}
    difference = (
        {"of": f"{names[-1]} - {names[0]}", **_diff(summaries[names[0]], summaries[names[-1]])}
        if len(names) == 2
        else {}
    )
    report = {
        "initial": asdict(initial),
        "starts": {n: asdict(f.states[0]) for n, f in flights.items()},
        "wind_mps": atmosphere.mean_wind_mps,
        "thermal": asdict(atmosphere.config),
        "duration_s": duration_s,
        "settle_s": settle_s,
        "reference": ref,
        "summaries": {n: asdict(s) for n, s in summaries.items()},
        "differences": differences,
        "difference": difference,
        "series": {n: series(f, atm[n]) for n, f in flights.items()},
        "trajectories": {n: [asdict(s) for s in f.states] for n, f in flights.items()},
    }
    (out / "report.json").write_text(dumps(report, indent=1))
    # lazy: loads matplotlib, which importing this module does not need
    from thermalsoar.training.evaluation.plots import compare_figure

    compare_figure(report, out / "trajectories.png")
    (out / "report.md").write_text(_markdown(report))
    if view:
        write_page(
            [plant_flight_source(n, f, atm[n]) for n, f in flights.items()],
            out / "view.html",
            f"compare: u = {atmosphere.mean_wind_mps:g} m/s",
        )
    return report


def _diff(a: FlightSummary, b: FlightSummary) -> dict[str, float]:
    da, db = asdict(a), asdict(b)
    return {k: db[k] - da[k] for k in da if isinstance(da[k], float)}


def _markdown(report: dict[str, Any]) -> str:
    summaries = report["summaries"]
    fields = [k for k in next(iter(summaries.values())) if k != "plant"]
    lines = [
        f"# Plant comparison at u = {report['wind_mps']:g} m/s",
        "",
        "| figure | " + " | ".join(summaries) + " |",
        "|---|" + "---|" * len(summaries),
    ]
    for f in fields:
        cells = [f"{s[f]:.3f}" if isinstance(s[f], float) else str(s[f]) for s in summaries.values()]
        lines.append(f"| {f} | " + " | ".join(cells) + " |")
    for of, diff in report["differences"].items():
        lines += ["", f"Differences ({of}):", ""]
        lines += [f"- {k}: {v:+.3f}" for k, v in diff.items()]
    lines += ["", "![trajectories](trajectories.png)", ""]
    return "\n".join(lines)


def print_summaries(report: dict[str, Any], out: Path | None = None) -> None:
    """The per-plant table: climb, AoA the wing meets vs commanded, time in thermal, end."""
    print(f"u = {report['wind_mps']:g} m/s, figures after the first {report.get('settle_s', 0):g} s")
    print(
        f"{'plant':16s} {'climb':>8s} {'aero AoA':>9s} {'cmd AoA':>8s} {'in thermal':>10s} "
        f"{'radius':>7s} {'airspeed':>8s}  ended"
    )
    for name, s in report["summaries"].items():
        print(
            f"{name:16s} {s['mean_climb_mps']:+8.2f} {s['mean_aero_alpha_deg']:9.2f} "
            f"{s['mean_commanded_alpha_deg']:8.2f} {100 * s['time_in_thermal_frac']:9.0f}% "
            f"{s['mean_circling_radius_m']:7.1f} {s['mean_airspeed_mps']:8.1f}  {s['ended_by']}"
        )
    if out is not None:
        print(f"report written to {out}")


def _env_options(kind: str, base: dict[str, Any], observed_velocity: str) -> dict[str, Any]:
    """Env options of one plant for a policy trained with ``base``: the plant and
    formulation change, the sensor (observed velocity) stays the one it was trained on."""
    plant = "jsbsim" if kind == "jsbsim" else "pointmass"
    opts = {
        **base,
        "plant": plant,
        "dynamics": None if kind == "jsbsim" else kind,
        "observed_velocity": observed_velocity,
    }
    if base.get("plant", "pointmass") != plant:
        opts.pop("plant_options", None)  # options of the other plant's constructor
    return opts


def compare_policy(
    agent: str,
    out_dir: str | Path,
    wind_mps: float = 0.0,
    duration_s: float = 60.0,
    seed: int = 0,
    env_options: dict[str, Any] | None = None,
    settle_s: float = 10.0,
    plants: Sequence[str] | None = None,
    view: bool = True,
) -> dict[str, Any]:
    """Fly one policy (controller name or model .zip) through the env on each plant.

    Every episode uses the vulture glider, the same fixed wind and the start the env
    draws for episode 0 at this u from ``seed`` (the start ``fly`` and ``evaluate`` give
    it, :func:`~thermalsoar.training.episodes.episode_seed`), read as air-relative and passed
    to every plant as its equivalent (:func:`equivalent_initial`), so all start from one physical state. The policy sees
    each plant's own observations through the sensor it was trained with (the
    observed velocity of its run config), so the report shows how it transfers.
    """
    from gymnasium.utils import seeding

    _check_times(duration_s, 1.0)
    kinds = plant_kinds(plants)
    seed = episode_seed(seed, wind_mps, 0)  # the start of episode 0 of fly and evaluate at this u
    # the agent's own world, on the one aircraft all three plants fly (a change of glider is reported)
    base = world_options(
        agent, overrides={**(env_options or {}), "glider": "vulture"}, protocol={"episode_s": duration_s}
    )
    observed = EnvConfig().replace(**base).observed_velocity
    probe = EnvConfig().replace(**_env_options("air", base, observed))
    atmosphere, initial = sample_start(
        probe, seeding.np_random(seed)[0], probe.wind_range_mps, probe.start_distance_m, {"wind_mps": wind_mps}
    )
    flights: dict[str, PlantFlight] = {}
    for kind in kinds:
        env = ThermalSoaringEnv(**_env_options(kind, base, observed))
        try:
            policy = load_policy(agent, env.config)
            ic = equivalent_initial(initial, atmosphere, env.config.dynamics)
            start = {
                k: getattr(ic, k)
                for k in ("north_m", "east_m", "height_m", "heading_rad", "airspeed_mps", "flight_path_rad")
            }
            flight = PlantFlight([], [], "time_limit", None)

            def keep(obs: np.ndarray, info: dict[str, Any], env: Any = env, flight: PlantFlight = flight) -> None:
                if info["termination"] != "diverged":  # a diverged step leaves no state
                    flight.states.append(env.plant.state)
                    flight.commanded.append(tuple(info["commands_rad"][:2]))
                if info["termination"] not in (None, "time_limit"):
                    flight.ended = info["termination"]

            run_episode(env, policy, seed, {"wind_mps": wind_mps, "start": start}, keep)
            flight.atmosphere = env.atmosphere
            flights[LABELS[kind]] = flight
        finally:
            env.close()
    return write_report(Path(out_dir), flights, atmosphere, initial, duration_s, settle_s, view)
