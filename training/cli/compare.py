"""Fly one command sequence or one policy through JSBSim and both point-mass formulations.

The command line of :mod:`thermalsoar.training.analysis.compare` (``thermalsoar compare``):
fixed commands from a random start 25 m from the thermal's centre, or ``--agent``'s policy
through the env on each plant.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path
from typing import Any

import numpy as np

from thermalsoar.envs.atmosphere import Atmosphere, ThermalConfig
from thermalsoar.envs.errors import ConfigError
from thermalsoar.envs.plant import InitialCondition
from thermalsoar.training.analysis.compare import (
    DEFAULT_ALPHA_DEG,
    DEFAULT_BANK_DEG,
    PLANT_KINDS,
    compare_plants,
    compare_policy,
    print_summaries,
)
from thermalsoar.training.outputs import default_out
from thermalsoar.training.policies.agent_world import agent_name, check_winds


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Register ``compare`` on an argparse subparsers object."""
    p = subparsers.add_parser(
        "compare",
        help="fly the same commands or policy through JSBSim and the point-mass 'air' and 'paper' models",
        description=__doc__.splitlines()[0],
    )
    p.add_argument("--wind-mps", type=float, default=0.0, help="mean wind u (m/s)")
    p.add_argument(
        "--bank-deg",
        type=float,
        default=None,
        help=f"constant commanded bank (default {DEFAULT_BANK_DEG:g}; not with --agent)",
    )
    p.add_argument(
        "--alpha-deg",
        type=float,
        default=None,
        help=f"constant commanded AoA (default {DEFAULT_ALPHA_DEG:g}; not with --agent)",
    )
    p.add_argument("--duration-s", type=float, default=60.0)
    p.add_argument(
        "--out", type=Path, default=None, help="report folder (default runs/compare/AGENT, or runs/compare/commands)"
    )
    p.add_argument("--seed", type=int, default=0, help="seed of the start heading")
    p.add_argument(
        "--plants",
        nargs="+",
        choices=PLANT_KINDS,
        default=list(PLANT_KINDS),
        help="which to fly: JSBSim and the point-mass formulations 'air' and 'paper' (default: all)",
    )
    p.add_argument("--no-view", action="store_true", help="no viewer page (view.html) beside the figure")
    p.add_argument(
        "--agent",
        default=None,
        help="fly this policy through the env on each plant instead of fixed commands "
        "('circling', 'straight' or a model .zip; random start from --seed)",
    )
    p.set_defaults(func=run_compare)
    return p


def run_compare(args: argparse.Namespace) -> int:
    """Circle from a random heading, 25 m from the thermal's start, at a fixed bank/AoA
    (or, with --agent, fly that policy through the env on each plant)."""
    (args.wind_mps,) = check_winds([args.wind_mps], args.agent, "--wind-mps")
    if args.agent:
        given = [
            flag
            for flag, value in (("--bank-deg", args.bank_deg), ("--alpha-deg", args.alpha_deg))
            if value is not None
        ]
        if given:
            raise ConfigError(
                f"{' and '.join(given)} set the fixed commands flown without --agent; with --agent "
                f"{args.agent} the policy commands bank and AoA"
            )
        out = args.out or default_out("compare", agent_name(args.agent))
        report = compare_policy(
            args.agent, out, args.wind_mps, args.duration_s, args.seed, plants=args.plants, view=not args.no_view
        )
        print_summaries(report, out)
        return 0
    args.out = args.out or default_out("compare", "commands")
    args.bank_deg = DEFAULT_BANK_DEG if args.bank_deg is None else args.bank_deg
    args.alpha_deg = DEFAULT_ALPHA_DEG if args.alpha_deg is None else args.alpha_deg
    if args.seed < 0:
        raise ConfigError(f"--seed must be >= 0, got {args.seed}")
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
    initial = InitialCondition(
        north_m=north, east_m=east, heading_rad=heading, airspeed_mps=12.0, bank_rad=bank, alpha_rad=alpha
    )
    atm = Atmosphere(ThermalConfig(), wind_mps=args.wind_mps)
    report = compare_plants(
        [(0.0, bank, alpha)], args.out, initial, atm, args.duration_s, plants=args.plants, view=not args.no_view
    )
    print_summaries(report, args.out)
    return 0
