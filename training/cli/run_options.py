"""The options ``thermalsoar experiment`` and ``thermalsoar sweep`` share: where their jobs
run (a local Ray instance, a cluster, a process pool), how many at once, the machine's speed
against the reference rates, and the learning curve's sampling."""

from __future__ import annotations

from typing import Any

from thermalsoar.training.experiments.runner import CURVE_EPISODES, CURVE_POINTS


def add_run_arguments(
    p: Any, unit: str = "jobs", curve_points: int = CURVE_POINTS, curve_episodes: int = CURVE_EPISODES
) -> None:
    """The options every command on this runner takes (``thermalsoar experiment`` and
    ``thermalsoar sweep``): where the ``unit`` run, how many at once, the machine's speed
    and the learning curve's sampling (defaults ``curve_points`` and ``curve_episodes``)."""
    p.add_argument(
        "--address",
        help="Ray cluster to join ('auto', 'ray://host:10001'); 'local': a process pool "
        "instead of Ray; default: a local Ray instance",
    )
    p.add_argument("--workers", type=int, help=f"parallel {unit} on a local instance or pool (default: all cores)")
    p.add_argument(
        "--rate-scale",
        type=float,
        default=1.0,
        help="this machine's speed against the reference rates that size curricula (default 1)",
    )
    p.add_argument(
        "--curve-points",
        type=int,
        default=curve_points,
        help=f"learning-curve evaluations per run, evenly in wall-clock time (default {curve_points})",
    )
    p.add_argument(
        "--curve-episodes",
        type=int,
        default=curve_episodes,
        help=f"seeded episodes per learning-curve point (default {curve_episodes})",
    )
