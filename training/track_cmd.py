"""``thermalsoar track``: thermalling analysis of recorded flights (IGC), with plots.

For each file: the thermalling segments (wind from drift, climb, bank from radial
acceleration, radius by the paper's triangle method) as a CSV table, and a figure with
the longest thermal in plan view, the distributions of radius and bank, and climb rate
against theta (as the paper's Fig. 8 compares agent and vultures).
"""

from __future__ import annotations

import argparse
import csv
from pathlib import Path
from typing import Any

import numpy as np


def _figure(name: str, track: Any, thermals: list, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 4, figsize=(16, 4), dpi=80)
    longest = max(thermals, key=lambda th: th.duration_s)
    sl = (track.time_s >= longest.start_s) & (track.time_s <= longest.end_s)
    ax = axes[0]
    sc = ax.scatter(track.east_m[sl], track.north_m[sl], c=np.gradient(track.height_m[sl]), cmap="coolwarm",
                    s=5, vmin=-3, vmax=3)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_title(f"longest thermal ({longest.duration_s:.0f} s, wind {longest.wind_mps:.1f} m/s)")
    ax.set_xlabel("east (m)")
    ax.set_ylabel("north (m)")
    fig.colorbar(sc, ax=ax, label="climb (m/s per sample)")
    axes[1].hist([th.radius_m for th in thermals], bins=12, color="tab:green")
    axes[1].set_xlabel("thermalling radius (m)")
    axes[1].set_ylabel("thermals")
    axes[2].hist([th.bank_deg for th in thermals], bins=12, color="tab:orange")
    axes[2].set_xlabel("mean bank (deg)")
    theta = np.degrees(np.concatenate([th.theta_rad for th in thermals]))
    climb = np.concatenate([th.climb_series_mps for th in thermals])
    axes[3].hist2d(theta, climb, bins=(24, 24), range=((-180, 180), (-4, 6)), cmap="viridis")
    axes[3].set_xlabel("theta (deg, 0 = headwind)")
    axes[3].set_ylabel("climb rate (m/s)")
    fig.suptitle(f"{name}: {len(thermals)} thermals")
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def _run(args: argparse.Namespace) -> int:
    from thermalsoar.training.tracks import find_thermals, read_igc

    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    for file in args.files:
        track = read_igc(file)
        thermals = find_thermals(track, min_duration_s=args.min_duration_s)
        print(f"{track.name}: {len(track.time_s)} fixes over {track.time_s[-1] / 60:.0f} min, "
              f"{len(thermals)} thermals of >= {args.min_duration_s:.0f} s")
        if not thermals:
            continue
        rows = [th.summary() for th in thermals]
        with open(out / f"{track.name}_thermals.csv", "w", newline="") as fh:
            writer = csv.DictWriter(fh, fieldnames=list(rows[0]))
            writer.writeheader()
            writer.writerows(rows)
        for key, unit in (("climb_mps", "m/s"), ("wind_mps", "m/s"), ("airspeed_mps", "m/s"),
                          ("bank_deg", "deg"), ("radius_m", "m")):
            values = [r[key] for r in rows]
            print(f"  {key:13s} mean {np.mean(values):7.2f} {unit}, sd {np.std(values):6.2f}")
        _figure(track.name, track, thermals, out / f"{track.name}_thermals.png")
    print(f"tables and figures written to {out}/")
    return 0


def add_parser(subparsers: Any) -> None:
    p = subparsers.add_parser("track", help="thermalling analysis of recorded flights (IGC files)")
    p.add_argument("files", nargs="+", help="IGC files")
    p.add_argument("--min-duration-s", type=float, default=100.0, help="shortest thermal kept (paper: 100 s)")
    p.add_argument("--out", default="out/tracks")
    p.set_defaults(func=_run)
