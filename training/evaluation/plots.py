"""Figures of an evaluation (after the paper's Figs. 2 and 3) and of a learning curve.

All functions take the plain dicts/CSV that :mod:`evaluate` and the training callbacks
write, so figures can be redrawn from saved results without re-running anything. The
Agg backend is used: evaluation runs headless.
"""

from __future__ import annotations

import csv
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np


def _by_wind(result: dict[str, Any]) -> dict[float, list[dict[str, Any]]]:
    groups: dict[float, list[dict[str, Any]]] = {float(r["wind_mps"]): [] for r in result["table"]}
    for row in result["episodes"]:
        groups.setdefault(float(row["wind_mps"]), []).append(row)
    return groups


def _violin(ax, data: list[np.ndarray], winds: list[float]) -> None:
    pos = np.arange(len(winds))
    ok = [i for i, d in enumerate(data) if len(d) > 1 and np.ptp(d) > 0]
    if ok:
        ax.violinplot([data[i] for i in ok], positions=pos[ok], showmeans=True, widths=0.8)
    flat = [i for i in range(len(data)) if i not in ok]
    for i in flat:  # a violin needs spread; show constant samples as points
        ax.plot(np.full(len(data[i]), pos[i]), data[i], "o", color="C0")
    ax.set_xticks(pos, [f"{u:g}" for u in winds])
    ax.set_xlabel("wind u (m/s)")


def violin_figure(result: dict[str, Any], path: Path) -> Path:
    """Time in thermal, climb rate and eta per u, against v_base and v_opt (paper Fig. 3)."""
    groups = _by_wind(result)
    winds = sorted(groups)
    b = result["bounds"]
    fig, axes = plt.subplots(1, 3, figsize=(14, 4.2))
    keys = (
        ("time_in_thermal_frac", "time within 80 m of the centre (fraction)"),
        ("mean_climb_mps", "mean climb rate (m/s)"),
        ("eta", "efficiency eta"),
    )
    for ax, (key, label) in zip(axes, keys, strict=True):
        _violin(ax, [np.array([r[key] for r in groups[u]], float) for u in winds], winds)
        ax.set_ylabel(label)
    axes[1].axhline(b["v_base_mps"], color="k", ls="--", lw=1, label=f"v_base {b['v_base_mps']:+.2f}")
    axes[1].axhline(b["v_opt_mps"], color="g", ls="--", lw=1, label=f"v_opt {b['v_opt_mps']:+.2f}")
    axes[1].legend(loc="lower left", fontsize=8)
    axes[2].axhline(0.0, color="k", ls="--", lw=1)
    axes[2].axhline(1.0, color="g", ls="--", lw=1)
    fig.suptitle(
        f"{result['source'].get('name') or Path(result['source'].get('path', '')).parent.name}: "
        f"{result['episodes_per_wind']} episodes per wind"
    )
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def _recorded(groups: dict[float, list[dict[str, Any]]], u: float) -> dict[str, Any] | None:
    rows = [r for r in groups.get(u, []) if "samples" in r]
    return rows[0] if rows else None


def trajectory_figure(result: dict[str, Any], path: Path, winds: tuple[float, ...] = (1.0, 3.0, 5.0)) -> Path:
    """Sample 3-D trajectories with the drifting thermal centre (paper Fig. 2a)."""
    groups = _by_wind(result)
    avail = sorted(u for u in groups if _recorded(groups, u) is not None)
    chosen = sorted({min(avail, key=lambda a, w=w: abs(a - w)) for w in winds}) if avail else []
    fig = plt.figure(figsize=(5 * max(1, len(chosen)), 4.6))
    for k, u in enumerate(chosen):
        ax = fig.add_subplot(1, len(chosen), k + 1, projection="3d")
        tr = _recorded(groups, u)["samples"]["trajectory"]
        ax.plot(tr["north_m"], tr["east_m"], tr["height_m"], lw=1, label="glider")
        if tr.get("field"):  # a field: each thermal's centre over time at the glider's height, by strength
            rows = np.asarray(tr["field"], float).reshape(-1, 5)
            heights = np.interp(rows[:, 0], tr["time_s"], tr["height_m"])
            ax.scatter(
                rows[:, 2], rows[:, 3], heights, c=rows[:, 4], cmap="YlOrRd", s=6, marker="s", label="thermal centres"
            )
        else:
            ax.plot(
                tr["centre_north_m"],
                tr.get("centre_east_m", np.zeros(len(tr["height_m"]))),
                tr["height_m"],
                "r--",
                lw=1,
                label="thermal centre",
            )
        ax.set_xlabel("x, downwind (m)")
        ax.set_ylabel("y (m)")
        ax.set_zlabel("z (m)")
        ax.set_title(f"u = {u:g} m/s")
        if k == 0:
            ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def _hist_grid(result: dict[str, Any], path: Path, xy, xlabel: str, ylabel: str, extent, title: str) -> Path:
    groups = _by_wind(result)
    winds = [u for u in sorted(groups) if _recorded(groups, u) is not None]
    n = max(1, len(winds))
    fig, axes = plt.subplots(1, n, figsize=(3.2 * n, 3.3), squeeze=False)
    for ax, u in zip(axes[0], winds, strict=False):
        xs, ys = [], []
        for r in groups[u]:
            if "samples" in r:
                x, y = xy(r["samples"])
                xs.extend(x)
                ys.extend(y)
        ok = np.isfinite(xs) & np.isfinite(ys)
        ax.hist2d(np.asarray(xs)[ok], np.asarray(ys)[ok], bins=40, range=extent, cmap="viridis")
        ax.set_title(f"u = {u:g} m/s", fontsize=9)
        ax.set_xlabel(xlabel, fontsize=8)
    axes[0][0].set_ylabel(ylabel, fontsize=8)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def position_histograms(result: dict[str, Any], path: Path) -> Path:
    """Position relative to the moving thermal centre, per u (paper Fig. 2e-g)."""

    def xy(s):
        rel = np.asarray(s["relative_ne_m"], float).reshape(-1, 2)
        return rel[:, 0].tolist(), rel[:, 1].tolist()

    return _hist_grid(
        result,
        path,
        xy,
        "x - x_c, downwind (m)",
        "y - y_c (m)",
        [[-150, 150], [-150, 150]],
        "position relative to the thermal centre",
    )


def climb_theta_histograms(result: dict[str, Any], path: Path) -> Path:
    """Climb rate against theta (0 = headwind), per u (paper Fig. 2h-j)."""
    return _hist_grid(
        result,
        path,
        lambda s: (s["theta_deg"], s["climb_mps"]),
        "theta (deg)",
        "climb rate (m/s)",
        [[-180, 180], [-4, 4]],
        "climb rate against the angle to the wind",
    )


def attitude_std_figure(result: dict[str, Any], path: Path) -> Path:
    """Standard deviation of bank and AoA within an episode, mean over episodes, per u."""
    t = result["table"]
    u = [r["wind_mps"] for r in t]
    fig, ax = plt.subplots(figsize=(5, 3.5))
    ax.plot(u, [r["bank_std_deg"] for r in t], "o-", label="std of bank sigma")
    ax.plot(u, [r["alpha_std_deg"] for r in t], "s-", label="std of AoA alpha")
    ax.set_xlabel("wind u (m/s)")
    ax.set_ylabel("deg")
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def evaluation_figures(result: dict[str, Any], out: Path) -> list[Path]:
    return [
        violin_figure(result, out / "violins.png"),
        trajectory_figure(result, out / "trajectories_3d.png"),
        position_histograms(result, out / "position_hist.png"),
        climb_theta_histograms(result, out / "climb_theta_hist.png"),
        attitude_std_figure(result, out / "attitude_std.png"),
    ]


def learning_curve_figure(csv_path: Path, path: Path, bounds: dict[str, float] | None = None) -> Path:
    """Climb rate and eta of the periodic seeded evaluation against simulated seconds, and
    eta against wall-clock minutes (what a budget is planned in)."""
    with Path(csv_path).open() as fh:
        rows = list(csv.DictReader(fh))
    step = np.array([float(r["step"]) for r in rows])
    wall_min = np.array([float(r["wall_s"]) / 60.0 for r in rows])
    climb = np.array([float(r["climb_mean_mps"]) for r in rows])
    sd = np.array([float(r["climb_std_mps"]) for r in rows])
    eta = np.array([float(r["eta_mean"]) for r in rows])
    fig, (a1, a2, a3) = plt.subplots(1, 3, figsize=(15, 3.8))
    a1.plot(step, climb, "o-", ms=3)
    a1.fill_between(step, climb - sd, climb + sd, alpha=0.2)
    if bounds:
        a1.axhline(bounds["v_base_mps"], color="k", ls="--", lw=1, label="v_base")
        a1.axhline(bounds["v_opt_mps"], color="g", ls="--", lw=1, label="v_opt")
        a1.legend()
    a1.set_ylabel("mean climb rate (m/s)")
    for a, x, label in ((a2, step, "simulated seconds (env steps)"), (a3, wall_min, "wall-clock minutes")):
        a.plot(x, eta, "o-", ms=3)
        a.axhline(0.0, color="k", ls="--", lw=1)
        a.axhline(1.0, color="g", ls="--", lw=1)
        a.set_ylabel("eta")
        a.set_xlabel(label)
    a1.set_xlabel("simulated seconds (env steps)")
    wind = rows[0]["wind_mps"] if rows else "?"
    for a in (a1, a2, a3):
        a.set_title(f"seeded evaluation at u = {wind} m/s", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def compare_figure(report: dict[str, Any], path: Path) -> Path:
    """The plant comparison (:mod:`compare`): the track relative to the moving thermal
    centre, height, climb rate, airspeed, the AoA the wing meets (solid) against the
    commanded one (dashed), and bank (solid) against its command (dashed), per plant."""
    fig, axes = plt.subplots(2, 3, figsize=(15, 8))
    track, height, climb, speed, alpha, bank = axes.flat
    for k, (name, s) in enumerate(report["series"].items()):
        c = f"C{k}"
        t = s["time_s"]
        track.plot(s["rel_east_m"], s["rel_north_m"], color=c, lw=1, label=name)
        track.plot(s["rel_east_m"][:1], s["rel_north_m"][:1], "o", color=c, ms=4)
        height.plot(t, s["height_m"], color=c, label=name)
        climb.plot(t, s["climb_mps"], color=c, label=name)
        speed.plot(t, s["airspeed_mps"], color=c, label=name)
        alpha.plot(t, s["aero_alpha_deg"], color=c, label=f"{name}: wing")
        alpha.plot(t, s["alpha_cmd_deg"], color=c, ls="--", lw=1, label=f"{name}: commanded")
        bank.plot(t, s["bank_deg"], color=c, label=name)
        bank.plot(t, s["bank_cmd_deg"], color=c, ls="--", lw=1)
    track.add_patch(plt.Circle((0.0, 0.0), 80.0, fill=False, ls=":", color="k", lw=1))
    track.plot([0.0], [0.0], "k+", ms=10)
    track.set(
        xlabel="east - centre (m)",
        ylabel="north - centre, downwind (m)",
        title="track relative to the moving thermal centre (ring: 80 m)",
    )
    track.set_aspect("equal", adjustable="datalim")
    height.set(xlabel="time (s)", ylabel="height (m)", title="height")
    climb.set(xlabel="time (s)", ylabel="climb rate (m/s)", title="climb rate")
    speed.set(xlabel="time (s)", ylabel="airspeed (m/s)", title="airspeed")
    alpha.set(xlabel="time (s)", ylabel="deg", title="AoA the wing meets (solid) vs commanded (dashed)")
    bank.set(xlabel="time (s)", ylabel="deg", title="bank (solid) vs commanded (dashed)")
    for ax in axes.flat:
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle(f"plant comparison at u = {report['wind_mps']:g} m/s")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path
