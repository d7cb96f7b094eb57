"""The experiments' figures, after the paper's Figs. 4, 5, 6, 8 and 9.

Each function takes the aggregated results (:func:`.report.aggregate`), the job results
by variant (for the learning curves) and the path to write, and returns the path, or
None when the results hold nothing to draw. Headless (Agg backend).
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from thermalsoar.training.experiments import cluster_plots
from thermalsoar.training.experiments.plot_style import Jobs, Results, _save, plt
from thermalsoar.training.experiments.track_segments import STATS


def _curve(job: dict[str, Any], key: str) -> tuple[np.ndarray, np.ndarray]:
    rows = [r for r in job.get("curve") or () if r.get(key) is not None]
    return np.array([r["step"] for r in rows], float), np.array([r[key] for r in rows], float)


def learning_curves(results: Results, jobs: Jobs, path: Path) -> Path | None:
    """Episode length, time within 80 m and eta against simulated time (paper Fig. 4a-c):
    one colour per variant, thin lines per seed, the thick line their mean."""
    keys = (
        ("length_frac", "episode length / 200 s"),
        ("time_in_thermal_frac", "time within 80 m (fraction)"),
        ("eta_mean", "efficiency eta"),
    )
    if not any(job.get("curve") for runs in jobs.values() for job in runs):
        return None
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.3))
    labels = {v["name"]: v["label"] for v in results["variants"]}
    for i, (name, runs) in enumerate(jobs.items()):
        color = f"C{i % 10}"
        for ax, (key, ylabel) in zip(axes, keys):
            curves = [_curve(j, key) for j in runs]
            curves = [(x, y) for x, y in curves if len(x)]
            for x, y in curves:
                ax.plot(x, y, color=color, lw=0.8, alpha=0.35)
            if curves:
                end = min(x[-1] for x, _ in curves)
                grid = np.linspace(0.0, end, 60) if end > 0 else np.zeros(1)
                mean = np.mean([np.interp(grid, x, y) for x, y in curves], axis=0)
                ax.plot(grid, mean, color=color, lw=2, label=labels.get(name, name))
            ax.set_xlabel("learning time (simulated s)")
            ax.set_ylabel(ylabel)
    axes[2].axhline(0.0, color="k", ls="--", lw=1)
    axes[2].axhline(1.0, color="g", ls="--", lw=1)
    axes[0].set_ylim(-0.02, 1.05)
    axes[1].set_ylim(-0.02, 1.05)
    axes[0].legend(fontsize=8)
    wind = next(iter(r["wind_mps"] for runs in jobs.values() for j in runs for r in j.get("curve") or ()), None)
    at = f", seeded episodes at u = {wind:g} m/s" if wind is not None else ""
    return _save(fig, path, f"{results['experiment']}: learning curves{at}")


def eta_vs_wind(results: Results, jobs: Jobs, path: Path) -> Path | None:
    """eta and time within 80 m against u, one line per variant (paper Fig. 5a)."""
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    for i, v in enumerate(results["variants"]):
        u = np.array([r["wind_mps"] for r in v["table"]])
        for ax, key, se in ((axes[0], "eta_mean", "eta_se"), (axes[1], "time_in_thermal_frac", "time_in_thermal_se")):
            y = np.array([np.nan if r[key] is None else r[key] for r in v["table"]], float)
            e = np.array([0.0 if r[se] is None else r[se] for r in v["table"]], float)
            ax.errorbar(u, y, yerr=e, marker="o", capsize=3, color=f"C{i % 10}", label=v["label"])
    axes[0].axhline(0.0, color="k", ls="--", lw=1, label="baseline (eta 0)")
    axes[0].axhline(1.0, color="g", ls="--", lw=1, label="optimal (eta 1)")
    axes[0].set_ylabel("efficiency eta (mean +- se)")
    axes[1].set_ylabel("time within 80 m (fraction)")
    axes[1].set_ylim(-0.02, 1.05)
    for ax in axes:
        ax.set_xlabel("wind u (m/s)")
    axes[0].legend(fontsize=8)
    n = results["episodes"]
    return _save(fig, path, f"{results['experiment']}: {n} episodes per u and seed, {results['seeds']} seed(s)")


def memory(results: Results, jobs: Jobs, path: Path) -> Path | None:
    """eta (blue) and time within 80 m (red) against the memory size (paper Fig. 5b)."""
    rows = sorted((v["params"]["memory"], v["overall"]) for v in results["variants"] if "memory" in v["params"])
    if not rows:
        return None
    k = np.array([r[0] for r in rows])
    fig, ax = plt.subplots(figsize=(6.5, 4.2))
    eta = [np.nan if r[1]["eta_mean"] is None else r[1]["eta_mean"] for r in rows]
    ax.errorbar(k, eta, yerr=[r[1]["eta_se"] or 0.0 for r in rows], color="C0", marker="o", capsize=3)
    ax.set_xlabel("memory (previous 1 s frames)")
    ax.set_ylabel("efficiency eta", color="C0")
    ax.axhline(0.0, color="C0", ls=":", lw=1)
    twin = ax.twinx()
    inside = [np.nan if r[1]["time_in_thermal_frac"] is None else r[1]["time_in_thermal_frac"] for r in rows]
    twin.errorbar(k, inside, yerr=[r[1]["time_in_thermal_se"] or 0.0 for r in rows], color="C3", marker="s", capsize=3)
    twin.set_ylabel("time within 80 m (fraction)", color="C3")
    twin.set_ylim(0.0, 1.05)
    ax.set_xticks(k)
    winds = ", ".join(f"{u:g}" for u in results["winds"])
    return _save(fig, path, f"memory: evaluated at u = {winds} m/s")


def _at(results: Results, group: str) -> list[dict[str, Any]]:
    return [v for v in results["variants"] if v["params"].get("group") == group]


def thermal_grid(results: Results, jobs: Jobs, path: Path) -> Path | None:
    """eta (%) over the thermal's (z*, w*), with the mean climb rate and v_opt (paper Fig. 6a)."""
    cells = _at(results, "thermal")
    if not cells:
        return None
    ws = sorted({v["params"]["w_star_mps"] for v in cells})
    zs = sorted({v["params"]["z_star_m"] for v in cells})
    grid = np.full((len(ws), len(zs)), np.nan)
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for v in cells:
        i, j = ws.index(v["params"]["w_star_mps"]), zs.index(v["params"]["z_star_m"])
        row = v["table"][0]
        grid[i, j] = np.nan if row["eta_mean"] is None else 100.0 * row["eta_mean"]
        ax.text(
            j,
            i,
            f"{grid[i, j]:.0f} %\nv_z {row['climb_mean_mps']:+.2f}\nopt {row['v_opt_mps']:+.2f}",
            ha="center",
            va="center",
            fontsize=7,
        )
    image = ax.imshow(grid, origin="lower", cmap="viridis", vmin=0, vmax=100, aspect="auto")
    fig.colorbar(image, ax=ax, label="eta (%)")
    ax.set_xticks(range(len(zs)), [f"{z:g}" for z in zs])
    ax.set_yticks(range(len(ws)), [f"{w:g}" for w in ws])
    ax.set_xlabel("z* (m)")
    ax.set_ylabel("w* (m/s)")
    return _save(fig, path, f"robustness: other thermals, u = 3 m/s, {results['episodes']} episodes each")


def _nominal_climb(results: Results) -> float | None:
    nominal = _at(results, "nominal")
    return nominal[0]["table"][0]["climb_mean_mps"] if nominal else None


def _lines(
    ax, results: Results, group: str, key: str, x_key: str, labels: dict[str, str] | None = None, first_color: int = 0
) -> None:
    zero = _nominal_climb(results)
    series: dict[str, list[tuple[float, float, float]]] = {}
    for v in _at(results, group):
        row = v["table"][0]
        name = v["params"].get(key, group)
        series.setdefault(name, []).append((v["params"][x_key], row["climb_mean_mps"], row["climb_se"] or 0.0))
    for i, (name, points) in enumerate(series.items()):
        points = sorted(points)
        if zero is not None:
            points = [(0.0, zero, 0.0), *points]
        x, y, e = (np.array(t, float) for t in zip(*points))
        ax.errorbar(
            x,
            y,
            yerr=e,
            marker="o",
            capsize=3,
            color=f"C{(first_color + i) % 10}",
            label=(labels or {}).get(name, name),
        )


def _bounds(ax, results: Results) -> None:
    same = [v for v in results["variants"] if v["params"].get("group") != "thermal"]  # the nominal thermal's
    if same:
        row = same[0]["table"][0]
        ax.axhline(row["v_base_mps"], color="k", ls="--", lw=1, label=f"v_base {row['v_base_mps']:+.2f}")
        ax.axhline(row["v_opt_mps"], color="g", ls="--", lw=1, label=f"v_opt {row['v_opt_mps']:+.2f}")


def sensor_noise(results: Results, jobs: Jobs, path: Path) -> Path | None:
    """Climb rate against normalised noise on each sensor (paper Fig. 6b)."""
    if not _at(results, "sensor"):
        return None
    # lazy: loads numba, which importing this module does not need
    from thermalsoar.training.experiments.robustness import SENSOR_LABEL

    fig, ax = plt.subplots(figsize=(7, 4.5))
    _lines(ax, results, "sensor", "sensor", "level", SENSOR_LABEL)
    _bounds(ax, results)
    ax.set_xlabel("noise std / the variable's std")
    ax.set_ylabel("mean climb rate (m/s)")
    ax.legend(fontsize=8)
    return _save(fig, path, "robustness: sensor noise, u = 3 m/s")


def wind_noise(results: Results, jobs: Jobs, path: Path) -> Path | None:
    """Climb rate against noise on the u sensor and against physical gusts (paper Fig. 6c)."""
    if not (_at(results, "u_sensor") or _at(results, "gusts")):
        return None
    fig, ax = plt.subplots(figsize=(7, 4.5))
    _lines(ax, results, "u_sensor", "group", "std_mps", {"u_sensor": "u sensor noise"})
    _lines(ax, results, "gusts", "group", "std_mps", {"gusts": "gusts (u redrawn every 20 s)"}, 1)
    _bounds(ax, results)
    ax.set_xlabel("std (m/s), mean u = 3 m/s")
    ax.set_ylabel("mean climb rate (m/s)")
    ax.legend(fontsize=8)
    return _save(fig, path, "robustness: u-sensor noise against gusts")


# -- the tracks experiment (paper Figs. 8 and 9): results["agent"] and results["reference"] --------------
def _sides(results: Results) -> list[tuple[str, dict[str, Any], str]]:
    ref = results["reference"]
    where = "the paper's vultures" if ref["source"] == "paper" else f"IGC logs, {len(ref['segments'])} segments"
    return [
        (f"reference ({where})", ref, "C1"),
        (f"agent ({len(results['agent']['segments'])} segments)", results["agent"], "C0"),
    ]


def _values(side: dict[str, Any], key: str) -> np.ndarray:
    v = np.array([r[key] for r in side.get("segments") or () if r.get(key) is not None], float)
    return v[np.isfinite(v)]


def radius_hist(results: Results, jobs: Jobs, path: Path) -> Path | None:
    """The segments' circling radii, reference and agent (paper Fig. 8a, b)."""
    if "agent" not in results:
        return None
    sides = _sides(results)
    top = max([60.0, *(float(_values(s, "radius_m").max()) for _, s, _ in sides if len(_values(s, "radius_m")))])
    bins = np.linspace(0.0, 5.0 * np.ceil(top / 5.0), 31)
    fig, axes = plt.subplots(1, 2, figsize=(11, 4), sharex=True)
    for ax, (title, side, color) in zip(axes, sides):
        v = _values(side, "radius_m")
        if len(v):
            ax.hist(v, bins=bins, color=color)
        mean = side["stats"]["radius_m"]["mean"]
        if mean is not None:
            ax.axvline(mean, color="k", ls="--", lw=1, label=f"mean {mean:.1f} m")
            ax.legend(fontsize=8)
        if not len(v):
            ax.text(
                0.5,
                0.5,
                "no segments drawn:\nthe paper's text gives the mean only",
                ha="center",
                va="center",
                transform=ax.transAxes,
            )
        ax.set_title(title, fontsize=10)
        ax.set_xlabel("thermalling radius (m)")
        ax.set_ylabel("segments")
    return _save(fig, path, "tracks: circling radius per thermalling segment (Fig. 8a, b)")


def theta_hist(results: Results, jobs: Jobs, path: Path) -> Path | None:
    """Time at each theta in the segments, reference and agent (paper Fig. 8c, d): bars from
    the ground velocity (the paper's theta), dashed with the segment's drift removed."""
    if "agent" not in results:
        return None
    fig, axes = plt.subplots(1, 2, figsize=(11, 4), sharey=True)
    for ax, (title, side, color) in zip(axes, _sides(results)):
        ground, air = side.get("theta_ground"), side.get("theta_air")
        if ground and sum(ground):
            edges = np.linspace(-180.0, 180.0, len(ground) + 1)
            ax.bar(
                edges[:-1],
                np.asarray(ground) / sum(ground),
                width=np.diff(edges),
                align="edge",
                color=color,
                label="ground velocity",
            )
            ax.stairs(np.asarray(air) / max(1, sum(air)), edges, color="k", ls="--", label="drift removed")
            ax.legend(fontsize=8)
        else:
            ax.text(0.5, 0.5, "the paper: a peak around 180 deg", ha="center", va="center", transform=ax.transAxes)
        peak = side.get("theta_peak_deg")
        if peak is not None:
            ax.axvline(peak, color="tab:red", lw=1)
        ax.set_title(title, fontsize=10)
        ax.set_xlim(-180, 180)
        ax.set_xticks(range(-180, 181, 90))
        ax.set_xlabel("theta (deg; 0 headwind, +-180 tailwind)")
    axes[0].set_ylabel("fraction of the time")
    return _save(fig, path, "tracks: theta in the thermalling segments (Fig. 8c, d)")


def track_means(results: Results, jobs: Jobs, path: Path) -> Path | None:
    """Mean and standard deviation over segments of V, radius, v_z and bank (paper Fig. 9)."""
    if "agent" not in results:
        return None
    fig, axes = plt.subplots(1, 4, figsize=(13, 3.8))
    sides = _sides(results)
    for ax, (key, label) in zip(axes, STATS[:4]):
        for i, (_, side, color) in enumerate(sides):
            s = side["stats"][key]
            if s["mean"] is None:
                ax.text(i, 0.5, "n/a", ha="center", va="center", transform=ax.get_xaxis_transform())
                continue
            ax.bar(i, s["mean"], yerr=s["std"] or 0.0, capsize=5, color=color)
        ax.set_xticks([0, 1], ["reference", "agent"])
        ax.set_xlim(-0.6, 1.6)
        ax.set_title(label, fontsize=10)
        ax.axhline(0.0, color="k", lw=0.8)
    return _save(fig, path, "tracks: mean +- std over thermalling segments (Fig. 9)")


FIGURES: dict[str, Callable[[Results, Jobs, Path], Path | None]] = {
    "learning_curves": learning_curves,
    "eta_vs_wind": eta_vs_wind,
    "memory": memory,
    "thermal_grid": thermal_grid,
    "sensor_noise": sensor_noise,
    "wind_noise": wind_noise,
    "radius_hist": radius_hist,
    "theta_hist": theta_hist,
    "track_means": track_means,
}


FIGURES.update({name: cluster_plots.FIGURES[name] for name in ("cluster_sse", "cluster_tracks", "cluster_theta")})
