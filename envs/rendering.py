"""Drawing a flight: the env's rgb_array render and the trajectory plots of reports.

Kept apart from the env and plant modules so that flying never imports matplotlib.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure


def trajectory_figure(trajectory: Mapping[str, Sequence[float]], title: str = "") -> Figure:
    """Plan view relative to the moving thermal centre, and height against time."""
    fig, (ax_plan, ax_h) = plt.subplots(1, 2, figsize=(9.0, 4.2), dpi=80)
    t = np.asarray(trajectory["time_s"])
    if len(t):
        rel_n = np.asarray(trajectory["north_m"]) - np.asarray(trajectory["centre_north_m"])
        east = np.asarray(trajectory["east_m"])
        climb = np.asarray(trajectory["climb_mps"])
        sc = ax_plan.scatter(east, rel_n, c=climb, cmap="coolwarm", s=6, vmin=-2.0, vmax=2.0)
        ax_plan.plot(east, rel_n, lw=0.5, color="0.5")
        ax_plan.plot([0.0], [0.0], "k+", ms=12)
        circle = plt.Circle((0.0, 0.0), 80.0, fill=False, ls="--", color="0.4")
        ax_plan.add_patch(circle)
        fig.colorbar(sc, ax=ax_plan, label="climb rate (m/s)")
        ax_h.plot(t, trajectory["height_m"], color="tab:blue")
    ax_plan.set_aspect("equal", adjustable="datalim")
    ax_plan.set_xlabel("east of centre (m)")
    ax_plan.set_ylabel("downwind of centre (m)")
    ax_plan.set_title("relative to the drifting centre")
    ax_h.set_xlabel("time (s)")
    ax_h.set_ylabel("height (m)")
    ax_h.grid(True, alpha=0.3)
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    return fig


def figure_to_rgb(fig: Figure) -> np.ndarray:
    fig.canvas.draw()
    image = np.asarray(fig.canvas.buffer_rgba())[..., :3].copy()
    plt.close(fig)
    return image


def trajectory_image(trajectory: Mapping[str, Sequence[float]], title: str = "") -> np.ndarray:
    """The trajectory as an RGB array (H, W, 3), uint8."""
    return figure_to_rgb(trajectory_figure(trajectory, title))
