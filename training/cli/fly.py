"""``thermalsoar fly``: fly a controller or trained agent through the env and report.

Writes, per plant, a trajectory plot per wind speed and a metrics summary (JSON and
CSV): mean climb rate, eta, time within 80 m of the moving centre, mean distance and
termination cause per episode, with v_base and v_opt of the glider and thermal flown.
With ``--connect URL`` it flies over MAVLink instead (see thermalsoar.hil).
"""

from __future__ import annotations

import argparse
import csv
import time
from pathlib import Path
from typing import Any

import numpy as np

from thermalsoar.envs.config import PLANTS
from thermalsoar.envs.errors import ConfigError
from thermalsoar.envs.soaring_env import ThermalSoaringEnv
from thermalsoar.training.episodes import episode_plan, run_episode
from thermalsoar.training.json_io import dumps
from thermalsoar.training.outputs import clear_outputs, default_out, wind_tag
from thermalsoar.training.policies.agent_world import agent_name, check_winds, world_options
from thermalsoar.training.policies.policy import load_policy
from thermalsoar.training.view_data import EpisodeRecorder, from_trajectory
from thermalsoar.training.view_page import write_page

#: the options of the MAVLink bridge group that mean nothing without --connect
BRIDGE_GROUP = "MAVLink bridge (with --connect)"


def output_patterns(plant: str) -> tuple[str, ...]:
    """The files ``fly`` writes for one plant (cleared before it writes them again)."""
    return (f"trajectory_{plant}_u*.png", f"view_{plant}.html", f"metrics_{plant}.json", f"metrics_{plant}.csv")


def fly_episodes(
    plant: str | None,
    agent: str,
    winds_mps: list[float],
    episodes: int,
    seed: int,
    out_dir: Path,
    env_options: dict[str, Any] | None = None,
    verbose: bool = True,
    view: bool = True,
) -> dict[str, Any]:
    """Fly ``episodes`` seeded episodes per wind speed and write plots and summaries.

    Episode i at wind u starts from :func:`~thermalsoar.training.episodes.episode_seed`
    (seed, u, i), as ``evaluate`` does: the same seed gives the same starts in both.
    With ``view``, episode 0 of every wind also goes on one viewer page, ``view_PLANT.html``.
    The agent flies in its own world (:func:`~thermalsoar.training.policies.agent_world.world_options`):
    ``plant`` None is the agent's own plant; another one, and ``env_options`` beyond the
    episode length, are reported in one line."""
    # lazy: loads matplotlib, which importing this module does not need
    from thermalsoar.envs.rendering import trajectory_figure

    plan = episode_plan(seed, winds_mps, episodes)  # bad counts, seeds or winds fail before any work
    protocol = {k: v for k, v in (env_options or {}).items() if k == "episode_s"}
    overrides = {k: v for k, v in (env_options or {}).items() if k != "episode_s"}
    options = world_options(agent, plant=plant, overrides=overrides, protocol=protocol)
    env = ThermalSoaringEnv(**options)
    plant = env.config.plant
    try:
        policy = load_policy(agent, env.config)
        out_dir.mkdir(parents=True, exist_ok=True)
        clear_outputs(out_dir, output_patterns(plant))
        rows: list[dict[str, Any]] = []
        viewed: list[Any] = []
        for u, episode, episode_seed in plan:
            recorder = EpisodeRecorder() if view and episode == 0 else None
            flown, trajectory = run_episode(env, policy, episode_seed, {"wind_mps": u}, recorder)
            if recorder is not None:
                viewed.append(
                    from_trajectory(
                        trajectory,
                        f"{agent} on {plant}, u={u:g} m/s",
                        atmosphere=env.atmosphere,
                        extra=recorder.series(),
                    )
                )
            row = {"plant": plant, "episode": episode, **flown}
            rows.append(row)
            if verbose:
                print(
                    f"  {plant:9s} u = {u:4.1f} m/s  episode {episode}: climb {row['mean_climb_mps']:+.2f} m/s, "
                    f"eta {row['eta']:+.2f}, in thermal {100 * row['time_in_thermal_frac']:3.0f} %, "
                    f"{row['termination']}",
                    flush=True,
                )
            if episode == 0:
                fig = trajectory_figure(trajectory, title=f"{agent} on {plant}, u = {u:.1f} m/s")
                fig.savefig(out_dir / f"trajectory_{plant}_u{wind_tag(u)}.png")
                import matplotlib.pyplot as plt

                plt.close(fig)
    finally:
        env.close()
    if viewed:
        write_page(viewed, out_dir / f"view_{plant}.html", f"{agent} on {plant}")
    summary = {
        "plant": plant,
        "agent": agent,
        "glider": env.glider.name,
        "v_base_mps": env.bounds.v_base_mps,
        "v_opt_mps": env.bounds.v_opt_mps,
        "per_wind": {
            wind_tag(u): {
                key: float(np.mean([r[key] for r in rows if r["wind_mps"] == u]))
                for key in ("mean_climb_mps", "eta", "time_in_thermal_frac", "mean_distance_m")
            }
            for u in map(float, winds_mps)
        },
        "episodes": rows,
    }
    (out_dir / f"metrics_{plant}.json").write_text(dumps(summary, indent=2))
    with open(out_dir / f"metrics_{plant}.csv", "w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    return summary


def _bridge_options_given(args: argparse.Namespace) -> list[str]:
    """The bridge's options (--log-dir, --env-config, ...) set to other than their defaults."""
    return [
        flag
        for flag, (dest, default) in getattr(args, "_bridge_defaults", {}).items()
        if getattr(args, dest, default) != default
    ]


def _run(args: argparse.Namespace) -> int:
    if getattr(args, "connect", None):
        env_config = getattr(args, "env_config", None)
        if env_config is not None and not Path(env_config).is_file():
            raise ConfigError(f"--env-config {env_config!r} does not exist")
        # the command line's door to hil, by name: importing this module loads no hil (nor pymavlink)
        from thermalsoar.hil.bridge_cli import run_bridge

        return run_bridge(args)
    given = _bridge_options_given(args)
    if given:
        raise ConfigError(
            f"{', '.join(given)} only appl{'ies' if len(given) == 1 else 'y'} to a flight over MAVLink "
            "(--connect URL); without --connect the env flies the agent in its own world (its run "
            "config or ONNX metadata)"
        )
    winds = check_winds(args.wind_mps, args.agent, "--wind-mps")
    plants = list(PLANTS) if args.plant == "both" else [args.plant]
    out = Path(args.out) if args.out else default_out("fly", agent_name(args.agent))
    for plant in plants:
        start = time.monotonic()
        print(f"flying {args.agent!r} on {'its own plant' if plant is None else f'the {plant} plant'} ...", flush=True)
        s = fly_episodes(
            plant,
            args.agent,
            winds,
            args.episodes,
            args.seed,
            out,
            {"episode_s": args.episode_s},
            view=not args.no_view,
        )
        plant = s["plant"]
        print(
            f"{plant}: glider {s['glider']}, v_base {s['v_base_mps']:+.3f} m/s, v_opt {s['v_opt_mps']:+.3f} m/s "
            f"({time.monotonic() - start:.1f} s)"
        )
        for u, m in s["per_wind"].items():
            print(
                f"  u = {u} m/s: climb {m['mean_climb_mps']:+.3f} m/s, eta {m['eta']:+.3f}, "
                f"in thermal {100 * m['time_in_thermal_frac']:.0f} %, mean distance {m['mean_distance_m']:.1f} m"
            )
    print(f"plots, metrics{'' if args.no_view else ' and viewer pages'} written to {out}/")
    return 0


def add_parser(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "fly", conflict_handler="resolve", help="fly a controller or agent in the env (or over MAVLink with --connect)"
    )
    p.add_argument(
        "--agent",
        default="circling",
        help="'circling', 'straight', a model .zip or an exported .onnx (default: circling)",
    )
    p.add_argument(
        "--plant",
        default=None,
        choices=[*PLANTS, "both"],
        help="the plant to fly (default: the agent's own; a controller's: pointmass)",
    )
    p.add_argument("--wind-mps", type=float, nargs="+", default=[0.0, 3.0], help="wind speeds to fly (m/s)")
    p.add_argument("--episodes", type=int, default=2, help="episodes per wind speed")
    p.add_argument("--episode-s", type=float, default=200.0, help="episode length (s)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--out", default=None, help="output folder for plots and metrics (default runs/fly/AGENT)")
    p.add_argument("--no-view", action="store_true", help="no viewer page (view_PLANT.html) beside the plots")
    try:  # the command line's door to hil (--connect), by name: importing this module loads no hil
        from thermalsoar.hil.bridge_cli import add_bridge_arguments
    except ModuleNotFoundError:
        pass
    else:
        add_bridge_arguments(p)
    bridge = {}  # flag -> (dest, default) of the bridge-only options, refused without --connect
    for group in p._action_groups:
        if group.title == BRIDGE_GROUP:
            for action in group._group_actions:
                if action.dest not in ("connect", "agent") and action.option_strings:
                    bridge[action.option_strings[0]] = (action.dest, action.default)
    p.set_defaults(func=_run, _bridge_defaults=bridge)
