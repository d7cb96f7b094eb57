"""``thermalsoar metrics``: v_base, v_opt and the optimal circle for a glider and thermal."""

from __future__ import annotations

import argparse
import math
from typing import Any

from thermalsoar.envs.aero import GLIDER_PRESETS, glider_preset
from thermalsoar.envs.atmosphere import ThermalConfig
from thermalsoar.envs.errors import ConfigError
from thermalsoar.envs.metrics import efficiency_bounds
from thermalsoar.envs.validation import check_number
from thermalsoar.training.json_io import dumps


def _run(args: argparse.Namespace) -> int:
    # the ranges the env accepts for its start height and limits (EnvConfig)
    check_number("--height-m", args.height_m, 0.0, 10000.0, low_open=True)
    check_number("--bank-limit-deg", args.bank_limit_deg, 0.0, 80.0, low_open=True)
    check_number("--alpha-limit-deg", args.alpha_limit_deg, 0.0, 45.0, low_open=True)
    glider = glider_preset(args.glider)
    thermal = ThermalConfig(w_star_mps=args.w_star_mps, z_star_m=args.z_star_m)
    if args.height_m > thermal.z_star_m:  # the updraft profile is defined up to the inversion only
        raise ConfigError(
            f"--height-m must be in (0, {thermal.z_star_m:g}] m, at most the thermal's top "
            f"z* (--z-star-m), got {args.height_m:g}"
        )
    b = efficiency_bounds(
        glider, thermal, args.height_m, math.radians(args.bank_limit_deg), math.radians(args.alpha_limit_deg)
    )
    result = {
        "glider": {
            "name": glider.name,
            "mass_kg": glider.mass_kg,
            "span_m": glider.span_m,
            "wing_area_m2": glider.wing_area_m2,
            "aspect_ratio": glider.aspect_ratio,
        },
        "thermal": {"w_star_mps": thermal.w_star_mps, "z_star_m": thermal.z_star_m, "height_m": args.height_m},
        "v_base_mps": b.v_base_mps,
        "v_opt_mps": b.v_opt_mps,
        "best_glide": b.glide.as_dict(),
        "best_circle": b.circle.as_dict(),
    }
    if args.json:
        print(dumps(result, indent=2, default=str))
        return 0
    c, g = b.circle, b.glide
    print(
        f"glider {glider.name}: m {glider.mass_kg} kg, b {glider.span_m:.2f} m, S {glider.wing_area_m2:.3f} m^2, "
        f"AR {glider.aspect_ratio:.2f}"
    )
    print(f"thermal w* {thermal.w_star_mps} m/s, z* {thermal.z_star_m} m, at {args.height_m} m")
    print(
        f"v_base = {b.v_base_mps:+.3f} m/s  (straight glide: AoA {math.degrees(g.alpha_rad):.2f} deg, "
        f"V {g.airspeed_mps:.2f} m/s)"
    )
    print(
        f"v_opt  = {b.v_opt_mps:+.3f} m/s  (bank {math.degrees(c.bank_rad):.2f} deg, AoA "
        f"{math.degrees(c.alpha_rad):.2f} deg, V {c.airspeed_mps:.2f} m/s, radius {c.radius_m:.1f} m, "
        f"still-air sink {c.sink_mps:+.3f} m/s)"
    )
    return 0


def add_parser(subparsers: Any) -> None:
    p = subparsers.add_parser("metrics", help="print v_base, v_opt and the optimal circle")
    p.add_argument("--glider", default="nominal", choices=sorted(GLIDER_PRESETS))
    p.add_argument("--w-star-mps", type=float, default=5.0)
    p.add_argument("--z-star-m", type=float, default=2000.0)
    p.add_argument("--height-m", type=float, default=500.0)
    p.add_argument("--bank-limit-deg", type=float, default=50.0)
    p.add_argument("--alpha-limit-deg", type=float, default=30.0)
    p.add_argument("--json", action="store_true", help="print JSON instead of text")
    p.set_defaults(func=_run)
