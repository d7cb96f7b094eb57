"""Options and entry point of ``thermalsoar fly --connect URL --agent MODEL``.

The ``fly`` subcommand belongs to the training CLI; it calls
:func:`add_bridge_arguments` to add these options and :func:`run_bridge` when
``--connect`` is given. ``python -m thermalsoar.hil.bridge_cli`` runs the same bridge
on its own.
"""

from __future__ import annotations

import argparse
import logging
import signal
import sys
import time
from collections.abc import Sequence
from pathlib import Path

from thermalsoar.envs.errors import ConfigError, SoaringError
from thermalsoar.hil.bridge_config import EXIT_VEHICLE_GONE
from thermalsoar.hil.flightlog import DecisionLog


def add_bridge_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the MAVLink bridge's options (only --connect and --agent are needed)."""
    group = parser.add_argument_group("MAVLink bridge (with --connect)")

    class _Group:
        """Adds an option unless the host parser already has it (e.g. its own --agent)."""

        def add_argument(self, flag: str, **kwargs: object) -> None:
            if flag not in parser._option_string_actions:
                group.add_argument(flag, **kwargs)

    g = _Group()
    g.add_argument(
        "--connect",
        default=None,
        metavar="URL",
        help="fly a vehicle over MAVLink: udpin:0.0.0.0:14550, udpout:HOST:PORT, tcp:HOST:PORT, "
        "serial:/dev/ttyUSB0:57600",
    )
    g.add_argument(
        "--agent",
        default="circling",
        help="SB3 model zip, exported .onnx, or 'circling' for the scripted circling controller",
    )
    g.add_argument(
        "--allow-mode-switch",
        action="store_true",
        help="switch the vehicle to GUIDED once at start (otherwise wait for the pilot to)",
    )
    g.add_argument("--log-dir", default="hil_logs", help="where the decision CSV and the .tlog go")
    g.add_argument(
        "--command-rate-hz",
        type=float,
        default=10.0,
        help="SET_ATTITUDE_TARGET rate (>= 5; ArduPlane drops an axis after 3 s)",
    )
    g.add_argument("--telemetry-rate-hz", type=float, default=10.0, help="rate to request each message at")
    g.add_argument("--duration-s", type=float, default=None, help="stop after this much vehicle time")
    g.add_argument(
        "--source-system",
        type=int,
        default=None,
        help="our MAVLink system id (default: the vehicle's, as a companion computer's)",
    )
    g.add_argument("--source-component", type=int, default=191, help="our MAVLink component id (onboard computer)")
    g.add_argument("--target-system", type=int, default=None, help="vehicle system id (default: first fixed wing)")
    g.add_argument(
        "--time-scale",
        type=float,
        default=1.0,
        help="vehicle seconds per wall second (a SITL's speed-up) for the failsafe timeouts",
    )
    g.add_argument("--connect-timeout-s", type=float, default=30.0, help="give up without a heartbeat after this")
    g.add_argument(
        "--climb-source",
        choices=("vfr_hud", "gps"),
        default="vfr_hud",
        help="climb rate from VFR_HUD.climb or -GLOBAL_POSITION_INT.vz",
    )
    g.add_argument(
        "--status-interval-s",
        type=float,
        default=5.0,
        help="wall seconds between the operator's status lines (0: none)",
    )
    g.add_argument(
        "--vehicle-gone-s",
        type=float,
        default=10.0,
        help="stop (exit status 3) after this much vehicle time without a message from the vehicle",
    )
    g.add_argument(
        "--env-config", default=None, help="run config (JSON/YAML) with the env options, if not beside the model"
    )


def run_bridge(args: argparse.Namespace) -> int:
    """Fly ``args.agent`` on ``args.connect`` until the duration or Ctrl-C; 0 on success."""
    # lazy: load numba and pymavlink, which importing this module does not need
    from thermalsoar.hil.bridge import Bridge, BridgeOptions
    from thermalsoar.hil.link import VehicleLink
    from thermalsoar.hil.policy import load_agent
    from thermalsoar.training.policies.policy import env_config_from_file

    logging.basicConfig(level=logging.INFO, format="bridge: %(message)s", stream=sys.stderr)
    env_config = None
    if args.env_config:
        env_config = env_config_from_file(args.env_config)
    policy, config, description = load_agent(args.agent, env_config)
    try:
        options = BridgeOptions(
            command_rate_hz=args.command_rate_hz,
            telemetry_rate_hz=args.telemetry_rate_hz,
            allow_mode_switch=args.allow_mode_switch,
            duration_s=args.duration_s,
            time_scale=args.time_scale,
            connect_timeout_s=args.connect_timeout_s,
            target_system=args.target_system,
            climb_source=args.climb_source,
            status_interval_s=args.status_interval_s,
            vehicle_gone_s=args.vehicle_gone_s,
        )
        link_args = dict(source_system=args.source_system, source_component=args.source_component)
        stamp = time.strftime("%Y%m%d-%H%M%S")
        log_dir = Path(args.log_dir)
        link = VehicleLink(args.connect, tlog_path=log_dir / f"bridge-{stamp}.tlog", **link_args)
    except ValueError as exc:
        raise ConfigError(str(exc)) from None
    n_obs = (config.memory + 1) * len(config.observation)
    decisions = DecisionLog(log_dir / f"bridge-{stamp}.csv", n_obs, len(config.actions))
    bridge = Bridge(link, policy, config, options, decisions)
    signal.signal(signal.SIGTERM, lambda *_: bridge.stop())
    log = logging.getLogger(__name__)
    log.info("flying %s on %s; logs in %s", description, args.connect, log_dir)
    try:
        summary = bridge.run()
    except KeyboardInterrupt:
        summary = bridge.summary
    finally:
        link.close()
        decisions.close()
    log.info(
        "%d decisions, %d commands (%.1f Hz vehicle time), mean latency %.2f ms, %d failsafes, "
        "height %.1f -> %.1f m, %d foreign messages ignored, telemetry rates re-requested %d times, "
        "%d decisions (%d commands) clipped to the vehicle's limits%s",
        summary.decisions,
        summary.commands_sent,
        summary.command_rate_hz,
        summary.mean_latency_ms,
        len(summary.failsafes),
        summary.first_height_m,
        summary.last_height_m,
        summary.ignored_messages,
        len(summary.stream_requests),
        summary.clipped_decisions,
        summary.clipped_commands,
        f" ({summary.limits.describe()})" if summary.limits is not None else "",
    )
    return EXIT_VEHICLE_GONE if summary.vehicle_gone else 0


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="thermalsoar fly", description=__doc__)
    add_bridge_arguments(parser)
    args = parser.parse_args(argv)
    if not args.connect:
        parser.error("--connect is required")
    try:
        return run_bridge(args)
    except SoaringError as exc:
        print(f"thermalsoar fly: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
