"""Every shipped agent on the SITL vehicle, with a stock ArduPlane's attitude limits and
with the limits hil/README.md recommends: climb and decisions clipped.

Each flight is ``scripts/bench_mavlink.py``'s (the project's SITL and the bridge as two
processes on loopback UDP, the agent's own plant, glider and thermal); the starts are
seeded: north and east uniform in +-50 m of the thermal's core at the start height (a
leaning plume's core is hundreds of metres downwind of its base there), heading uniform,
the same for every agent and limit set. Results go to ``--out`` as one CSV row per flight (a rerun
skips the flights already there, so an interrupted run resumes) and a Markdown table.
Usage::

    python scripts/sitl_limits.py --out training/agents/sitl_limits [--flights 5] [--wind-mps 0 3 6]

A flight the vehicle ended before ``--duration-s`` (a crash, the vehicle gone) is counted
in the table's "ended early" column and scored as the aircraft lost (its start height
over the flight's duration), never by its shorter span.
"""

from __future__ import annotations

import argparse
import csv
import functools
import sys
import time
from pathlib import Path

import numpy as np

from thermalsoar.envs.atmosphere import Atmosphere
from thermalsoar.envs.config import EnvConfig
from thermalsoar.training.config import load_config

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_mavlink import fly_sitl  # the flight, shared with the benchmark

ROOT = Path(__file__).resolve().parents[1]
#: (name, ROLL_LIMIT_DEG, PTCH_LIM_MAX_DEG, PTCH_LIM_MIN_DEG)
LIMIT_SETS = (("stock", 45.0, 20.0, -25.0), ("recommended", 60.0, 45.0, -25.0))
FIELDS = (
    "agent",
    "plant",
    "limits",
    "wind_mps",
    "flight",
    "start_north_m",
    "start_east_m",
    "heading_deg",
    "span_s",
    "climb_mps",
    "decisions",
    "decisions_clipped",
    "frames",
    "frames_clipped",
    "ended_early",
    "wall_s",
)


def starts(flights: int, seed: int) -> list[tuple[float, float, float]]:
    rng = np.random.default_rng(seed)
    return [
        (float(rng.uniform(-50, 50)), float(rng.uniform(-50, 50)), float(rng.uniform(0, 360))) for _ in range(flights)
    ]


@functools.cache  # once per agent and wind, not once per flight
def core_offset_m(agent: str, wind_mps: float) -> tuple[float, float]:
    """Where the agent's thermal has its core at the start height, from its base, m (north,
    east): the SITL places its start from the base, the env from the core at that height."""
    options = load_config(Path(agent).parent / "config.yaml").env_options()
    options.pop("wind_range_mps", None)
    cfg = EnvConfig().replace(**options)
    thermal = cfg.thermal()
    north, east = Atmosphere(thermal, wind_mps).centre_ne_m(cfg.start_height_m, 0.0)
    n0, e0 = thermal.centre_start_ne_m
    return north - n0, east - e0


def summary(rows: list[dict]) -> str:
    """The Markdown table: per agent, limit set and wind, over its flights."""
    out = [
        "| agent | plant | limits | u (m/s) | flights | climb mean (m/s) | climb std | decisions clipped "
        "| ended early |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    keys = sorted(
        {(r["agent"], r["plant"], r["limits"], float(r["wind_mps"])) for r in rows},
        key=lambda k: (k[0], [s[0] for s in LIMIT_SETS].index(k[2]), k[3]),
    )
    for agent, plant, limits, u in keys:
        sel = [
            r for r in rows if (r["agent"], r["plant"], r["limits"], float(r["wind_mps"])) == (agent, plant, limits, u)
        ]
        climb = np.array([float(r["climb_mps"]) for r in sel])
        clipped = sum(int(r["decisions_clipped"]) for r in sel) / max(1, sum(int(r["decisions"]) for r in sel))
        early = sum(r["ended_early"] in ("1", 1, True, "True") for r in sel)
        out.append(
            f"| {agent} | {plant} | {limits} | {u:g} | {len(sel)} | {climb.mean():+.3f} | "
            f"{climb.std(ddof=1) if len(sel) > 1 else 0.0:.3f} | {100 * clipped:.1f} % | {early} |"
        )
    return "\n".join(out) + "\n"


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--agents", nargs="*", default=None, help="agent zips (default: every training/agents/*/model.zip)")
    p.add_argument("--wind-mps", "--winds", dest="winds", nargs="*", type=float, default=[0.0, 3.0, 6.0])
    p.add_argument("--flights", type=int, default=5)
    p.add_argument("--duration-s", type=float, default=120.0)
    p.add_argument("--speedup", type=float, default=10.0)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--out", type=Path, required=True, help="folder for flights.csv and table.md")
    a = p.parse_args()
    if a.flights < 1:
        p.error(f"--flights must be >= 1, got {a.flights}")
    if a.duration_s <= 10 or a.speedup <= 0:
        p.error("--duration-s must be > 10 and --speedup > 0")
    agents = a.agents or [str(z.relative_to(ROOT)) for z in sorted((ROOT / "training" / "agents").glob("*/model.zip"))]
    a.out.mkdir(parents=True, exist_ok=True)
    path = a.out / "flights.csv"
    rows: list[dict] = []
    if path.exists():
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    done = {(r["agent"], r["limits"], float(r["wind_mps"]), int(r["flight"])) for r in rows}
    plan = [
        (agent, lim, u, k, start)
        for agent in agents
        for lim in LIMIT_SETS
        for u in a.winds
        for k, start in enumerate(starts(a.flights, a.seed))
    ]
    todo = [x for x in plan if (Path(x[0]).parent.name, x[1][0], x[2], x[3]) not in done]
    print(f"{len(plan)} flights planned, {len(plan) - len(todo)} already in {path}", flush=True)
    new_file = not path.exists()
    with open(path, "a", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=FIELDS)
        if new_file:
            writer.writeheader()
        for i, (agent, (name, roll, pmax, pmin), u, k, (north, east, heading)) in enumerate(todo):
            t0 = time.monotonic()
            dn, de = core_offset_m(agent, u)
            north, east = north + dn, east + de
            args = argparse.Namespace(
                agent=agent,
                plant=None,
                vehicle_limits=f"{roll},{pmax},{pmin}",
                vehicle_dynamics=None,
                keep_logs=None,
                speedup=a.speedup,
                duration_s=a.duration_s,
                wind_mps=u,
                start_north=north,
                start_east=east,
                heading_deg=heading,
                command_rate_hz=10.0,
            )
            try:
                flight = fly_sitl(args)
            except RuntimeError as exc:
                print(f"{agent} {name} u={u:g} flight {k}: {exc}", file=sys.stderr, flush=True)
                continue
            early = flight["span_s"] < a.duration_s - 2.0
            start_h = float(flight["rows"][0]["height_m"])
            climb = -start_h / a.duration_s if early else flight["climb_mps"]
            row = {
                "agent": Path(agent).parent.name,
                "plant": flight["plant"],
                "limits": name,
                "wind_mps": u,
                "flight": k,
                "start_north_m": north,
                "start_east_m": east,
                "heading_deg": heading,
                "span_s": round(flight["span_s"], 2),
                "climb_mps": round(climb, 4),
                "decisions": len(flight["decisions"]["latency_ms"]),
                "decisions_clipped": flight["decisions_clipped"],
                "frames": flight["frames"],
                "frames_clipped": flight["frames_clipped"],
                "ended_early": int(early),
                "wall_s": round(time.monotonic() - t0, 1),
            }
            writer.writerow(row)
            f.flush()
            rows.append({k2: str(v) for k2, v in row.items()})
            print(
                f"[{i + 1}/{len(todo)}] {row['agent']} {name} u={u:g} flight {k}: climb {climb:+.3f} m/s, "
                f"{row['decisions_clipped']}/{row['decisions']} decisions clipped"
                f"{', ended early' if early else ''} ({row['wall_s']} s)",
                flush=True,
            )
    (a.out / "table.md").write_text(summary(rows))
    print(summary(rows))
    return 0


if __name__ == "__main__":
    sys.exit(main())
