"""Throughput of the JSBSim plant: decisions (simulated seconds) per CPU second, one core.

Flies the vulture glider circling at 30 deg of bank through the drifting thermal
(u = 3 m/s), with the inner attitude loop running at the default 120 Hz, in
``advance(1.0)`` calls as the env makes them, for each thermal path. It also times bare
``FGFDMExec.run()`` calls on the same model as the reference, and whole env steps
(``ThermalSoaringEnv(plant="jsbsim")`` with the circling controller, observation, reward
and episode resets included). Times are CPU time of this process (``time.process_time``):
on a shared machine wall-clock rates measure the neighbours. Pinned to one core; prints
the best and the median of a few repeats, then where one decision's CPU time goes.

    python scripts/bench_jsbsim.py [--seconds 200] [--repeats 3]
"""

from __future__ import annotations

import argparse
import math
import os
import statistics
import time
from collections.abc import Callable

from thermalsoar.envs.atmosphere import Atmosphere, ThermalConfig
from thermalsoar.envs.controllers import circling_controller
from thermalsoar.envs.jsbsim_plant import JSBSimPlant
from thermalsoar.envs.plant import InitialCondition
from thermalsoar.envs.soaring_env import ThermalSoaringEnv


def bench_plant(source: str, seconds: int) -> float:
    plant = JSBSimPlant(thermal_source=source)
    ic = InitialCondition(
        north_m=-40.0, height_m=1500.0, airspeed_mps=13.0, bank_rad=math.radians(30.0), alpha_rad=math.radians(10.0)
    )
    plant.reset(ic, Atmosphere(ThermalConfig(), wind_mps=3.0))
    plant.set_commands(math.radians(30.0), math.radians(10.0))
    start = time.process_time()
    for _ in range(seconds):
        plant.advance(1.0)
    return seconds / (time.process_time() - start)


def bench_bare(seconds: int) -> float:
    plant = JSBSimPlant(thermal_source="xml")
    plant.reset(InitialCondition(height_m=1500.0), Atmosphere(ThermalConfig()))
    run = plant.fdm.run
    steps = round(seconds * plant.fdm_rate_hz)
    start = time.process_time()
    for _ in range(steps):
        run()
    return seconds / (time.process_time() - start)


def bench_env(seconds: int) -> float:
    env = ThermalSoaringEnv(plant="jsbsim")
    controller = circling_controller()
    start_options = {"wind_mps": 3.0, "start": {"north_m": 25.0, "east_m": 0.0, "heading_rad": math.pi / 2}}
    obs, info = env.reset(seed=0, options=start_options)
    start = time.process_time()
    for _ in range(seconds):
        obs, _, terminated, truncated, info = env.step(controller(obs, info))
        if terminated or truncated:
            obs, info = env.reset(options=start_options)
    return seconds / (time.process_time() - start)


def per_call_us(fn: Callable[[], object], calls: int, repeats: int = 5) -> float:
    """Least CPU time of one call over ``repeats`` loops of ``calls`` calls, us."""
    best = math.inf
    for _ in range(repeats):
        start = time.process_time()
        for _ in range(calls):
            fn()
        best = min(best, (time.process_time() - start) / calls * 1e6)
    return best


def profile() -> dict[str, float]:
    """CPU us of a decision's parts: JSBSim's step (x 120), the plant's Python around it
    (chunks, clock, event checks, the state), and the env's own work (commands,
    observation, reward, bookkeeping) on top of ``advance``."""
    plant = JSBSimPlant()
    ic = InitialCondition(
        north_m=-40.0, height_m=1500.0, airspeed_mps=13.0, bank_rad=math.radians(30.0), alpha_rad=math.radians(10.0)
    )
    plant.reset(ic, Atmosphere(ThermalConfig(), wind_mps=3.0))
    steps = round(plant.fdm_rate_hz)
    out = {"JSBSim run() (one FDM step, incl. the Python call)": per_call_us(plant.fdm.run, 1200, 10)}
    out["advance(1.0): one decision"] = per_call_us(lambda: plant.advance(1.0), 10, 10)
    out["  of which outside run() (loop, clock, events, state)"] = (
        out["advance(1.0): one decision"] - steps * out["JSBSim run() (one FDM step, incl. the Python call)"]
    )
    out["  one event check (every 12 steps)"] = per_call_us(plant._check_events, 2000)
    out["  the state (once per decision)"] = per_call_us(plant._make_state, 2000)
    env = ThermalSoaringEnv(plant="jsbsim")
    controller = circling_controller()
    obs, info = env.reset(seed=0, options={"wind_mps": 3.0})

    def step() -> None:
        nonlocal obs, info
        obs, _, terminated, truncated, info = env.step(controller(obs, info))
        if terminated or truncated:
            obs, info = env.reset()

    out["env step (circling controller)"] = per_call_us(step, 10, 10)
    out["  of which the env's own work"] = out["env step (circling controller)"] - out["advance(1.0): one decision"]
    return out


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
        print(
            f"{name:48s} best {max(rates):7.0f}  median {statistics.median(rates):7.0f}"
            " decisions (simulated s) per CPU s"
        )
    print("where one decision's CPU time goes (least of repeats; differences of noisy figures):")
    for name, us in profile().items():
        print(f"  {name:58s} {us:8.1f} us")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
