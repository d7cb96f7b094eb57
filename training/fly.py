"""``thermalsoar fly``: fly a controller or trained agent through the env and report.

Writes, per plant, a trajectory plot per wind speed and a metrics summary (JSON and
CSV): mean climb rate, eta, time within 80 m of the moving centre, mean distance and
termination cause per episode, with v_base and v_opt of the glider and thermal flown.
With ``--connect URL`` it flies over MAVLink instead (see thermalsoar.hil).
"""

from __future__ import annotations

import argparse
import csv
import json
import time
from pathlib import Path
from typing import Any

import numpy as np

from thermalsoar.envs.config import PLANTS, options_on_plant


def fly_episodes(
    plant: str,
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
    With ``view``, episode 0 of every wind also goes on one viewer page, ``view_PLANT.html``."""
    from thermalsoar.envs.rendering import trajectory_figure
    from thermalsoar.envs.soaring_env import ThermalSoaringEnv
    from thermalsoar.training.episodes import episode_plan, run_episode
    from thermalsoar.training.policy import env_options_for, load_policy
    from thermalsoar.training.view_data import EpisodeRecorder, from_trajectory

    plan = episode_plan(seed, winds_mps, episodes)  # bad counts, seeds or winds fail before any work
    options = options_on_plant({**env_options_for(agent), **(env_options or {})}, plant)
    env = ThermalSoaringEnv(**options)
    try:
        policy = load_policy(agent, env.config)
        out_dir.mkdir(parents=True, exist_ok=True)
        rows: list[dict[str, Any]] = []
        viewed: list[Any] = []
        for u, episode, episode_seed in plan:
            recorder = EpisodeRecorder() if view and episode == 0 else None
            flown, trajectory = run_episode(env, policy, episode_seed, {"wind_mps": u}, recorder)
            if recorder is not None:
                viewed.append(from_trajectory(trajectory, f"{agent} on {plant}, u={u:g} m/s",
                                              atmosphere=env.atmosphere, extra=recorder.series()))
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
                fig.savefig(out_dir / f"trajectory_{plant}_u{u:.1f}.png")
                import matplotlib.pyplot as plt

                plt.close(fig)
    finally:
        env.close()
    if viewed:
        from thermalsoar.training.view_page import write_page

        write_page(viewed, out_dir / f"view_{plant}.html", f"{agent} on {plant}")
    summary = {
        "plant": plant,
        "agent": agent,
        "glider": env.glider.name,
        "v_base_mps": env.bounds.v_base_mps,
        "v_opt_mps": env.bounds.v_opt_mps,
        "per_wind": {
            f"{u:.1f}": {
                key: float(np.mean([r[key] for r in rows if r["wind_mps"] == u]))
                for key in ("mean_climb_mps", "eta", "time_in_thermal_frac", "mean_distance_m")
            }
            for u in map(float, winds_mps)
        },
        "episodes": rows,
    }
    (out_dir / f"metrics_{plant}.json").write_text(json.dumps(summary, indent=2))
    with open(out_dir / f"metrics_{plant}.csv", "w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    return summary


def _run(args: argparse.Namespace) -> int:
    if getattr(args, "connect", None):
        from thermalsoar.hil.bridge_cli import run_bridge

        return run_bridge(args)
    plants = list(PLANTS) if args.plant == "both" else [args.plant]
    out = Path(args.out)
    for plant in plants:
        start = time.monotonic()
        print(f"flying {args.agent!r} on the {plant} plant ...", flush=True)
        s = fly_episodes(plant, args.agent, args.wind_mps, args.episodes, args.seed, out,
                         {"episode_s": args.episode_s}, view=not args.no_view)
        print(f"{plant}: glider {s['glider']}, v_base {s['v_base_mps']:+.3f} m/s, v_opt {s['v_opt_mps']:+.3f} m/s "
              f"({time.monotonic() - start:.1f} s)")
        for u, m in s["per_wind"].items():
            print(f"  u = {u} m/s: climb {m['mean_climb_mps']:+.3f} m/s, eta {m['eta']:+.3f}, "
                  f"in thermal {100 * m['time_in_thermal_frac']:.0f} %, mean distance {m['mean_distance_m']:.1f} m")
    print(f"plots, metrics{'' if args.no_view else ' and viewer pages'} written to {out}/")
    return 0


def add_parser(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "fly", conflict_handler="resolve", help="fly a controller or agent in the env (or over MAVLink with --connect)"
    )
    p.add_argument("--agent", default="circling",
                   help="'circling', 'straight', a model .zip or an exported .onnx (default: circling)")
    p.add_argument("--plant", default="pointmass", choices=[*PLANTS, "both"])
    p.add_argument("--wind-mps", type=float, nargs="+", default=[0.0, 3.0], help="wind speeds to fly (m/s)")
    p.add_argument("--episodes", type=int, default=2, help="episodes per wind speed")
    p.add_argument("--episode-s", type=float, default=200.0, help="episode length (s)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--out", default="out/fly", help="output folder for plots and metrics")
    p.add_argument("--no-view", action="store_true", help="no viewer page (view_PLANT.html) beside the plots")
    try:
        from thermalsoar.hil.bridge_cli import add_bridge_arguments
    except ModuleNotFoundError:
        pass
    else:
        add_bridge_arguments(p)
    p.set_defaults(func=_run)
