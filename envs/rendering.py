"""Drawing a flight: the env's rgb_array render and the trajectory plots of reports.

Kept apart from the env and plant modules so that flying never imports matplotlib.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any, cast

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure

if TYPE_CHECKING:
    from matplotlib.backends.backend_agg import FigureCanvasAgg


def draw_field(ax, rows: Sequence[Sequence[float]]) -> None:
    """A field's thermal centres over time (rows: time, id, north, east, core updraft),
    coloured by strength, each thermal's path joined by a line."""
    field = np.asarray(rows, dtype=float).reshape(-1, 5)
    if not len(field):
        return
    for i in np.unique(field[:, 1]):
        own = field[field[:, 1] == i]
        # one line per stretch: the copy drawn jumps by the field's size as the glider moves on
        jumps = np.flatnonzero(np.hypot(np.diff(own[:, 2]), np.diff(own[:, 3])) > 200.0) + 1
        for part in np.split(own, jumps):
            ax.plot(part[:, 3], part[:, 2], lw=0.6, color="0.8", zorder=1)
    sc = ax.scatter(
        field[:, 3],
        field[:, 2],
        c=field[:, 4],
        cmap="YlOrRd",
        s=8,
        vmin=0.0,
        vmax=max(float(field[:, 4].max()), 1e-3),
        marker="s",
        zorder=2,
    )
    ax.figure.colorbar(sc, ax=ax, label="thermal core updraft (m/s)", location="bottom", shrink=0.8, pad=0.12)


def trajectory_figure(trajectory: Mapping[str, Sequence[float]], title: str = "") -> Figure:
    """Plan view relative to the moving thermal centre (in a field: over the ground, with
    the thermal centres over time coloured by strength), and height against time."""
    if trajectory.get("field") is not None:
        return _field_figure(trajectory, title)
    fig, (ax_plan, ax_h) = plt.subplots(1, 2, figsize=(9.0, 4.2), dpi=80)
    t = np.asarray(trajectory["time_s"])
    if len(t):
        rel_n = np.asarray(trajectory["north_m"]) - np.asarray(trajectory["centre_north_m"])
        east = np.asarray(trajectory["east_m"]) - np.asarray(trajectory.get("centre_east_m", 0.0))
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


def _field_figure(trajectory: Mapping[str, Any], title: str) -> Figure:
    fig, (ax_plan, ax_h) = plt.subplots(1, 2, figsize=(11.0, 6.0), dpi=80, gridspec_kw={"width_ratios": (1.3, 1.0)})
    draw_field(ax_plan, trajectory["field"])
    t = np.asarray(trajectory["time_s"])
    if len(t):
        north, east = np.asarray(trajectory["north_m"]), np.asarray(trajectory["east_m"])
        sc = ax_plan.scatter(
            east, north, c=trajectory["climb_mps"], cmap="coolwarm", s=4, vmin=-2.0, vmax=2.0, zorder=3
        )
        ax_plan.plot(east, north, lw=0.5, color="0.4", zorder=2)
        ax_plan.plot(east[:1], north[:1], "ko", ms=4, zorder=4)
        fig.colorbar(sc, ax=ax_plan, label="climb rate (m/s)")
        ax_h.plot(t, trajectory["height_m"], color="tab:blue")
    ax_plan.set_aspect("equal", adjustable="datalim")
    ax_plan.set(xlabel="east (m)", ylabel="north, downwind (m)", title="track and thermal centres (squares)")
    ax_h.set(xlabel="time (s)", ylabel="height (m)")
    ax_h.grid(True, alpha=0.3)
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    return fig


def figure_to_rgb(fig: Figure) -> np.ndarray:
    fig.canvas.draw()
    canvas = cast("FigureCanvasAgg", fig.canvas)  # this module's figures draw with Agg (matplotlib.use above)
    image = np.asarray(canvas.buffer_rgba())[..., :3].copy()
    plt.close(fig)
    return image


def trajectory_image(trajectory: Mapping[str, Sequence[float]], title: str = "") -> np.ndarray:
    """The trajectory as an RGB array (H, W, 3), uint8."""
    return figure_to_rgb(trajectory_figure(trajectory, title))
