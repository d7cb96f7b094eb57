"""Fly the same commands through the point-mass and the JSBSim plant and compare them.

The point-mass model is what the agent is trained on cheaply; the JSBSim glider adds
attitude dynamics, an inner loop and a real atmosphere (density falls with height). This
report shows how far apart the two are for one command sequence in one thermal: the
trajectories side by side, climb rate, circling radius and airspeed, per-plant
summaries and their differences (``report.json``, ``report.md``, ``trajectories.png``).

Commands are either a list of ``(time_s, bank_rad, alpha_rad)`` steps (each held until
the next) or a callable ``policy(state) -> (bank_rad, alpha_rad)`` evaluated once per
``step_s``. Plotting uses matplotlib's Agg backend and stays here, out of the plants.
"""

from __future__ import annotations

import argparse
import itertools
import json
import math
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

from thermalsoar.envs.aero import vulture_glider
from thermalsoar.envs.atmosphere import Atmosphere, ThermalConfig
from thermalsoar.envs.errors import ConfigError, PlantDivergedError
from thermalsoar.envs.plant import InitialCondition, Plant, PlantState
from thermalsoar.envs.pointmass import PointMassPlant

Commands = Sequence[tuple[float, float, float]] | Callable[[PlantState], tuple[float, float]]


@dataclass(frozen=True)
class FlightSummary:
    """What one plant did: figures over the whole flight (after ``settle_s``)."""

    plant: str
    duration_s: float
    mean_climb_mps: float
    height_change_m: float
    mean_airspeed_mps: float
    mean_circling_radius_m: float
    mean_distance_to_centre_m: float
    ended_by: str


def _command_at(commands: Commands, t: float, state: PlantState) -> tuple[float, float]:
    if callable(commands):
        return commands(state)
    bank, alpha = commands[0][1], commands[0][2]
    for t_k, b_k, a_k in commands:
        if t_k <= t + 1e-9:
            bank, alpha = b_k, a_k
    return bank, alpha


def fly(plant: Plant, initial: InitialCondition, atmosphere: Atmosphere, commands: Commands,
        duration_s: float, step_s: float = 1.0) -> tuple[list[PlantState], str]:
    """Fly one plant; returns the states every ``step_s`` and why the flight ended."""
    state = plant.reset(initial, atmosphere)
    states = [state]
    ended = "duration"
    for _ in range(round(duration_s / step_s)):
        plant.set_commands(*_command_at(commands, state.time_s - initial.time_s, state))
        try:
            state = plant.advance(step_s)
        except PlantDivergedError:
            ended = "diverged"
            break
        states.append(state)
        if state.ground_contact:
            ended = "ground"
            break
        if state.pitch_loop:
            ended = "pitch loop"
            break
    return states, ended


def circling_radius_m(states: Sequence[PlantState]) -> float:
    """Mean air-relative turn radius V cos(gamma) / |dchi/dt| over the flight (nan if it
    flew straight)."""
    radii = []
    for a, b in itertools.pairwise(states):
        dchi = math.atan2(math.sin(b.heading_rad - a.heading_rad),
                          math.cos(b.heading_rad - a.heading_rad))
        rate = abs(dchi) / max(b.time_s - a.time_s, 1e-9)
        if rate > 0.02:
            radii.append(b.airspeed_mps * math.cos(b.flight_path_rad) / rate)
    return float(np.mean(radii)) if radii else float("nan")


def summarise(name: str, states: Sequence[PlantState], atmosphere: Atmosphere, ended: str,
              settle_s: float = 0.0) -> FlightSummary:
    t0 = states[0].time_s
    kept = [s for s in states if s.time_s - t0 >= settle_s] or list(states)
    span = max(kept[-1].time_s - kept[0].time_s, 1e-9)
    dist = [float(atmosphere.distance_to_centre_m(s.north_m, s.east_m, s.height_m, s.time_s))
            for s in kept]
    return FlightSummary(
        plant=name,
        duration_s=states[-1].time_s - t0,
        mean_climb_mps=(kept[-1].height_m - kept[0].height_m) / span,
        height_change_m=states[-1].height_m - states[0].height_m,
        mean_airspeed_mps=float(np.mean([s.airspeed_mps for s in kept])),
        mean_circling_radius_m=circling_radius_m(kept),
        mean_distance_to_centre_m=float(np.mean(dist)),
        ended_by=ended,
    )


def _plot(out: Path, flights: dict[str, list[PlantState]]) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 2, figsize=(11, 8))
    for name, states in flights.items():
        t = [s.time_s for s in states]
        axes[0, 0].plot([s.east_m for s in states], [s.north_m for s in states], label=name)
        axes[0, 1].plot(t, [s.height_m for s in states], label=name)
        axes[1, 0].plot(t, [s.climb_mps for s in states], label=name)
        axes[1, 1].plot(t, [s.airspeed_mps for s in states], label=name)
    axes[0, 0].set(xlabel="east (m)", ylabel="north (m)", title="ground track")
    axes[0, 0].set_aspect("equal", adjustable="datalim")
    axes[0, 1].set(xlabel="time (s)", ylabel="height (m)", title="height")
    axes[1, 0].set(xlabel="time (s)", ylabel="climb rate (m/s)", title="climb rate")
    axes[1, 1].set(xlabel="time (s)", ylabel="airspeed (m/s)", title="airspeed")
    for ax in axes.flat:
        ax.grid(True, alpha=0.3)
        ax.legend()
    fig.tight_layout()
    path = out / "trajectories.png"
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def compare_plants(
    commands: Commands,
    out_dir: str | Path,
    initial: InitialCondition | None = None,
    atmosphere: Atmosphere | None = None,
    duration_s: float = 60.0,
    step_s: float = 1.0,
    settle_s: float = 10.0,
    plants: dict[str, Plant] | None = None,
) -> dict[str, Any]:
    """Fly ``commands`` through both plants and write the report to ``out_dir``.

    ``plants`` defaults to the point-mass vulture and ``JSBSimPlant()``. Returns the
    report (as written to report.json).
    """
    if not (isinstance(duration_s, (int, float)) and 1.0 <= duration_s <= 3600.0):
        raise ConfigError(f"duration_s must be in [1, 3600] s, got {duration_s!r}")
    if not (isinstance(step_s, (int, float)) and 0.01 <= step_s <= 10.0):
        raise ConfigError(f"step_s must be in [0.01, 10] s, got {step_s!r}")
    if not callable(commands) and not commands:
        raise ConfigError("commands must be a non-empty list of (time, bank, alpha) or a callable")
    initial = initial if initial is not None else InitialCondition()
    atmosphere = atmosphere if atmosphere is not None else Atmosphere()
    own = plants is None
    if plants is None:
        from thermalsoar.envs.jsbsim_plant import JSBSimPlant

        plants = {"pointmass": PointMassPlant(vulture_glider()), "jsbsim": JSBSimPlant()}
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    flights: dict[str, list[PlantState]] = {}
    summaries: dict[str, FlightSummary] = {}
    try:
        for name, plant in plants.items():
            states, ended = fly(plant, initial, atmosphere, commands, duration_s, step_s)
            flights[name] = states
            summaries[name] = summarise(name, states, atmosphere, ended, settle_s)
    finally:
        if own:
            for plant in plants.values():
                plant.close()
    return write_report(out, flights, summaries, initial, atmosphere, duration_s)


def write_report(out: Path, flights: dict[str, list[PlantState]], summaries: dict[str, FlightSummary],
                 initial: InitialCondition, atmosphere: Atmosphere, duration_s: float) -> dict[str, Any]:
    """Write report.json, report.md and trajectories.png for flights already flown."""
    names = list(summaries)
    diff: dict[str, float] = {}
    if len(names) == 2:
        a, b = (asdict(summaries[n]) for n in names)
        diff = {k: b[k] - a[k] for k in a if isinstance(a[k], float)}
    report = {
        "initial": asdict(initial),
        "wind_mps": atmosphere.mean_wind_mps,
        "thermal": asdict(atmosphere.config),
        "duration_s": duration_s,
        "summaries": {n: asdict(s) for n, s in summaries.items()},
        "difference": {"of": f"{names[-1]} - {names[0]}", **diff} if diff else {},
        "trajectories": {n: [asdict(s) for s in states] for n, states in flights.items()},
    }
    (out / "report.json").write_text(json.dumps(report, indent=1))
    _plot(out, flights)
    (out / "report.md").write_text(_markdown(summaries, report["difference"]))
    return report


def compare_policy(
    agent: str,
    out_dir: str | Path,
    wind_mps: float = 0.0,
    duration_s: float = 60.0,
    seed: int = 0,
    env_options: dict[str, Any] | None = None,
    settle_s: float = 10.0,
) -> dict[str, Any]:
    """Fly one policy (controller name or model .zip) through the env on both plants.

    Both episodes use the vulture glider, the same seed (so the same start, heading and
    thermal) and the same fixed wind; the policy sees each plant's own observations, so
    the report shows how a policy transfers between the plants.
    """
    from thermalsoar.envs.soaring_env import ThermalSoaringEnv
    from thermalsoar.training.policy import env_options_for, load_policy

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    options = {**env_options_for(agent), **(env_options or {}), "glider": "vulture", "episode_s": duration_s}
    flights: dict[str, list[PlantState]] = {}
    summaries: dict[str, FlightSummary] = {}
    initial = InitialCondition()
    atmosphere = Atmosphere()
    for name in ("pointmass", "jsbsim"):
        env = ThermalSoaringEnv(**{**options, "plant": name})
        policy = load_policy(agent, env.config)
        obs, info = env.reset(seed=seed, options={"wind_mps": wind_mps})
        states = [env.plant.state]
        done, ended = False, "duration"
        while not done:
            obs, _, terminated, truncated, info = env.step(policy(obs, info))
            done = terminated or truncated
            if info["termination"] != "diverged":
                states.append(env.plant.state)
            if terminated:
                ended = info["termination"]
        s0 = states[0]
        initial = InitialCondition(north_m=s0.north_m, east_m=s0.east_m, height_m=s0.height_m,
                                   airspeed_mps=s0.airspeed_mps, flight_path_rad=s0.flight_path_rad,
                                   heading_rad=s0.heading_rad, bank_rad=s0.bank_rad, alpha_rad=s0.alpha_rad)
        atmosphere = env.atmosphere
        flights[name] = states
        summaries[name] = summarise(name, states, atmosphere, ended, settle_s)
        env.close()
    return write_report(out, flights, summaries, initial, atmosphere, duration_s)


def _markdown(summaries: dict[str, FlightSummary], diff: dict[str, Any]) -> str:
    fields = [k for k in asdict(next(iter(summaries.values()))) if k != "plant"]
    lines = ["# Point-mass vs JSBSim", "", "| figure | " + " | ".join(summaries) + " |",
             "|---|" + "---|" * len(summaries)]
    for f in fields:
        cells = []
        for s in summaries.values():
            v = getattr(s, f)
            cells.append(f"{v:.3f}" if isinstance(v, float) else str(v))
        lines.append(f"| {f} | " + " | ".join(cells) + " |")
    if diff:
        lines += ["", f"Differences ({diff['of']}):", ""]
        lines += [f"- {k}: {v:+.3f}" for k, v in diff.items() if k != "of"]
    lines += ["", "![trajectories](trajectories.png)", ""]
    return "\n".join(lines)


# -- command line ------------------------------------------------------------------------
def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Register ``compare`` on an argparse subparsers object."""
    p = subparsers.add_parser(
        "compare", help="fly the same commands through the point-mass and the JSBSim plant",
        description=__doc__.splitlines()[0],
    )
    p.add_argument("--wind-mps", type=float, default=0.0, help="mean wind u (m/s)")
    p.add_argument("--bank-deg", type=float, default=30.0, help="constant commanded bank")
    p.add_argument("--alpha-deg", type=float, default=12.0, help="constant commanded AoA")
    p.add_argument("--duration-s", type=float, default=60.0)
    p.add_argument("--out", type=Path, default=Path("compare_out"), help="report folder")
    p.add_argument("--seed", type=int, default=0, help="seed of the start heading")
    p.add_argument("--agent", default=None,
                   help="fly this policy through the env on both plants instead of fixed commands "
                        "('circling', 'straight' or a model .zip; random start from --seed)")
    p.set_defaults(func=run_compare)
    return p


def run_compare(args: argparse.Namespace) -> int:
    """Circle from a random heading, 25 m from the thermal's start, at a fixed bank/AoA
    (or, with --agent, fly that policy through the env on both plants)."""
    if args.agent:
        report = compare_policy(args.agent, args.out, args.wind_mps, args.duration_s, args.seed)
        _print_summaries(report, args.out)
        return 0
    if not -50.0 <= args.bank_deg <= 50.0:
        raise ConfigError(f"--bank-deg must be in [-50, 50], got {args.bank_deg}")
    if not -5.0 <= args.alpha_deg <= 30.0:
        raise ConfigError(f"--alpha-deg must be in [-5, 30], got {args.alpha_deg}")
    rng = np.random.default_rng(args.seed)
    heading = float(rng.uniform(0.0, 2.0 * math.pi))
    side = math.copysign(1.0, args.bank_deg) if args.bank_deg else 1.0
    # start 25 m from the centre with the centre on the inside of the turn
    north = -25.0 * side * math.cos(heading + math.pi / 2)
    east = -25.0 * side * math.sin(heading + math.pi / 2)
    bank, alpha = math.radians(args.bank_deg), math.radians(args.alpha_deg)
    initial = InitialCondition(north_m=north, east_m=east, heading_rad=heading,
                               airspeed_mps=12.0, bank_rad=bank, alpha_rad=alpha)
    atm = Atmosphere(ThermalConfig(), wind_mps=args.wind_mps)
    report = compare_plants([(0.0, bank, alpha)], args.out, initial, atm, args.duration_s)
    _print_summaries(report, args.out)
    return 0


def _print_summaries(report: dict[str, Any], out: Path) -> None:
    for name, s in report["summaries"].items():
        print(f"{name:10s} climb {s['mean_climb_mps']:+.2f} m/s  radius "
              f"{s['mean_circling_radius_m']:.1f} m  airspeed {s['mean_airspeed_mps']:.1f} m/s"
              f"  ({s['ended_by']})")
    print(f"report written to {out}")
