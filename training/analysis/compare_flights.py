"""Flights of one plant for the plant comparison: start, fly, summarise, sample.

The pieces :mod:`thermalsoar.training.analysis.compare` puts together: which plants exist and how
they are built, the equivalent start of each formulation (:func:`equivalent_initial`, the
reason is in :mod:`~thermalsoar.training.analysis.compare`), one flight under a command sequence
or a state callback, and its summary and plotted time series. The AoA reported is the one
the wing meets (:func:`aero_alpha_rad`), which is where the point-mass "paper"
formulation departs from the others.
"""

from __future__ import annotations

import dataclasses
import itertools
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from thermalsoar.envs.aero import vulture_glider
from thermalsoar.envs.atmosphere import Atmosphere
from thermalsoar.envs.errors import ConfigError, PlantDivergedError
from thermalsoar.envs.plant import InitialCondition, Plant, PlantState
from thermalsoar.envs.pointmass import PointMassPlant

Commands = Sequence[tuple[float, float, float]] | Callable[[PlantState], tuple[float, float]]
#: plant names, in report order (JSBSim, when flown, is the reference of the differences)
PLANT_KINDS = ("jsbsim", "air", "paper")
LABELS = {"jsbsim": "jsbsim", "air": "pointmass-air", "paper": "pointmass-paper"}
IN_THERMAL_M = 80.0


@dataclass(frozen=True)
class FlightSummary:
    """What one plant did: figures over the flight after ``settle_s`` (the AoAs in deg)."""

    plant: str
    duration_s: float
    mean_climb_mps: float
    height_change_m: float
    mean_airspeed_mps: float
    mean_aero_alpha_deg: float
    mean_commanded_alpha_deg: float
    mean_circling_radius_m: float
    mean_distance_to_centre_m: float
    time_in_thermal_frac: float
    ended_by: str


@dataclass
class PlantFlight:
    """One plant's flight: the states, the (bank, AoA) commanded while reaching each state
    (the first: the initial commands) and why it ended."""

    states: list[PlantState]
    commanded: list[tuple[float, float]]
    ended: str
    #: the atmosphere it flew in, where it is not the report's (an env's own)
    atmosphere: Atmosphere | None = None


def aero_alpha_rad(state: PlantState) -> float:
    """The AoA the wing meets: ``aero_alpha_rad`` where the plant sets it, else ``alpha_rad``."""
    return state.aero_alpha_rad if math.isfinite(state.aero_alpha_rad) else state.alpha_rad


def plant_kinds(plants: Sequence[str] | None) -> list[str]:
    """Validated plant names in the order given, duplicates dropped (None: all three)."""
    names = list(PLANT_KINDS) if plants is None else list(dict.fromkeys(plants))
    bad = [p for p in names if p not in PLANT_KINDS]
    if bad or not names:
        raise ConfigError(
            f"plants must be a non-empty list of names from {list(PLANT_KINDS)}, got {list(plants or [])}"
        )
    return names


def make_plants(plants: Sequence[str] | None = None) -> dict[str, Plant]:
    """The named plants with the vulture glider (the JSBSim aircraft's), by report label."""
    out: dict[str, Plant] = {}
    for kind in plant_kinds(plants):
        if kind == "jsbsim":
            # lazy: loads JSBSim, which importing this module does not need
            from thermalsoar.envs.jsbsim_plant import JSBSimPlant

            out[LABELS[kind]] = JSBSimPlant()
        else:
            out[LABELS[kind]] = PointMassPlant(vulture_glider(), dynamics=kind)
    return out


def equivalent_initial(initial: InitialCondition, atmosphere: Atmosphere, dynamics: str | None) -> InitialCondition:
    """``initial`` (air-relative velocity) as the plant of formulation ``dynamics`` reads it.

    Only "paper" reads a ground velocity: it gets the air velocity plus the wind at the
    start point and time, so its air-relative velocity is the same as the other plants'.
    """
    if dynamics != "paper":
        return initial
    wn, we, wd = (
        float(c)
        for c in atmosphere.wind_ned_mps(initial.north_m, initial.east_m, initial.height_m, initial.time_s).reshape(3)
    )
    v, cg = initial.airspeed_mps, math.cos(initial.flight_path_rad)
    gn = v * cg * math.cos(initial.heading_rad) + wn
    ge = v * cg * math.sin(initial.heading_rad) + we
    gu = v * math.sin(initial.flight_path_rad) - wd
    speed = math.sqrt(gn * gn + ge * ge + gu * gu)
    return dataclasses.replace(
        initial, airspeed_mps=speed, flight_path_rad=math.asin(gu / speed), heading_rad=math.atan2(ge, gn)
    )


def _command_at(commands: Commands, t: float, state: PlantState) -> tuple[float, float]:
    if callable(commands):
        return commands(state)
    bank, alpha = commands[0][1], commands[0][2]
    for t_k, b_k, a_k in commands:
        if t_k <= t + 1e-9:
            bank, alpha = b_k, a_k
    return bank, alpha


def fly_plant(
    plant: Plant,
    initial: InitialCondition,
    atmosphere: Atmosphere,
    commands: Commands,
    duration_s: float,
    step_s: float = 1.0,
) -> PlantFlight:
    """Fly one plant from ``initial`` as given (see :func:`equivalent_initial`)."""
    state = plant.reset(initial, atmosphere)
    flight = PlantFlight([state], [(initial.bank_rad, initial.alpha_rad)], "time_limit")
    for _ in range(round(duration_s / step_s)):
        cmd = _command_at(commands, state.time_s - initial.time_s, state)
        plant.set_commands(*cmd)
        try:
            state = plant.advance(step_s)
        except PlantDivergedError:
            flight.ended = "diverged"
            break
        flight.states.append(state)
        flight.commanded.append((float(cmd[0]), float(cmd[1])))
        if state.ground_contact:
            flight.ended = "crash"  # the env's termination names (envs/vec_env.TERMINATIONS)
            break
        if state.pitch_loop:
            flight.ended = "instability"
            break
    return flight


def fly(
    plant: Plant,
    initial: InitialCondition,
    atmosphere: Atmosphere,
    commands: Commands,
    duration_s: float,
    step_s: float = 1.0,
) -> tuple[list[PlantState], str]:
    """Fly one plant; returns the states every ``step_s`` and why the flight ended."""
    flight = fly_plant(plant, initial, atmosphere, commands, duration_s, step_s)
    return flight.states, flight.ended


def circling_radius_m(states: Sequence[PlantState]) -> float:
    """Mean air-relative turn radius V cos(gamma) / |dchi/dt| over the flight (nan if it
    flew straight)."""
    radii = []
    for a, b in itertools.pairwise(states):
        dchi = math.atan2(math.sin(b.heading_rad - a.heading_rad), math.cos(b.heading_rad - a.heading_rad))
        rate = abs(dchi) / max(b.time_s - a.time_s, 1e-9)
        if rate > 0.02:
            radii.append(b.airspeed_mps * math.cos(b.flight_path_rad) / rate)
    return float(np.mean(radii)) if radii else float("nan")


def summarise(
    name: str,
    states: Sequence[PlantState],
    atmosphere: Atmosphere,
    ended: str,
    settle_s: float = 0.0,
    commanded_alpha_rad: Sequence[float] | None = None,
    in_thermal_m: float = IN_THERMAL_M,
) -> FlightSummary:
    """Figures of one flight over its samples after ``settle_s`` (all, if none are left)."""
    t0 = states[0].time_s
    keep = [i for i, s in enumerate(states) if s.time_s - t0 >= settle_s] or list(range(len(states)))
    kept = [states[i] for i in keep]
    span = max(kept[-1].time_s - kept[0].time_s, 1e-9)
    dist = np.array([float(atmosphere.distance_to_centre_m(s.north_m, s.east_m, s.height_m, s.time_s)) for s in kept])
    cmd = [commanded_alpha_rad[i] for i in keep] if commanded_alpha_rad is not None else [s.alpha_rad for s in kept]
    return FlightSummary(
        plant=name,
        duration_s=states[-1].time_s - t0,
        mean_climb_mps=(kept[-1].height_m - kept[0].height_m) / span,
        height_change_m=states[-1].height_m - states[0].height_m,
        mean_airspeed_mps=float(np.mean([s.airspeed_mps for s in kept])),
        mean_aero_alpha_deg=math.degrees(float(np.mean([aero_alpha_rad(s) for s in kept]))),
        mean_commanded_alpha_deg=math.degrees(float(np.mean(cmd))),
        mean_circling_radius_m=circling_radius_m(kept),
        mean_distance_to_centre_m=float(np.mean(dist)),
        time_in_thermal_frac=float(np.mean(dist <= in_thermal_m)),
        ended_by=ended,
    )


def series(flight: PlantFlight, atmosphere: Atmosphere) -> dict[str, list[float]]:
    """The plotted time series of one flight (angles in deg, track relative to the centre)."""
    rel_n, rel_e = [], []
    for s in flight.states:
        cn, ce = atmosphere.centre_ne_m(s.height_m, s.time_s)
        rel_n.append(s.north_m - cn)
        rel_e.append(s.east_m - ce)
    d = math.degrees
    return {
        "time_s": [s.time_s for s in flight.states],
        "rel_north_m": rel_n,
        "rel_east_m": rel_e,
        "height_m": [s.height_m for s in flight.states],
        "climb_mps": [s.climb_mps for s in flight.states],
        "airspeed_mps": [s.airspeed_mps for s in flight.states],
        "bank_deg": [d(s.bank_rad) for s in flight.states],
        "bank_cmd_deg": [d(c[0]) for c in flight.commanded],
        "aero_alpha_deg": [d(aero_alpha_rad(s)) for s in flight.states],
        "alpha_cmd_deg": [d(c[1]) for c in flight.commanded],
    }
