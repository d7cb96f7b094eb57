"""``thermalsoar sitl``: run the project's SITL vehicle on a MAVLink port.

Also runnable as ``python -m thermalsoar.hil.sitl_cli`` (same options).
"""

from __future__ import annotations

import argparse
import contextlib
import logging
import math
import signal
import sys
from collections.abc import Sequence
from typing import Any

from thermalsoar.envs.atmosphere import Atmosphere
from thermalsoar.envs.config import PLANTS, EnvConfig
from thermalsoar.envs.errors import ConfigError, SoaringError
from thermalsoar.envs.plant import InitialCondition
from thermalsoar.envs.soaring_env import make_plant
from thermalsoar.envs.units import DEFAULT_ORIGIN, deg_to_rad
from thermalsoar.hil import ardupilot as ap

DEFAULT_LISTEN = "udpin:127.0.0.1:14550"


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--plant", choices=PLANTS, default="jsbsim", help="flight model (default: jsbsim, the vulture-like glider)"
    )
    p.add_argument(
        "--glider",
        choices=("nominal", "vulture"),
        default=None,
        help="point-mass glider (default as the env: nominal on pointmass)",
    )
    p.add_argument(
        "--dynamics",
        choices=("air", "paper"),
        default="air",
        help="point-mass formulation (default air: an aircraft holds its attitude about the "
        "air-relative velocity, as the bridge's commands assume; paper: the paper's model)",
    )
    p.add_argument(
        "--thermal-drift",
        choices=("wind", "anchored", "mountain", "speed"),
        default="wind",
        help="how the thermal's base moves (default: with the wind)",
    )
    p.add_argument(
        "--wind-profile",
        choices=("uniform", "power", "log"),
        default="uniform",
        help="horizontal wind against height (default uniform)",
    )
    p.add_argument(
        "--listen",
        default=DEFAULT_LISTEN,
        help=f"MAVLink endpoint, pymavlink syntax (udpin:/tcpin:/udpout:), default {DEFAULT_LISTEN}",
    )
    p.add_argument("--speedup", type=float, default=1.0, help="simulated seconds per wall second")
    p.add_argument("--duration-s", type=float, default=None, help="stop after this much simulated time")
    p.add_argument("--wind-mps", type=float, default=0.0, help="horizontal wind towards +north, m/s")
    p.add_argument("--w-star-mps", "--w-star", dest="w_star", type=float, default=5.0, help="thermal strength w*, m/s")
    p.add_argument("--z-star-m", "--z-star", dest="z_star", type=float, default=2000.0, help="thermal height z*, m")
    p.add_argument(
        "--lean-m-per-m",
        "--lean",
        dest="lean",
        type=float,
        default=0.0,
        help="chimney lean, m downwind per m of height",
    )
    p.add_argument(
        "--gust-std-mps", "--gust-std", dest="gust_std", type=float, default=0.0, help="gust standard deviation, m/s"
    )
    p.add_argument("--seed", type=int, default=0, help="gust random seed")
    p.add_argument(
        "--start-north-m",
        "--start-north",
        dest="start_north",
        type=float,
        default=-100.0,
        help="start north of the thermal base, m",
    )
    p.add_argument(
        "--start-east-m",
        "--start-east",
        dest="start_east",
        type=float,
        default=0.0,
        help="start east of the thermal base, m",
    )
    p.add_argument(
        "--start-height-m", "--start-height", dest="start_height", type=float, default=500.0, help="start height, m"
    )
    p.add_argument("--heading-deg", type=float, default=0.0, help="start heading (air-relative course), deg")
    p.add_argument(
        "--airspeed-mps", "--airspeed", dest="airspeed", type=float, default=15.0, help="start airspeed, m/s"
    )
    p.add_argument("--flight-path-deg", type=float, default=-5.0, help="start flight-path angle, deg")
    p.add_argument("--mode", choices=("MANUAL", "CIRCLE", "FBWA", "GUIDED"), default="FBWA", help="initial flight mode")
    p.add_argument(
        "--fallback-alpha-deg",
        type=float,
        default=6.0,
        help="AoA flown wings level when no attitude target is in force (param FBWA_AOA_DEG)",
    )
    p.add_argument(
        "--roll-limit-deg",
        type=float,
        default=45.0,
        help="ArduPlane's ROLL_LIMIT_DEG: GUIDED roll targets are clipped to it (scaled by cos pitch)",
    )
    p.add_argument(
        "--pitch-max-deg",
        type=float,
        default=20.0,
        help="ArduPlane's PTCH_LIM_MAX_DEG: GUIDED pitch targets are clipped to it",
    )
    p.add_argument(
        "--pitch-min-deg", type=float, default=-25.0, help="ArduPlane's PTCH_LIM_MIN_DEG (scaled by |cos roll|)"
    )
    p.add_argument(
        "--legacy-limit-params",
        action="store_true",
        help="publish the limits as LIM_ROLL_CD, LIM_PITCH_MAX, LIM_PITCH_MIN (centidegrees, ArduPlane 4.4 and older)",
    )
    p.add_argument(
        "--telemetry-hz",
        type=float,
        default=10.0,
        help="default rate of ATTITUDE, GLOBAL_POSITION_INT, VFR_HUD, WIND, AOA_SSA (sim time)",
    )
    p.add_argument("--status-hz", type=float, default=1.0, help="default rate of SYS_STATUS, GPS_RAW_INT")
    p.add_argument("--frame-s", type=float, default=0.05, help="simulation frame, s")
    p.add_argument("--sysid", type=int, default=1, help="vehicle system id")
    p.add_argument("--gcs-sysid", type=int, default=None, help="accept commands only from this system id")
    p.add_argument(
        "--origin",
        default=",".join(f"{x:g}" for x in DEFAULT_ORIGIN),
        help="LAT,LON,ALT_AMSL of the thermal frame's origin (also home)",
    )
    p.add_argument(
        "--wait-for-gcs",
        action="store_true",
        help="hold the simulation clock until a ground station or bridge sends its first message",
    )
    p.add_argument("--log", default=None, help="write the vehicle's state (CSV, sim time) here")
    p.add_argument("--log-hz", type=float, default=10.0, help="state log rate, Hz of simulated time")


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Register ``sitl`` with the thermalsoar command line."""
    p = subparsers.add_parser(
        "sitl", help="run a simulated ArduPlane-like MAVLink vehicle (plant + thermal)", description=__doc__
    )
    add_arguments(p)
    p.set_defaults(func=run_sitl)
    return p


def run_sitl(args: argparse.Namespace) -> int:
    """Build the plant, atmosphere and vehicle from ``args`` and fly until done."""
    import numpy as np

    # lazy: loads pymavlink, which importing this module does not need
    from thermalsoar.hil.sitl import SitlOptions, SitlVehicle

    logging.basicConfig(level=logging.INFO, format="sitl: %(message)s", stream=sys.stderr)
    plant_name = args.plant
    try:
        origin = tuple(float(x) for x in args.origin.split(","))
        if len(origin) != 3 or not all(math.isfinite(x) for x in origin):
            raise ValueError
    except ValueError:
        raise ConfigError(f"--origin must be LAT,LON,ALT, got {args.origin!r}") from None
    config = EnvConfig(
        plant=plant_name,
        glider=args.glider,
        w_star_mps=args.w_star,
        z_star_m=args.z_star,
        lean_m_per_m=args.lean,
        gust_std_mps=args.gust_std,
        thermal_drift=args.thermal_drift,
        wind_profile=args.wind_profile,
        dynamics=args.dynamics if plant_name == "pointmass" else None,
    )
    try:
        options = SitlOptions(
            sysid=args.sysid,
            speedup=args.speedup,
            frame_s=args.frame_s,
            telemetry_hz=args.telemetry_hz,
            status_hz=args.status_hz,
            origin=origin,
            initial_mode=ap.MODE_NUMBERS[args.mode],
            fallback_alpha_deg=args.fallback_alpha_deg,
            duration_s=args.duration_s,
            log_path=args.log,
            log_hz=args.log_hz,
            gcs_sysid=args.gcs_sysid,
            wait_for_gcs=args.wait_for_gcs,
            roll_limit_deg=args.roll_limit_deg,
            pitch_max_deg=args.pitch_max_deg,
            pitch_min_deg=args.pitch_min_deg,
            legacy_limit_params=args.legacy_limit_params,
        )
    except ValueError as exc:
        raise ConfigError(str(exc)) from None
    atmosphere = Atmosphere(config.thermal(), args.wind_mps, rng=np.random.default_rng(args.seed))
    initial = InitialCondition(
        north_m=args.start_north,
        east_m=args.start_east,
        height_m=args.start_height,
        airspeed_mps=args.airspeed,
        flight_path_rad=deg_to_rad(args.flight_path_deg),
        heading_rad=deg_to_rad(args.heading_deg),
        bank_rad=0.0,
        alpha_rad=deg_to_rad(args.fallback_alpha_deg),
    )
    plant = make_plant(config)
    vehicle = SitlVehicle(plant, atmosphere, initial, args.listen, options)
    stopping = []
    signal.signal(signal.SIGTERM, lambda *_: stopping.append(True))
    logging.getLogger(__name__).info(
        "%s plant (%s glider), listening on %s, speed-up %g, wind %g m/s, mode %s, limits %s",
        plant_name,
        config.glider,
        args.listen,
        args.speedup,
        args.wind_mps,
        args.mode,
        vehicle.limits.describe(),
    )
    with contextlib.suppress(KeyboardInterrupt):
        vehicle.run(stop=lambda: bool(stopping))
    logging.getLogger(__name__).info(
        "stopped at t = %.1f s, height %.1f m, %d attitude targets received, %d frames with a target clipped "
        "to the limits",
        vehicle.sim_time_s,
        vehicle.state.height_m,
        vehicle.targets_rx,
        vehicle.clipped_frames,
    )
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="thermalsoar sitl", description=__doc__)
    add_arguments(parser)
    try:
        return run_sitl(parser.parse_args(argv))
    except SoaringError as exc:
        print(f"thermalsoar sitl: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
