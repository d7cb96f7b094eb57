"""Benchmark the MAVLink loop: command rate, telemetry-to-command latency, climb vs the env.

Starts the project's SITL vehicle and the bridge (scripted circling controller unless
--agent is given) as two processes on loopback UDP, flies them for --duration-s of
simulated time at --speedup, then flies the same controller in the env from the same
start and prints the figures. Usage::

    python scripts/bench_mavlink.py [--duration-s 120] [--speedup 10] [--plant pointmass]
"""

from __future__ import annotations

import argparse
import csv
import socket
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np


def free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--duration-s", type=float, default=120.0)
    p.add_argument("--speedup", type=float, default=10.0)
    p.add_argument("--plant", choices=("pointmass", "jsbsim"), default="pointmass")
    p.add_argument("--agent", default="circling")
    p.add_argument("--wind-mps", type=float, default=2.0)
    p.add_argument("--command-rate-hz", type=float, default=10.0)
    args = p.parse_args()

    from thermalsoar.envs.soaring_env import ThermalSoaringEnv
    from thermalsoar.hil.flightlog import decision_arrays, read_log
    from thermalsoar.hil.policy import load_policy

    start = {"north_m": -30.0, "east_m": -25.0, "heading_rad": 0.0}
    port = free_port()
    with tempfile.TemporaryDirectory() as tmp:
        tmp_path = Path(tmp)
        speed = str(args.speedup)
        sitl = subprocess.Popen([
            sys.executable, "-m", "thermalsoar.hil.sitl_cli", "--listen", f"udpin:127.0.0.1:{port}",
            "--plant", args.plant, "--speedup", speed, "--duration-s", str(args.duration_s + 10),
            "--wind-mps", str(args.wind_mps), "--start-north", str(start["north_m"]),
            "--start-east", str(start["east_m"]), "--heading-deg", "0", "--wait-for-gcs",
            "--log", str(tmp_path / "sitl.csv"), "--log-hz", "20",
        ], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        bridge = subprocess.run([
            sys.executable, "-m", "thermalsoar.hil.bridge_cli", "--connect", f"udpout:127.0.0.1:{port}",
            "--agent", args.agent, "--allow-mode-switch", "--time-scale", speed,
            "--duration-s", str(args.duration_s), "--log-dir", str(tmp_path / "logs"),
            "--command-rate-hz", str(args.command_rate_hz),
        ], capture_output=True, text=True, timeout=60 + 3 * args.duration_s / args.speedup)
        sitl.wait(timeout=60)
        if bridge.returncode != 0:
            print(bridge.stderr, file=sys.stderr)
            return 1
        d = decision_arrays(read_log(sorted((tmp_path / "logs").glob("*.csv"))[-1]))
        with open(tmp_path / "sitl.csv", newline="") as f:
            rows = [r for r in csv.DictReader(f) if r["mode"] == "GUIDED"]
    t = np.array([float(r["time_s"]) for r in rows])
    h = np.array([float(r["height_m"]) for r in rows])
    rx = np.array([float(r["targets_rx"]) for r in rows])
    last_rx = np.array([float(r["last_target_rx_s"]) for r in rows])
    flown = t <= np.nanmax(last_rx) + 1e-6  # while the bridge was commanding
    t, h, rx = t[flown], h[flown], rx[flown]
    span = t[-1] - t[0]
    mav_climb = (h[-1] - h[0]) / span
    rate = (rx[-1] - rx[0]) / span

    policy, config, _ = load_policy(args.agent)  # the agent's own env options
    glider = config.glider if config.plant == args.plant else None
    env = ThermalSoaringEnv(config=config.replace(plant=args.plant, glider=glider, episode_s=round(span)))
    obs, info = env.reset(seed=0, options={"wind_mps": args.wind_mps, "start": start})
    h0, done = info["height_m"], False
    while not done:
        obs, _, term, trunc, info = env.step(policy(obs, info))
        done = term or trunc
    env_climb = (info["height_m"] - h0) / info["time_s"]
    lat = d["latency_ms"]
    print(f"plant {args.plant}, agent {args.agent}, wind {args.wind_mps:g} m/s, speed-up {args.speedup:g}, "
          f"{span:.0f} s simulated in GUIDED, {len(lat)} decisions")
    print(f"command rate at the vehicle: {rate:.2f} Hz (simulated time; requested {args.command_rate_hz:g})")
    print(f"telemetry-to-command latency: median {np.median(lat):.3f} ms, p95 {np.percentile(lat, 95):.3f} ms, "
          f"max {lat.max():.3f} ms (wall clock)")
    print(f"climb over MAVLink: {mav_climb:+.3f} m/s; same controller in the env: {env_climb:+.3f} m/s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
