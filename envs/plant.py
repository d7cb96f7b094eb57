"""The plant interface: what the env needs from a flight model, and nothing more.

Two implementations exist: :class:`~thermalsoar.envs.pointmass.PointMassPlant` (the
paper's Eq. 2, fast) and :class:`~thermalsoar.envs.jsbsim_plant.JSBSimPlant` (a 6-DOF
JSBSim glider with an inner attitude loop). The env talks to either through this
interface only: reset to an initial condition in an atmosphere, set commanded bank /
angle of attack / sideslip, advance by some seconds, and read a :class:`PlantState`.

Frames: positions are local NED relative to the thermal's start (see
:mod:`thermalsoar.envs.atmosphere`) with ``height_m = -down``. Angles are radians;
``heading_rad`` is the course of the air-relative velocity, from north, clockwise, so a
positive bank (right wing down) makes it grow.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from dataclasses import dataclass

from thermalsoar.envs.atmosphere import Atmosphere
from thermalsoar.envs.validation import check_number


@dataclass(frozen=True)
class InitialCondition:
    """Where and how a flight starts.

    Attributes:
        north_m, east_m, height_m: position in the thermal frame.
        airspeed_mps: true airspeed (the ground speed for the point-mass "paper"
            formulation, whose state is ground-relative).
        flight_path_rad: air-relative flight-path (glide) angle gamma, negative down
            (ground-relative for "paper").
        heading_rad: course of the air-relative velocity from north, clockwise
            (ground course for "paper").
        bank_rad, alpha_rad: initial attitude commands (and attitude).
        time_s: simulation time at the start (the thermal has drifted u * time_s).
    """

    north_m: float = 0.0
    east_m: float = 0.0
    height_m: float = 500.0
    airspeed_mps: float = 15.0
    flight_path_rad: float = math.radians(-5.0)
    heading_rad: float = 0.0
    bank_rad: float = 0.0
    alpha_rad: float = math.radians(6.0)
    time_s: float = 0.0

    def __post_init__(self) -> None:
        for name in self.__dataclass_fields__:
            check_number(f"InitialCondition.{name}", getattr(self, name), -1e7, 1e7)
        check_number("InitialCondition.airspeed_mps", self.airspeed_mps, 1.0, 60.0)
        check_number("InitialCondition.height_m", self.height_m, 0.0, 1e5, low_open=True)


@dataclass(frozen=True, slots=True)
class PlantState:
    """Kinematic state and ground truth of the aircraft at one instant.

    The observation is built from the first group (what an aircraft's own sensors see);
    rewards and analysis also use the truth (position, wind).
    """

    time_s: float
    # sensed by the aircraft
    airspeed_mps: float
    climb_mps: float
    bank_rad: float
    alpha_rad: float
    beta_rad: float
    pitch_rad: float
    heading_rad: float
    flight_path_rad: float
    # truth
    north_m: float
    east_m: float
    height_m: float
    vel_north_mps: float
    vel_east_mps: float
    wind_north_mps: float
    wind_east_mps: float
    wind_down_mps: float
    # terminal events
    ground_contact: bool
    pitch_loop: bool
    #: the angle of attack the wing meets, where it differs from ``alpha_rad`` (the
    #: point-mass "paper" formulation sets alpha about the ground velocity); NaN where
    #: ``alpha_rad`` already is the aerodynamic one
    aero_alpha_rad: float = math.nan

    @property
    def ground_speed_mps(self) -> float:
        """Horizontal ground speed (what a GPS reports as speed over ground), m/s."""
        return math.hypot(self.vel_north_mps, self.vel_east_mps)

    @property
    def ground_course_rad(self) -> float:
        """Course over the ground from north, clockwise, in [0, 2 pi)."""
        return math.atan2(self.vel_east_mps, self.vel_north_mps) % (2.0 * math.pi)

    @property
    def updraft_mps(self) -> float:
        return -self.wind_down_mps


class Plant(ABC):
    """A flight model the soaring env can drive.

    Implementations raise :class:`~thermalsoar.envs.errors.PlantDivergedError` when the
    model leaves its valid domain (non-finite values, loss of airspeed); after that the
    plant must be reset before it is advanced again.
    """

    #: short name used in reports and by ``gymnasium.make(..., plant=NAME)``
    name: str = "plant"

    @abstractmethod
    def reset(self, initial: InitialCondition, atmosphere: Atmosphere) -> PlantState:
        """Start a new flight in the given atmosphere."""

    _state: PlantState | None = None

    @abstractmethod
    def set_commands(self, bank_rad: float, alpha_rad: float, sideslip_rad: float = 0.0) -> None:
        """Commanded bank, angle of attack and sideslip, held until the next call."""

    @staticmethod
    def finite_commands(bank_rad: float, alpha_rad: float, sideslip_rad: float) -> tuple[float, float, float]:
        """The commands as floats; ValueError if any is not finite (never fly NaN)."""
        cmd = (float(bank_rad), float(alpha_rad), float(sideslip_rad))
        if not all(math.isfinite(c) for c in cmd):
            raise ValueError(f"commands must be finite, got {cmd}")
        return cmd

    @abstractmethod
    def advance(self, duration_s: float) -> PlantState:
        """Fly for ``duration_s`` seconds and return the new state.

        Stops early (and returns) at ground contact or a completed pitch loop.
        """

    @property
    def state(self) -> PlantState:
        """The current state (after :meth:`reset`)."""
        if self._state is None:
            raise RuntimeError("reset() the plant before reading its state")
        return self._state

    def close(self) -> None:  # noqa: B027 - optional hook
        """Free resources (the JSBSim plant holds an FDM)."""
