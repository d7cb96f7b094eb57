"""``thermalsoar track``: thermalling analysis of recorded flights (IGC), with plots.

For each file: what reading repaired (warnings), the flights found (take-off and landing),
the thermalling segments as a CSV table (:func:`~thermalsoar.training.analysis.track_export.thermal_table`:
start in UTC, position, entry and exit height, gain, climb, bank from radial acceleration,
radius by the paper's triangle method, wind from drift as speed and direction), a figure
with the longest thermal in plan view, the distributions of radius and bank, and climb
rate against theta (as the paper's Fig. 8 compares agent and vultures), an overview of
the whole flight, a GeoJSON file of the track and its thermals, and the viewer page with
the thermals marked (``--no-view``: none). Tracks are resampled to 1 Hz; where the fixes
are further apart than ``--max-gap-s`` bank, radius and airspeed are left out (NaN) and
the output says so. A missing, binary or malformed file is an error naming file and line.
"""

from __future__ import annotations

import argparse
import csv
from pathlib import Path
from typing import Any

import numpy as np

from thermalsoar.envs.errors import ConfigError
from thermalsoar.training.analysis.igc import read_igc_fixes
from thermalsoar.training.analysis.track_export import overview_figure, thermal_table, write_geojson
from thermalsoar.training.analysis.view_sources import track_source
from thermalsoar.training.outputs import clear_outputs, default_out
from thermalsoar.training.view_page import write_page


def _figure(name: str, track: Any, thermals: list, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 4, figsize=(16, 4), dpi=80)
    longest = max(thermals, key=lambda th: th.duration_s)
    sl = (track.time_s >= longest.start_s) & (track.time_s <= longest.end_s)
    ax = axes[0]
    sc = ax.scatter(
        track.east_m[sl], track.north_m[sl], c=np.gradient(track.height_m[sl]), cmap="coolwarm", s=5, vmin=-3, vmax=3
    )
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_title(f"longest thermal ({longest.duration_s:.0f} s, wind {longest.wind_mps:.1f} m/s)")
    ax.set_xlabel("east (m)")
    ax.set_ylabel("north (m)")
    fig.colorbar(sc, ax=ax, label="climb (m/s per sample)")
    for ax, key, color, label in (
        (axes[1], "radius_m", "tab:green", "thermalling radius (m)"),
        (axes[2], "bank_deg", "tab:orange", "mean bank (deg)"),
    ):
        values = [getattr(th, key) for th in thermals if th.resolved]
        if values:
            ax.hist(values, bins=12, color=color)
        else:
            ax.text(0.5, 0.5, "not estimated:\nfixes too far apart", ha="center", va="center", transform=ax.transAxes)
        ax.set_xlabel(label)
    axes[1].set_ylabel("thermals")
    theta = np.degrees(np.concatenate([th.theta_rad for th in thermals]))
    climb = np.concatenate([th.climb_series_mps for th in thermals])
    axes[3].hist2d(theta, climb, bins=(24, 24), range=((-180, 180), (-4, 6)), cmap="viridis")
    axes[3].set_xlabel("theta (deg, 0 = headwind)")
    axes[3].set_ylabel("climb rate (m/s)")
    fig.suptitle(f"{name}: {len(thermals)} thermals")
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def _clock(track: Any, t_s: float) -> str:
    if not np.isfinite(track.start_utc_s):
        return f"t = {t_s:.0f} s"
    s = round(float(track.start_utc_s + t_s)) % 86400
    return f"{s // 3600:02d}:{s % 3600 // 60:02d}:{s % 60:02d} UTC"


#: the shortest thermal --min-duration-s accepts, s: three 1 Hz samples (a rate of turn needs them)
MIN_DURATION_S = 3.0


def output_names(files: list[str]) -> list[str]:
    """One output name per file, distinct: the file's stem, printable (bytes of a file name
    that are not UTF-8 become '_'), prefixed with its folder's name where two files share a
    stem (``a/flight.igc``, ``b/flight.igc``), numbered where even that repeats."""
    import os

    def printable(text: str) -> str:
        return os.fsencode(text).decode("utf-8", "replace").replace("\ufffd", "_").replace(os.sep, "_")

    stems = [printable(Path(f).stem) or "track" for f in files]
    names = [
        f"{printable(Path(f).resolve().parent.name)}_{stem}" if stems.count(stem) > 1 else stem
        for f, stem in zip(files, stems)
    ]
    out: list[str] = []
    for name in names:
        candidate, k = name, 2
        while candidate in out:
            candidate, k = f"{name}-{k}", k + 1
        out.append(candidate)
    return out


def output_patterns(name: str) -> tuple[str, ...]:
    """The files ``track`` writes for one flight (cleared before it writes them again)."""
    return (
        f"{name}.geojson",
        f"{name}_overview.png",
        f"{name}_view.html",
        f"{name}_thermals.csv",
        f"{name}_thermals.png",
    )


def _run(args: argparse.Namespace) -> int:
    import dataclasses

    # lazy: loads numba, which importing this module does not need
    from thermalsoar.training.analysis.tracks import (
        MAX_INTERP_GAP_S,
        FlightDetection,
        find_thermals,
        flight_segments,
        read_igc,
    )

    max_gap_s = MAX_INTERP_GAP_S if args.max_gap_s is None else args.max_gap_s
    if not 0.0 < max_gap_s <= 60.0:
        raise ConfigError(f"--max-gap-s must be in (0, 60] s, got {max_gap_s}")
    if not MIN_DURATION_S <= args.min_duration_s <= 3600.0:
        raise ConfigError(
            f"--min-duration-s must be in [{MIN_DURATION_S:g}, 3600] s (a thermal needs three 1 Hz "
            f"samples), got {args.min_duration_s}"
        )
    out = Path(args.out) if args.out else default_out("track")
    out.mkdir(parents=True, exist_ok=True)
    detection = FlightDetection()
    for file, name in zip(args.files, output_names(args.files)):
        track = dataclasses.replace(read_igc(file, max_gap_s=max_gap_s), name=name)
        clear_outputs(out, output_patterns(name))
        thermals = find_thermals(track, min_duration_s=args.min_duration_s, flight=detection)
        print(
            f"{track.name}: {len(track.time_s)} samples at 1 Hz over {track.time_s[-1] / 60:.0f} min "
            f"(fixes every {track.fix_interval_s:g} s), {len(thermals)} thermals of >= {args.min_duration_s:.0f} s"
        )
        for warning in track.warnings:
            print(f"  warning: {warning}")
        flights = flight_segments(track, detection)
        for k, (a, b) in enumerate(flights, start=1):
            print(
                f"  flight {k}: take-off {_clock(track, track.time_s[a])}, landing {_clock(track, track.time_s[b - 1])}"
                f" ({(track.time_s[b - 1] - track.time_s[a]) / 60:.0f} min)"
            )
        if not flights:
            print("  no flight found (never above the ground-speed and height-change thresholds)")
        fixes = read_igc_fixes(file)
        origin = (float(fixes.lat_deg[0]), float(fixes.lon_deg[0]))
        rows = thermal_table(track, thermals, origin, fixes.date)
        write_geojson(out / f"{track.name}.geojson", track, rows, origin, fixes.date)
        overview_figure(track, thermals, out / f"{track.name}_overview.png", f"{track.name}: the whole flight")
        if not args.no_view:
            write_page([track_source(track, thermals)], out / f"{track.name}_view.html", f"{track.name} (IGC)")
        if not thermals:
            continue
        if not all(th.resolved for th in thermals):
            print(
                f"  bank, radius and airspeed not estimated for {sum(not th.resolved for th in thermals)} thermals: "
                f"fixes more than --max-gap-s {max_gap_s:g} s apart (NaN in the table; a larger --max-gap-s "
                "estimates them from sparser fixes, less accurately)"
            )
        for row in rows:
            print(
                f"  thermal {row['thermal']}: {row['start_utc'] or _clock(track, row['start_s'])}, "
                f"{row['lat_deg']:.5f} {row['lon_deg']:.5f}, {row['entry_height_m']:.0f} -> "
                f"{row['exit_height_m']:.0f} m ({row['gain_m']:+.0f} m, {row['climb_mps']:+.2f} m/s), "
                f"wind {row['wind_mps']:.1f} m/s from {row['wind_from_deg']:.0f} deg"
            )
        with open(out / f"{track.name}_thermals.csv", "w", newline="") as fh:
            writer = csv.DictWriter(fh, fieldnames=list(rows[0]))
            writer.writeheader()
            writer.writerows(rows)
        for key, unit in (
            ("climb_mps", "m/s"),
            ("wind_mps", "m/s"),
            ("airspeed_mps", "m/s"),
            ("bank_deg", "deg"),
            ("radius_m", "m"),
        ):
            values = np.array([r[key] for r in rows], dtype=float)
            values = values[np.isfinite(values)]
            if len(values):
                print(f"  {key:13s} mean {np.mean(values):7.2f} {unit}, sd {np.std(values):6.2f}")
        _figure(track.name, track, thermals, out / f"{track.name}_thermals.png")
    print(f"tables, figures, GeoJSON{'' if args.no_view else ' and viewer pages'} written to {out}/")
    return 0


def add_parser(subparsers: Any) -> None:
    p = subparsers.add_parser("track", help="thermalling analysis of recorded flights (IGC files)")
    p.add_argument("files", nargs="+", help="IGC files")
    p.add_argument(
        "--min-duration-s",
        type=float,
        default=100.0,
        help=f"shortest thermal kept, in [{MIN_DURATION_S:g}, 3600] s (paper: 100 s)",
    )
    p.add_argument(
        "--max-gap-s",
        type=float,
        default=None,
        help="longest gap between fixes interpolated for bank, radius and airspeed (default: 2 s)",
    )
    p.add_argument("--out", default=None, help="output folder (default runs/track)")
    p.add_argument("--no-view", action="store_true", help="no viewer page (NAME_view.html) beside the figures")
    p.set_defaults(func=_run)
