"""The JSBSim plant flies today's trajectories: a fixture recorded before the speed work.

``tests/envs/data/jsbsim_trajectories.npz`` holds, for a few seeded flights (constant and
stepped commands, gusts, the Python thermal path, a field of thermals, a descent into the
ground, and a whole env episode with the circling controller), the plant's state every
two simulated seconds. It was written by this file (``python
tests/envs/test_jsbsim_trajectories.py`` rewrites it) from the plant as it was before its
hot loop was reworked; the test flies the same flights and compares. Anything that
changes the aircraft's dynamics, the inner loop's or the thermal's rate, the FDM step, or
when an event stops a flight moves these states far more than the tolerance.

Tolerance (after 60 s of flight): 1 cm in position, 1 mm/s in speeds, 1e-4 rad in
angles, 1e-5 s in time; the fixture is stored in float32, whose rounding at a height of
1,500 m is 0.1 mm. A different JSBSim build may round differently; then re-record here.
"""

from __future__ import annotations

import math
import sys
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

from thermalsoar.envs.atmosphere import Atmosphere, ThermalConfig
from thermalsoar.envs.controllers import circling_controller
from thermalsoar.envs.jsbsim_plant import JSBSimPlant
from thermalsoar.envs.plant import InitialCondition, PlantState
from thermalsoar.envs.soaring_env import ThermalSoaringEnv
from thermalsoar.envs.thermal_field import FieldConfig

FIXTURE = Path(__file__).parent / "data" / "jsbsim_trajectories.npz"
#: recorded PlantState fields and their tolerance (absolute, SI units)
COLUMNS: dict[str, float] = {
    "time_s": 1e-5,
    "north_m": 1e-2,
    "east_m": 1e-2,
    "height_m": 1e-2,
    "airspeed_mps": 1e-3,
    "climb_mps": 1e-3,
    "vel_north_mps": 1e-3,
    "vel_east_mps": 1e-3,
    "wind_north_mps": 1e-3,
    "wind_down_mps": 1e-3,
    "bank_rad": 1e-4,
    "alpha_rad": 1e-4,
    "beta_rad": 1e-4,
    "pitch_rad": 1e-4,
    "heading_rad": 1e-4,
}
EVERY_S = 2
FLIGHT_S = 60


def _row(s: PlantState) -> list[float]:
    return [float(getattr(s, c)) for c in COLUMNS]


def _start(height_m: float = 1500.0, radius_m: float = 25.0) -> InitialCondition:
    return InitialCondition(
        north_m=0.0,
        east_m=-radius_m,
        height_m=height_m,
        airspeed_mps=12.0,
        heading_rad=0.0,
        bank_rad=math.radians(30.0),
        alpha_rad=math.radians(11.0),
    )


def _fly(
    source: str,
    atm: Atmosphere,
    ic: InitialCondition,
    commands: Callable[[int], tuple[float, float]],
    seconds: int = FLIGHT_S,
) -> np.ndarray:
    """Fly one plant flight in 1-s decisions, recording every EVERY_S s (and the last state)."""
    plant = JSBSimPlant(thermal_source=source)
    rows = [_row(plant.reset(ic, atm))]
    for k in range(seconds):
        bank, alpha = commands(k)
        plant.set_commands(math.radians(bank), math.radians(alpha))
        s = plant.advance(1.0)
        if (k + 1) % EVERY_S == 0 or s.ground_contact or s.pitch_loop:
            rows.append(_row(s))
        if s.ground_contact or s.pitch_loop:
            break
    return np.array(rows)


def _stepped(k: int) -> tuple[float, float]:
    """Bank and AoA steps every 10 s, both ways: the inner loop's transients."""
    return ((30.0, -20.0, 45.0, 10.0, -35.0, 25.0)[k // 10 % 6], (11.0, 8.0, 14.0, 6.0, 12.0, 9.0)[k // 10 % 6])


def _env_episode() -> np.ndarray:
    """A seeded env episode flown by the circling controller (observation and reset included)."""
    env = ThermalSoaringEnv(plant="jsbsim", episode_s=float(FLIGHT_S))
    controller = circling_controller()
    obs, info = env.reset(seed=3, options={"wind_mps": 2.5})
    rows = [_row(env._state)]
    for k in range(FLIGHT_S):
        obs, _, terminated, truncated, info = env.step(controller(obs, info))
        if (k + 1) % EVERY_S == 0 or terminated or truncated:
            rows.append(_row(env._state))
        if terminated or truncated:
            break
    return np.array(rows)


FAST_FIELD = FieldConfig(
    density_per_km2=9.0, size_m=1000.0, min_spacing_m=120.0, growth_s=20.0, mature_s=(10.0, 30.0), decay_s=15.0
)

FLIGHTS: dict[str, Callable[[], np.ndarray]] = {
    "circle_xml": lambda: _fly("xml", Atmosphere(ThermalConfig(), wind_mps=3.0), _start(), lambda k: (30.0, 11.0)),
    "stepped_gusty_xml": lambda: _fly(
        "xml",
        Atmosphere(ThermalConfig(gust_std_mps=1.0), wind_mps=2.0, rng=np.random.default_rng(7)),
        _start(),
        _stepped,
    ),
    "stepped_python": lambda: _fly(
        "python", Atmosphere(ThermalConfig(drift="anchored"), wind_mps=2.0), _start(), _stepped, seconds=30
    ),
    "field_xml": lambda: _fly(
        "xml",
        Atmosphere(ThermalConfig(field=FAST_FIELD), 3.0, rng=np.random.default_rng(5)),
        _start(),
        lambda k: (25.0, 10.0),
    ),
    "into_ground": lambda: _fly(
        "xml", Atmosphere(ThermalConfig(centre_start_ne_m=(1e5, 1e5))), _start(height_m=40.0), lambda k: (0.0, 3.0)
    ),
    "env_circling": _env_episode,
}


def record() -> dict[str, np.ndarray]:
    return {name: fly() for name, fly in FLIGHTS.items()}


@pytest.fixture(scope="module")
def recorded() -> dict[str, np.ndarray]:
    with np.load(FIXTURE) as data:
        return {name: data[name].astype(np.float64) for name in data.files}


def test_fixture_covers_every_flight_and_the_ground_flight_ends_early(recorded: dict[str, np.ndarray]) -> None:
    assert set(recorded) == set(FLIGHTS)
    assert all(r.shape[1] == len(COLUMNS) for r in recorded.values())
    ground = recorded["into_ground"]
    assert ground[-1, 0] < FLIGHT_S and ground[-1, 3] < 1.0  # it stopped at the ground, not at 60 s


@pytest.mark.parametrize("name", list(FLIGHTS))
def test_plant_reproduces_todays_trajectory(name: str, recorded: dict[str, np.ndarray]) -> None:
    new, old = FLIGHTS[name](), recorded[name]
    assert new.shape == old.shape
    angles = [c.endswith("_rad") for c in COLUMNS]
    diff = new - old
    # heading wraps at 2 pi
    diff[:, angles] = (diff[:, angles] + math.pi) % (2.0 * math.pi) - math.pi
    tol = np.array(list(COLUMNS.values()))
    worst = np.abs(diff) / tol
    row, col = np.unravel_index(np.argmax(worst), worst.shape)
    assert worst.max() <= 1.0, (
        f"{name}: {list(COLUMNS)[col]} differs by {diff[row, col]:.3g} at "
        f"t = {old[row, 0]:.1f} s (tolerance {tol[col]:g})"
    )


if __name__ == "__main__":
    flights = record()
    FIXTURE.parent.mkdir(parents=True, exist_ok=True)
    np.savez_compressed(FIXTURE, **{k: v.astype(np.float32) for k, v in flights.items()})
    print(
        f"wrote {FIXTURE} ({FIXTURE.stat().st_size} bytes):", {k: v.shape for k, v in flights.items()}, file=sys.stderr
    )
