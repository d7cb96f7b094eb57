"""The clusters experiment's figures, after the paper's Fig. 7b and c (and the SSE knee).

Each function has the signature of :data:`.plots.FIGURES` and reads the analysis the job
stored in its result (:func:`.clusters.analyse_job`) of the first analysed seed. Every age
is clustered on its own, so a colour means the same cluster within one age's panels only.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from thermalsoar.training.experiments.plot_style import Jobs, Results, _save, plt


def _first(jobs: Jobs) -> tuple[int, dict[str, Any]] | None:
    """(seed, analysis) of the first job with an analysis."""
    for runs in jobs.values():
        for job in runs:
            if job.get("analysis"):
                return int(job["seed"]), job["analysis"]
    return None


def _title(age: dict[str, Any]) -> str:
    return f"{age['age']} (step {age.get('step', '?')}, curve eta {age.get('curve_eta', float('nan')):+.2f})"


def cluster_sse(results: Results, jobs: Jobs, path: Path) -> Path | None:
    """SSE / SSE(k = 1) against k for each age, the chosen k (the knee) marked."""
    found = _first(jobs)
    if found is None:
        return None
    seed, analysis = found
    fig, ax = plt.subplots(figsize=(6.5, 4.2))
    for i, age in enumerate(analysis["ages"]):
        k, sse = (np.array(c, float) for c in zip(*age["sse_by_k"]))
        y = sse / sse[0] if sse[0] > 0 else sse
        ax.plot(k, y, marker="o", color=f"C{i}", label=f"{_title(age)}: k = {age['k']}")
        chosen = int(np.flatnonzero(k == age["k"])[0])
        ax.plot(k[chosen], y[chosen], marker="*", ms=16, color=f"C{i}", mec="k")
    ax.set_xlabel("k (clusters)")
    ax.set_ylabel("SSE / SSE(k = 1)")
    ax.legend(fontsize=8)
    return _save(fig, path, f"clusters: k-means SSE and the knee (seed {seed})")


def cluster_tracks(results: Results, jobs: Jobs, path: Path) -> Path | None:
    """Tracks around the drifting thermal's centre, each decision coloured by its cluster (Fig. 7b)."""
    found = _first(jobs)
    if found is None:
        return None
    seed, analysis = found
    ages = analysis["ages"]
    rows = max(len(a["tracks"]) for a in ages)
    fig, axes = plt.subplots(rows, len(ages), figsize=(4.6 * len(ages), 4.4 * rows), squeeze=False)
    for j, age in enumerate(ages):
        for i in range(rows):
            ax = axes[i, j]
            if i >= len(age["tracks"]):
                ax.set_axis_off()
                continue
            track = age["tracks"][i]
            north, east, label = (np.asarray(track[k]) for k in ("north_m", "east_m", "label"))
            ax.plot(north, east, color="0.8", lw=0.8, zorder=1)
            for c in range(age["k"]):
                on = label == c
                if on.any():
                    ax.scatter(north[on], east[on], s=7, color=f"C{c}", label=f"cluster {c}", zorder=2)
            ax.plot(north[:1], east[:1], marker="^", color="k", ms=8, zorder=3)
            ax.plot(0.0, 0.0, marker="x", color="k", ms=8)
            ax.set_aspect("equal", adjustable="datalim")
            ax.set_title(f"{_title(age)}, u = {track['wind_mps']:g} m/s", fontsize=9)
            ax.set_xlabel("downwind from the centre (m)")
            ax.set_ylabel("crosswind (m)")
            ax.legend(fontsize=7, markerscale=2)
    return _save(fig, path, f"clusters: tracks coloured by cluster (start ^, thermal centre x; seed {seed})")


def cluster_theta(results: Results, jobs: Jobs, path: Path) -> Path | None:
    """Each cluster's distribution over theta, for each age (Fig. 7c)."""
    found = _first(jobs)
    if found is None:
        return None
    seed, analysis = found
    ages = analysis["ages"]
    bins = int(analysis["theta_bins"])
    centres = -180.0 + (np.arange(bins) + 0.5) * 360.0 / bins
    fig, axes = plt.subplots(1, len(ages), figsize=(4.8 * len(ages), 4.0), squeeze=False, sharey=True)
    for ax, age in zip(axes[0], ages):
        counts = np.asarray(age["theta_histogram"], float)
        for c, row in enumerate(counts):
            if row.sum() > 0:
                share = row / row.sum()
                ax.step(centres, share, where="mid", color=f"C{c}", label=f"cluster {c} ({int(row.sum())} steps)")
        ax.set_xticks(np.arange(-180, 181, 90))
        ax.set_xlabel("theta (deg, 0 = headwind)")
        ax.set_title(f"{_title(age)}\ntheta association {age['theta_association']:.2f}", fontsize=9)
        ax.legend(fontsize=7)
    axes[0, 0].set_ylabel("share of the cluster's time steps")
    return _save(fig, path, f"clusters: labels over theta, {360 // bins} deg bins (seed {seed})")


FIGURES = {"cluster_sse": cluster_sse, "cluster_tracks": cluster_tracks, "cluster_theta": cluster_theta}
