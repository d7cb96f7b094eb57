"""Step responses of the JSBSim glider's inner attitude loop in still air.

Prints the figures the tests in tests/aircraft/test_attitude_hold.py check:
bank 0 -> 30 deg (overshoot, time to settle within 2 deg), angle-of-attack steps of
4 deg (time to settle within 1 deg) and the largest sideslip while rolling into and
holding a 40 deg turn.

    python scripts/step_responses.py
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from thermalsoar.envs.atmosphere import Atmosphere, ThermalConfig
from thermalsoar.envs.jsbsim_plant import JSBSimPlant
from thermalsoar.envs.plant import InitialCondition

#: a thermal far away: still air at the glider
STILL_AIR = ThermalConfig(centre_start_ne_m=(1e5, 1e5))


@dataclass(frozen=True)
class StepResponse:
    """One step: command, final value, overshoot (% of the step) and settling time."""

    name: str
    start: float
    target: float
    final: float
    overshoot_pct: float
    settling_s: float
    band: float


def record(plant: JSBSimPlant, duration_s: float, attr: str) -> list[tuple[float, float]]:
    """(time since the step, value in degrees) at every FDM step."""
    t0 = plant.state.time_s
    out = []
    for _ in range(round(duration_s * plant.fdm_rate_hz)):
        s = plant.advance(plant.dt_s)
        out.append((s.time_s - t0, math.degrees(getattr(s, attr))))
    return out


def analyse(name: str, trace: list[tuple[float, float]], start: float, target: float, band: float) -> StepResponse:
    step = target - start
    peak = max(v * math.copysign(1.0, step) for _, v in trace) * math.copysign(1.0, step)
    overshoot = max(0.0, (peak - target) / step * 100.0)
    settling = 0.0
    for t, v in trace:
        if abs(v - target) > band:
            settling = t
    return StepResponse(name, start, target, trace[-1][1], overshoot, settling, band)


def fresh_plant(alpha_deg: float = 8.0, bank_deg: float = 0.0) -> JSBSimPlant:
    plant = JSBSimPlant()
    ic = InitialCondition(
        height_m=800.0,
        airspeed_mps=13.5,
        flight_path_rad=math.radians(-3.5),
        alpha_rad=math.radians(alpha_deg),
        bank_rad=math.radians(bank_deg),
    )
    plant.reset(ic, Atmosphere(STILL_AIR))
    plant.advance(5.0)  # let the phugoid of the start settle a little
    return plant


def bank_step(duration_s: float = 6.0) -> StepResponse:
    plant = fresh_plant()
    plant.set_commands(math.radians(30.0), math.radians(8.0))
    return analyse("bank 0->30 deg", record(plant, duration_s, "bank_rad"), 0.0, 30.0, 2.0)


def alpha_steps(duration_s: float = 6.0) -> list[StepResponse]:
    out = []
    for a0, a1 in ((6.0, 10.0), (10.0, 6.0), (8.0, 12.0)):
        plant = fresh_plant(alpha_deg=a0)
        plant.set_commands(0.0, math.radians(a1))
        trace = record(plant, duration_s, "alpha_rad")
        out.append(analyse(f"alpha {a0:g}->{a1:g} deg", trace, a0, a1, 1.0))
    return out


def turn_sideslip(bank_deg: float = 40.0, duration_s: float = 20.0) -> float:
    """Largest |sideslip| (deg) while rolling into and holding a turn."""
    plant = fresh_plant()
    plant.set_commands(math.radians(bank_deg), math.radians(8.0))
    return max(abs(v) for _, v in record(plant, duration_s, "beta_rad"))


def main() -> int:
    for r in [bank_step(), *alpha_steps()]:
        print(
            f"{r.name:18s} final {r.final:6.2f} deg  overshoot {r.overshoot_pct:5.1f} %  "
            f"settles within {r.band:g} deg after {r.settling_s:4.2f} s"
        )
    print(f"max |sideslip| rolling into and holding 40 deg of bank: {turn_sideslip():.2f} deg")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
