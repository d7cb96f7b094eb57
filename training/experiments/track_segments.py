"""Per thermalling segment, the figures the tracks experiment compares (paper Figs. 8-9).

The agent's episodes and the reference IGC logs go through one analysis,
:func:`~thermalsoar.training.analysis.tracks.find_thermals` (1 Hz tracks, thermalling segments,
wind from drift, radius by the ABA/BAB triangles, bank from radial acceleration), and
:func:`segments_of` turns each segment into one row: ground speed V and theta as the
paper defines them (the ground velocity, its angle with the wind), the analysis' radius,
climb, bank and drift-free airspeed, and for a simulated track the bank actually flown.
Statistics are over segments, one value each, as Fig. 9's bars.
"""

from __future__ import annotations

import hashlib
import math
import time
from collections import Counter
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from thermalsoar.envs.errors import ConfigError, TrackError
from thermalsoar.envs.observation import theta_rad
from thermalsoar.training.episodes import episode_seed, run_episode

MIN_SEGMENT_S = 100.0
#: reference segments in stronger wind are left out (the paper chose its vulture segments by
#: their wind; the shipped agents were trained and evaluated up to 6-6.5 m/s)
MAX_WIND_MPS = 6.0
THETA_BINS = 36  # 10 deg
#: the peak is read after a circular 1-2-1 running mean over neighbouring bins (30 deg), so one
#: noisy bin does not make it, and a single full bin still wins over its neighbours
THETA_SMOOTH = (1.0, 2.0, 1.0)
#: (key, label) of the per-segment figures, Fig. 9's four first
STATS = (
    ("speed_mps", "V, ground speed (m/s)"),
    ("radius_m", "radius (m)"),
    ("climb_mps", "v_z (m/s)"),
    ("bank_deg", "bank sigma, estimated (deg)"),
    ("airspeed_mps", "airspeed, drift removed (m/s)"),
    ("bank_true_deg", "bank sigma, flown (deg)"),
)
#: what the paper's text states of its vulture data (no logs ship with the project)
PAPER = {
    "source": "paper",
    "citation": "Flato et al. 2024, Results, 'Comparing the RL agent to soaring vultures data' and Fig. 8: "
    "243 vulture thermalling segments of >= 100 s (9.4 h); mean circling radius about 30 m; the theta "
    "distribution peaks around 180 deg",
    "segments": 243,
    "radius_mean_m": 30.0,
    "theta_peak_deg": 180.0,
}
SEGMENT_FIELDS = (
    "source",
    "name",
    "wind_mps",
    "start_s",
    "duration_s",
    "speed_mps",
    "airspeed_mps",
    "radius_m",
    "climb_mps",
    "bank_deg",
    "bank_true_deg",
    "turn_direction",
)


# -- segments of a track ---------------------------------------------------------------------------
def theta_counts(theta_rad: np.ndarray) -> np.ndarray:
    """Samples per 10 deg bin of theta over [-180, 180] deg."""
    return np.histogram(np.asarray(theta_rad, float), bins=THETA_BINS, range=(-math.pi, math.pi))[0]


def theta_peak_deg(counts: Sequence[float]) -> float | None:
    """The centre of the fullest bin after a circular running mean (None without samples)."""
    c = np.asarray(counts, float)
    if not c.sum():
        return None
    half = len(THETA_SMOOTH) // 2
    smooth = sum(w * np.roll(c, k - half) for k, w in enumerate(THETA_SMOOTH))
    width = 360.0 / THETA_BINS
    return float(-180.0 + width * (int(np.argmax(smooth)) + 0.5))


def segments_of(
    track: Any,
    source: str,
    flight: Any = None,
    bank_rad: np.ndarray | None = None,
    max_wind_mps: float = math.inf,
) -> dict[str, Any]:
    """The thermalling segments of one track (:func:`~thermalsoar.training.analysis.tracks.find_thermals`)
    as rows of the figures compared, with the theta histograms of the resolved ones.

    ``flight``: the take-off/landing detection (None: all of it is flight, as a simulated
    episode is); ``bank_rad``: the bank flown per sample (simulated tracks), beside the
    estimate. Unresolved segments (fixes too sparse for radius and bank) and those in wind
    above ``max_wind_mps`` are counted only."""
    # lazy: loads numba, which importing this module does not need
    from thermalsoar.training.analysis.tracks import find_thermals, resample_track

    track = resample_track(track)
    vn, ve = np.gradient(track.north_m, track.time_s), np.gradient(track.east_m, track.time_s)
    rows, left_out = [], Counter()
    ground, air = np.zeros(THETA_BINS, int), np.zeros(THETA_BINS, int)
    for th in find_thermals(track, min_duration_s=MIN_SEGMENT_S, flight=flight):
        if not th.resolved or th.wind_mps > max_wind_mps:
            left_out["unresolved" if not th.resolved else "windy"] += 1
            continue
        at = (track.time_s >= th.start_s - 1e-6) & (track.time_s <= th.end_s + 1e-6)
        course = np.arctan2(ve[at], vn[at])
        ground += theta_counts(theta_rad(course, th.wind_north_mps, th.wind_east_mps, float(th.turn_direction)))
        air += theta_counts(th.theta_rad)
        flown = math.nan if bank_rad is None else float(np.degrees(np.mean(np.abs(np.asarray(bank_rad)[at]))))
        row = {
            "source": source,
            "name": track.name,
            "wind_mps": th.wind_mps,
            "start_s": th.start_s,
            "duration_s": th.duration_s,
            "speed_mps": float(np.mean(np.hypot(vn[at], ve[at]))),
            "airspeed_mps": th.airspeed_mps,
            "radius_m": th.radius_m,
            "climb_mps": th.climb_mps,
            "bank_deg": th.bank_deg,
            "bank_true_deg": flown,
            "turn_direction": int(th.turn_direction),
        }
        rows.append({k: round(v, 4) if isinstance(v, float) else v for k, v in row.items()})
    return {
        "segments": rows,
        "unresolved": left_out["unresolved"],
        "windy": left_out["windy"],
        "theta_ground": ground.tolist(),
        "theta_air": air.tolist(),
    }


def pooled(parts: Sequence[dict[str, Any]]) -> dict[str, Any]:
    """The segments, counts and theta histograms of several tracks (or jobs) together."""
    return {
        "segments": [r for p in parts for r in p["segments"]],
        "unresolved": sum(int(p["unresolved"]) for p in parts),
        "windy": sum(int(p["windy"]) for p in parts),
        "theta_ground": [int(x) for x in np.sum([p["theta_ground"] for p in parts] or [[0] * THETA_BINS], axis=0)],
        "theta_air": [int(x) for x in np.sum([p["theta_air"] for p in parts] or [[0] * THETA_BINS], axis=0)],
    }


# -- the agent ---------------------------------------------------------------------------------------
def episode_winds(winds_mps: Sequence[float], episodes: int, base_seed: int = 0) -> list[tuple[float, int, int]]:
    """(u, index at that u, seed) of ``episodes`` episodes whose winds are the midpoint
    quantiles of ``winds_mps`` rounded to 0.1 m/s (five winds and 100 episodes: 20 each, with
    the starts ``evaluate --seed 0`` flies)."""
    if isinstance(episodes, bool) or not isinstance(episodes, int) or episodes < 1:
        raise ConfigError(f"--episodes must be an integer >= 1, got {episodes!r}")
    w = sorted(float(u) for u in winds_mps)
    if not w:
        raise ConfigError("no wind speeds to fly the agent at")
    seen: Counter = Counter()
    out = []
    for k in range(episodes):
        u = round(w[min(len(w) - 1, int((k + 0.5) * len(w) / episodes))], 1)
        out.append((u, seen[u], episode_seed(base_seed, u, seen[u])))
        seen[u] += 1
    return out


def fly_chunk(job: dict[str, Any]) -> dict[str, Any]:
    """One job: fly its episodes with the model, analyse each trajectory, write result.json."""
    import json

    # lazy: load Stable-Baselines3 and numba, which importing this module does not need
    from thermalsoar.envs.soaring_env import ThermalSoaringEnv
    from thermalsoar.training.analysis.tracks import Track
    from thermalsoar.training.experiments.job import finite
    from thermalsoar.training.learn.callbacks import write_atomic
    from thermalsoar.training.policies.policy import load_policy

    t0 = time.monotonic()
    env = ThermalSoaringEnv(**job["env_options"])
    parts, episodes = [], []
    try:
        policy = load_policy(job["model"], env.config)
        for u, i, seed in job["spec"]["episodes"]:
            summary, tr = run_episode(env, policy, seed, {"wind_mps": float(u)})
            xyz = (np.asarray(tr[k], float) for k in ("time_s", "north_m", "east_m", "height_m"))
            found = segments_of(Track(*xyz, name=f"u{u:g}-e{i}"), "agent", None, np.asarray(tr["bank_rad"], float))
            parts.append(found)
            episodes.append(
                {
                    "wind_mps": u,
                    "index": i,
                    "seed": seed,
                    "termination": summary["termination"],
                    "duration_s": round(float(summary["duration_s"]), 1),
                    "mean_climb_mps": round(float(summary["mean_climb_mps"]), 4),
                    "segments": len(found["segments"]),
                }
            )
    finally:
        env.close()
    result = finite(
        {"spec": job["spec"], "episodes": episodes, **pooled(parts), "wall_s": round(time.monotonic() - t0, 1)}
    )
    # lazy: loads numba, which importing this module does not need
    from thermalsoar.training.experiments.job import RESULT_NAME

    path = Path(job["run_dir"]) / RESULT_NAME
    path.parent.mkdir(parents=True, exist_ok=True)
    write_atomic(path, lambda p: p.write_text(json.dumps(result, indent=1, allow_nan=False)))
    return result


# -- the reference -------------------------------------------------------------------------------------
def igc_files(paths: Sequence[str | Path]) -> list[Path]:
    """The IGC files named, folders searched (recursively) for ``*.igc`` in any case."""
    out = []
    for p in map(Path, paths):
        if p.is_dir():
            out += sorted(f for f in p.rglob("*") if f.is_file() and f.suffix.lower() == ".igc")
        elif p.is_file():
            out.append(p)
        else:
            raise ConfigError(f"--igc {str(p)!r}: no such file or folder")
    if not out:
        raise ConfigError(f"--igc {', '.join(map(str, paths))}: no .igc files there")
    return out


def reference_from_igc(paths: Sequence[str | Path], log: Callable[[str], None] = print) -> dict[str, Any]:
    """Thermalling segments of >= 100 s in the IGC logs, in wind up to :data:`MAX_WIND_MPS`.

    A file that cannot be read is reported and skipped, as is one whose bytes repeat an
    earlier file's (the same flight twice would count twice)."""
    # lazy: loads numba, which importing this module does not need
    from thermalsoar.training.analysis.tracks import FlightDetection, read_igc

    files, skipped, seen, parts = [], [], {}, []
    for path in igc_files(paths):
        digest = hashlib.sha256(path.read_bytes()).hexdigest()
        if digest in seen:
            skipped.append({"file": path.name, "why": f"the same bytes as {seen[digest]}"})
            continue
        seen[digest] = path.name
        try:
            track = read_igc(path)
        except TrackError as exc:
            skipped.append({"file": path.name, "why": str(exc).replace(str(path), path.name)})
            log(f"  skipped {path.name}: {skipped[-1]['why']}")
            continue
        found = segments_of(track, "reference", FlightDetection(), max_wind_mps=MAX_WIND_MPS)
        parts.append(found)
        files.append(
            {
                "file": path.name,
                "fix_interval_s": track.fix_interval_s,
                **{k: len(found[k]) if k == "segments" else found[k] for k in ("segments", "unresolved", "windy")},
            }
        )
    out = {"source": "igc", "files": files, "skipped": skipped, **pooled(parts)}
    if not out["segments"]:
        raise ConfigError(
            f"no thermalling segments of >= {MIN_SEGMENT_S:g} s with a resolved radius in wind <= "
            f"{MAX_WIND_MPS:g} m/s in the --igc logs ({len(files)} read, {len(skipped)} skipped)"
        )
    return out


# -- figures compared and claims ---------------------------------------------------------------------
def statistics(segments: Sequence[dict[str, Any]]) -> dict[str, dict[str, float | int | None]]:
    """Mean and standard deviation over segments (one value each, as Fig. 9's bars) per figure."""
    out: dict[str, dict[str, float | int | None]] = {}
    for key, _ in STATS:
        v = np.array([r[key] for r in segments if r.get(key) is not None], float)
        v = v[np.isfinite(v)]
        out[key] = {
            "mean": float(v.mean()) if len(v) else None,
            "std": float(v.std(ddof=1)) if len(v) > 1 else None,
            "n": len(v),
        }
    return out


def summarize(side: dict[str, Any]) -> dict[str, Any]:
    """A side (agent or IGC reference) with its statistics and theta peaks."""
    return {
        **side,
        "stats": statistics(side["segments"]),
        "theta_peak_deg": theta_peak_deg(side["theta_ground"]),
        "theta_air_peak_deg": theta_peak_deg(side["theta_air"]),
    }


def paper_reference() -> dict[str, Any]:
    """The reference when no logs are given: the paper's stated figures only."""
    stats = {key: {"mean": None, "std": None, "n": 0} for key, _ in STATS}
    stats["radius_m"] = {"mean": PAPER["radius_mean_m"], "std": None, "n": PAPER["segments"]}
    return {**PAPER, "segments": [], "stats": stats, "theta_ground": None, "theta_air": None}
