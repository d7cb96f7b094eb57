"""Benchmark the MAVLink loop: command rate, telemetry-to-command latency, climb vs the env.

Starts the project's SITL vehicle and the bridge (scripted circling controller unless
--agent is given) as two processes on loopback UDP, flies them for --duration-s of
simulated time at --speedup, then flies the same controller in the env and prints the
figures. Both sides fly the same flight (:mod:`thermalsoar.hil.env_match`): the SITL gets
the agent's env (glider, formulation, thermal, wind profile, start attitude), the bridge
the same env options (also on another plant than the agent's), and the env starts from
the vehicle's state at the bridge's first decision, for as long as the bridge commanded. The
vehicle's attitude limits are out of the way by default (the env has none);
``--vehicle-limits 45,20,-25`` flies a stock ArduPlane. Usage::

    python scripts/bench_mavlink.py [--duration-s 120] [--speedup 10] [--plant pointmass]

With ``--policy-cost`` it measures instead what one decision of the bridge costs the
companion computer, for an SB3 zip run by torch and the same agent exported to ONNX and
run by onnxruntime: the time to build the observation and run the policy (median and
p99 over ``--decisions`` decisions, ``--gap-ms`` apart as the bridge's idle polling
leaves them), and the resident memory of a fresh process that has imported the bridge
and loaded the policy (VmRSS from /proc/self/status)::

    python scripts/bench_mavlink.py --policy-cost --agent training/agents/pointmass_air/model.zip
"""

from __future__ import annotations

import argparse
import csv
import json
import socket
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

from thermalsoar.envs.config import PLANTS

#: run in a fresh interpreter per runtime: load the policy as the bridge does, then time
#: observation build + policy call per decision on a circling-like sensor sequence
POLICY_COST = r"""
import json, math, sys, time
import numpy as np

def status_kb(key):
    with open("/proc/self/status") as f:
        return next(int(line.split()[1]) for line in f if line.startswith(key + ":"))

agent, decisions, gap_s = sys.argv[1], int(sys.argv[2]), float(sys.argv[3]) / 1000.0
from thermalsoar.envs.observation import ObservationBuilder, SensorSample
from thermalsoar.hil.bridge import Bridge  # what the bridge process imports before its policy
from thermalsoar.hil.policy import load_agent
before_kb = status_kb("VmRSS")
t0 = time.perf_counter()
policy, config, description = load_agent(agent)
load_s = time.perf_counter() - t0
loaded_kb = status_kb("VmRSS")
builder = ObservationBuilder(config.observation, config.memory)
rng = np.random.default_rng(0)
def sample(i):
    return SensorSample(airspeed_mps=15.0 + rng.normal(0.0, 0.5), climb_mps=1.0 + rng.normal(0.0, 1.0),
                        bank_rad=0.6 + rng.normal(0.0, 0.1), alpha_rad=0.1 + rng.normal(0.0, 0.02),
                        heading_rad=(0.4 * i) % (2 * math.pi), wind_north_mps=2.0, wind_east_mps=0.0)
samples = [sample(i) for i in range(decisions + 50)]
builder.reset(samples[0])
info = {"commands_rad": (0.6, 0.1, 0.0)}
times_ms, policy_ms = [], []
for i, s in enumerate(samples[1:]):
    t = time.perf_counter()
    obs = builder.push(s)
    t_obs = time.perf_counter()
    action = policy(obs, info)
    t_end = time.perf_counter()
    if i >= 50:  # the first calls warm caches and lazy initialisation up
        times_ms.append((t_end - t) * 1000.0)
        policy_ms.append((t_end - t_obs) * 1000.0)
    time.sleep(gap_s)
print(json.dumps({"description": description, "load_s": load_s, "rss_before_mb": before_kb / 1024,
                  "rss_mb": loaded_kb / 1024, "peak_rss_mb": status_kb("VmHWM") / 1024,
                  "median_ms": float(np.median(times_ms)), "p99_ms": float(np.percentile(times_ms, 99)),
                  "max_ms": float(np.max(times_ms)), "policy_median_ms": float(np.median(policy_ms)),
                  "policy_p99_ms": float(np.percentile(policy_ms, 99)), "torch": "torch" in sys.modules,
                  "action": np.asarray(action, dtype=float).tolist()}))
"""


def policy_cost(agent: str, decisions: int, gap_ms: float) -> dict:
    """Decision latency and memory of ``agent`` as loaded by the bridge, in a fresh process."""
    run = subprocess.run(
        [sys.executable, "-c", POLICY_COST, agent, str(decisions), str(gap_ms)],
        capture_output=True,
        text=True,
        timeout=120 + decisions * (gap_ms / 1000.0 + 0.05),
    )
    if run.returncode != 0:
        raise RuntimeError(f"measuring {agent} failed:\n{run.stderr}")
    return json.loads(run.stdout.strip().splitlines()[-1])


def report_policy_cost(agent: str, decisions: int, gap_ms: float) -> int:
    """Torch (the zip) against onnxruntime (the same agent exported): latency and memory."""
    agents = [agent]
    with tempfile.TemporaryDirectory() as tmp:
        if not agent.lower().endswith(".onnx"):
            from thermalsoar.training.policies.export import export_onnx

            exported = Path(tmp) / (Path(agent).parent.name + ".onnx")
            info = export_onnx(agent, exported)
            print(
                f"exported {agent} -> ONNX; max |onnx - torch| action difference {info['max_action_difference']:.2e}"
                f" over {info['check_samples']} random observations"
            )
            agents.append(str(exported))
        results = [policy_cost(a, decisions, gap_ms) for a in agents]
    print(
        f"per decision (observation build + policy), {decisions} decisions {gap_ms:g} ms apart, one thread; "
        f"memory of a fresh process that imported the bridge and loaded the policy"
    )
    print(
        f"{'runtime':12s} {'median ms':>9s} {'p99 ms':>7s} {'max ms':>7s} {'(policy alone: median':>22s} "
        f"{'p99)':>5s} {'load s':>6s} {'RSS MB':>7s} {'(before load)':>13s} {'peak MB':>7s}  torch imported"
    )
    for a, r in zip(agents, results):
        runtime = "onnxruntime" if a.lower().endswith(".onnx") else "torch"
        print(
            f"{runtime:12s} {r['median_ms']:9.3f} {r['p99_ms']:7.3f} {r['max_ms']:7.3f} "
            f"{r['policy_median_ms']:22.3f} {r['policy_p99_ms']:5.3f} {r['load_s']:6.2f} "
            f"{r['rss_mb']:7.1f} {r['rss_before_mb']:13.1f} {r['peak_rss_mb']:7.1f}  {r['torch']}"
        )
    if len(results) == 2:
        diff = np.abs(np.subtract(results[0]["action"], results[1]["action"])).max()
        print(f"last action, torch vs onnxruntime: max difference {diff:.2e}")
    return 0


def free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--duration-s", type=float, default=120.0)
    p.add_argument("--speedup", type=float, default=10.0)
    p.add_argument("--plant", choices=PLANTS, default=None, help="default: the agent's own plant")
    p.add_argument("--agent", default="circling")
    p.add_argument("--wind-mps", type=float, default=2.0)
    p.add_argument(
        "--start-north-m",
        "--start-north",
        dest="start_north",
        type=float,
        default=-30.0,
        help="the SITL's start, m from the thermal's base",
    )
    p.add_argument("--start-east-m", "--start-east", dest="start_east", type=float, default=-25.0)
    p.add_argument("--heading-deg", type=float, default=0.0)
    p.add_argument("--command-rate-hz", type=float, default=10.0)
    p.add_argument(
        "--vehicle-dynamics",
        choices=("air", "paper"),
        default=None,
        help="the point-mass SITL's formulation, if not the env's (air: what a real aircraft is, "
        "to measure what a paper policy's ground-relative bank and AoA cost there)",
    )
    p.add_argument(
        "--keep-logs",
        default=None,
        metavar="DIR",
        help="keep the SITL's state log and the bridge's logs there (default: a temporary folder)",
    )
    p.add_argument(
        "--vehicle-limits",
        default="90,90,-90",
        metavar="ROLL,PITCH_MAX,PITCH_MIN",
        help="the SITL's ROLL_LIMIT_DEG, PTCH_LIM_MAX_DEG, PTCH_LIM_MIN_DEG (default: out of the way, "
        "as the env has no autopilot limits; 45,20,-25 is a stock ArduPlane)",
    )
    p.add_argument(
        "--policy-cost",
        action="store_true",
        help="measure decision latency and memory of --agent, torch vs onnxruntime (no flight)",
    )
    p.add_argument("--decisions", type=int, default=1000, help="decisions timed with --policy-cost")
    p.add_argument("--gap-ms", type=float, default=10.0, help="idle time between timed decisions")
    args = p.parse_args()
    if args.policy_cost:
        return report_policy_cost(args.agent, args.decisions, args.gap_ms)

    return compare_flight(args)


def fly_sitl(args: argparse.Namespace) -> dict:
    """One flight of ``args.agent`` on the project's SITL through the bridge, on loopback
    UDP: the vehicle's rows while the bridge commanded, the bridge's decisions, and the
    figures of the flight (climb, command rate, decisions planned within the vehicle's
    limits, frames the vehicle clipped). Raises RuntimeError when the bridge fails."""
    import yaml

    from thermalsoar.hil.env_match import sitl_arguments
    from thermalsoar.hil.flightlog import decision_arrays, read_log
    from thermalsoar.hil.policy import load_agent

    _, agent_config, _ = load_agent(args.agent)  # the agent's own env options
    plant = args.plant or agent_config.plant
    config = agent_config if plant == agent_config.plant else agent_config.replace(plant=plant)
    policy, config, _ = load_agent(args.agent, config)
    roll_lim, pitch_max, pitch_min = (float(x) for x in args.vehicle_limits.split(","))
    vehicle = config if args.vehicle_dynamics is None else config.replace(dynamics=args.vehicle_dynamics)
    port = free_port()
    with tempfile.TemporaryDirectory() as tmp:
        tmp_path = Path(args.keep_logs) if args.keep_logs else Path(tmp)
        tmp_path.mkdir(parents=True, exist_ok=True)
        speed = str(args.speedup)
        env_file = tmp_path / "env_config.yaml"  # the bridge flies the env's options, whatever the plant
        env_file.write_text(yaml.safe_dump(config.to_dict()))  # YAML: JSON's 1e-05 reads back as text
        sitl = subprocess.Popen(
            [
                sys.executable,
                "-m",
                "thermalsoar.hil.sitl_cli",
                "--listen",
                f"udpin:127.0.0.1:{port}",
                *sitl_arguments(vehicle),
                "--speedup",
                speed,
                "--duration-s",
                str(args.duration_s + 10),
                "--wind-mps",
                str(args.wind_mps),
                "--start-north-m",
                str(args.start_north),
                "--start-east-m",
                str(args.start_east),
                "--heading-deg",
                str(args.heading_deg),
                "--wait-for-gcs",
                "--log",
                str(tmp_path / "sitl.csv"),
                "--log-hz",
                "20",
                "--roll-limit-deg",
                str(roll_lim),
                "--pitch-max-deg",
                str(pitch_max),
                "--pitch-min-deg",
                str(pitch_min),
            ],
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
        try:
            bridge = subprocess.run(
                [
                    sys.executable,
                    "-m",
                    "thermalsoar.hil.bridge_cli",
                    "--connect",
                    f"udpout:127.0.0.1:{port}",
                    "--agent",
                    args.agent,
                    "--env-config",
                    str(env_file),
                    "--allow-mode-switch",
                    "--time-scale",
                    speed,
                    "--duration-s",
                    str(args.duration_s),
                    "--log-dir",
                    str(tmp_path / "logs"),
                    "--command-rate-hz",
                    str(args.command_rate_hz),
                    "--status-interval-s",
                    "0",
                ],
                capture_output=True,
                text=True,
                timeout=60 + 10 * args.duration_s / args.speedup,
            )
        except subprocess.TimeoutExpired as exc:
            sitl.kill()
            raise RuntimeError(f"the bridge did not finish within {exc.timeout:g} s of wall clock") from None
        if bridge.returncode != 0:
            sitl.kill()  # it may still hold its clock for a bridge that never came
            raise RuntimeError(f"the bridge failed (exit {bridge.returncode}):\n{bridge.stderr}")
        sitl.wait(timeout=60)
        d = decision_arrays(read_log(sorted((tmp_path / "logs").glob("*.csv"))[-1]))
        with open(tmp_path / "sitl.csv", newline="") as f:
            every = list(csv.DictReader(f))
    # from the vehicle's state the bridge made its first decision on (its command acts a
    # frame later), while the bridge was commanding
    first = max(i for i, r in enumerate(every) if float(r["time_s"]) <= d["vehicle_time_s"][0] + 1e-6)
    rows = every[first:]
    t = np.array([float(r["time_s"]) for r in rows])
    h = np.array([float(r["height_m"]) for r in rows])
    rx = np.array([float(r["targets_rx"]) for r in rows])
    last_rx = np.array([float(r["last_target_rx_s"]) for r in rows])
    clipped = np.array([float(r["target_clipped"]) for r in rows])
    flown = t <= np.nanmax(last_rx) + 1e-6  # while the bridge was commanding
    t, h, rx, clipped = t[flown], h[flown], rx[flown], clipped[flown]
    span = t[-1] - t[0]
    mav_climb = (h[-1] - h[0]) / span
    rate = (rx[-1] - rx[0]) / span

    return {
        "plant": plant,
        "config": config,
        "policy": policy,
        "decisions": d,
        "rows": rows,
        "span_s": span,
        "climb_mps": mav_climb,
        "rate_hz": rate,
        "limits": (roll_lim, pitch_max, pitch_min),
        "decisions_clipped": int(d["clipped"].sum()),
        "frames_clipped": int(clipped.sum()),
        "frames": len(t),
    }


def compare_flight(args: argparse.Namespace) -> int:
    """SITL + bridge, then the env from the state the bridge took over in (see
    :mod:`thermalsoar.hil.env_match`); prints the link's figures and both climbs."""
    from thermalsoar.envs.soaring_env import ThermalSoaringEnv
    from thermalsoar.hil.env_match import describe_start, env_start
    from thermalsoar.hil.limits import AttitudeLimits

    try:
        flight = fly_sitl(args)
    except RuntimeError as exc:
        print(exc, file=sys.stderr)
        return 1
    plant, config, policy, d, rows = (flight[k] for k in ("plant", "config", "policy", "decisions", "rows"))
    span, mav_climb, rate = flight["span_s"], flight["climb_mps"], flight["rate_hz"]
    roll_lim, pitch_max, pitch_min = flight["limits"]

    # the env, from that state, for as long as the bridge flew
    start = env_start(config, args.wind_mps, rows[0])
    env = ThermalSoaringEnv(config=config.replace(episode_s=span))
    obs, info = env.reset(seed=0, options={"wind_mps": args.wind_mps, "start": start})
    h0, done = info["height_m"], False
    while not done:
        obs, _, term, trunc, info = env.step(policy(obs, info))
        done = term or trunc
    env_climb = (info["height_m"] - h0) / info["time_s"]
    lat = d["latency_ms"]
    print(
        f"plant {plant} ({config.glider} glider{', ' + config.dynamics if config.dynamics else ''}), agent "
        f"{args.agent}, wind {args.wind_mps:g} m/s, speed-up {args.speedup:g}, {span:.0f} s simulated in GUIDED, "
        f"{len(lat)} decisions"
    )
    print(f"command rate at the vehicle: {rate:.2f} Hz (simulated time; requested {args.command_rate_hz:g})")
    print(
        f"telemetry-to-command latency: median {np.median(lat):.3f} ms, p95 {np.percentile(lat, 95):.3f} ms, "
        f"max {lat.max():.3f} ms (wall clock)"
    )
    stock = AttitudeLimits()
    beyond = [
        stock.clip(r, p, rn, pn) != (r, p)
        for r, p, rn, pn in zip(d["wanted_roll_rad"], d["wanted_pitch_rad"], d["roll_now_rad"], d["pitch_now_rad"])
    ]
    roll_deg, pitch_deg = np.degrees(np.abs(d["wanted_roll_rad"])), np.degrees(d["wanted_pitch_rad"])
    print(
        f"targets asked for: |roll| p95 {np.percentile(roll_deg, 95):.1f}, max {roll_deg.max():.1f} deg; pitch p95 "
        f"{np.percentile(pitch_deg, 95):.1f}, max {pitch_deg.max():.1f} deg; {100 * np.mean(beyond):.0f} % of "
        f"decisions beyond a stock ArduPlane's limits ({stock.describe()}); "
        f"vehicle limits {roll_lim:g}, {pitch_max:g}, {pitch_min:g}: {flight['decisions_clipped']} decisions the "
        f"bridge planned within them, {flight['frames_clipped']} frames clipped at the vehicle"
    )
    print(
        f"env started at the vehicle's state at the bridge's first decision (t = {float(rows[0]['time_s']):.2f} s): "
        f"{describe_start(start)}"
    )
    print(f"climb over MAVLink: {mav_climb:+.3f} m/s; same controller in the env: {env_climb:+.3f} m/s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
