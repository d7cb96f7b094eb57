"""Throughput of the JSBSim plant: simulated seconds per wall-clock second on one core.

Flies the vulture glider circling at 30 deg of bank through the drifting thermal
(u = 3 m/s), with the inner attitude loop running at the default 120 Hz, in
``advance(1.0)`` calls as the env makes them, for each thermal path. It also times bare
``FGFDMExec.run()`` calls on the same model as the reference, and whole env steps
(``ThermalSoaringEnv(plant="jsbsim")`` with the circling controller, observation, reward
and episode resets included). Pinned to one core; prints the best and the median of a
few repeats (the machine may be shared).

    python scripts/bench_jsbsim.py [--seconds 200] [--repeats 3]
"""

from __future__ import annotations

import argparse
import math
import os
import statistics
import time

from thermalsoar.envs.atmosphere import Atmosphere, ThermalConfig
from thermalsoar.envs.controllers import circling_controller
from thermalsoar.envs.jsbsim_plant import JSBSimPlant
from thermalsoar.envs.plant import InitialCondition
from thermalsoar.envs.soaring_env import ThermalSoaringEnv


def bench_plant(source: str, seconds: int) -> float:
    plant = JSBSimPlant(thermal_source=source)
    ic = InitialCondition(north_m=-40.0, height_m=1500.0, airspeed_mps=13.0,
                          bank_rad=math.radians(30.0), alpha_rad=math.radians(10.0))
    plant.reset(ic, Atmosphere(ThermalConfig(), wind_mps=3.0))
    plant.set_commands(math.radians(30.0), math.radians(10.0))
    start = time.perf_counter()
    for _ in range(seconds):
        plant.advance(1.0)
    return seconds / (time.perf_counter() - start)


def bench_bare(seconds: int) -> float:
    plant = JSBSimPlant(thermal_source="xml")
    plant.reset(InitialCondition(height_m=1500.0), Atmosphere(ThermalConfig()))
    run = plant.fdm.run
    steps = round(seconds * plant.fdm_rate_hz)
    start = time.perf_counter()
    for _ in range(steps):
        run()
    return seconds / (time.perf_counter() - start)


def bench_env(seconds: int) -> float:
    env = ThermalSoaringEnv(plant="jsbsim")
    controller = circling_controller()
    start_options = {"wind_mps": 3.0, "start": {"north_m": 25.0, "east_m": 0.0, "heading_rad": math.pi / 2}}
    obs, info = env.reset(seed=0, options=start_options)
    start = time.perf_counter()
    for _ in range(seconds):
        obs, _, terminated, truncated, info = env.step(controller(obs, info))
        if terminated or truncated:
            obs, info = env.reset(options=start_options)
    return seconds / (time.perf_counter() - start)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=int, default=200, help="simulated seconds per run")
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {sorted(os.sched_getaffinity(0))[0]})
    cases = {
        "bare FDM run() loop (xml thermal + inner loop)": lambda: bench_bare(args.seconds),
        "plant, thermal_source='xml'": lambda: bench_plant("xml", args.seconds),
        "plant, thermal_source='python'": lambda: bench_plant("python", args.seconds),
        "env steps (plant='jsbsim', 1 step = 1 s)": lambda: bench_env(args.seconds),
    }
    for name, fn in cases.items():
        rates = [fn() for _ in range(args.repeats)]
        print(f"{name:48s} best {max(rates):7.0f}  median {statistics.median(rates):7.0f}"
              " simulated s per s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
