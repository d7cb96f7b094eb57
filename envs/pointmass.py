"""The paper's point-mass glider (Eq. 2) as a plant, in either formulation.

The equations, "paper" (ground-relative state and attitude, the paper's published
simulator) and "air" (air-relative), are in :mod:`thermalsoar.envs.pointmass_dynamics`
with the reasons each behaves as it does in wind; this module flies one glider with
them, RK4 at a fixed step (``step_s``), as a batch of one
(:class:`~thermalsoar.envs.pointmass_batch.PointMassBatch`), so a single glider and
glider i of a batch fly the same flight. In the "air" formulation the horizontal wind is
piecewise constant in time (gusts jump every 20 s): at a jump the ground velocity is
continuous and the air-relative one is re-expressed. gamma is not wrapped, so a loop in
pitch shows up as |gamma - gamma_0| reaching 2 pi (in "air" the flight stops there; in
"paper" it flies on, as the published simulator does, and the env ends the episode).

The commanded bank, AoA and sideslip act at once (the paper's model has no attitude
dynamics); the JSBSim plant is the one with an inner loop.
"""

from __future__ import annotations

from thermalsoar.envs.aero import GliderParams, vulture_glider
from thermalsoar.envs.atmosphere import Atmosphere
from thermalsoar.envs.errors import ConfigError, PlantDivergedError
from thermalsoar.envs.plant import InitialCondition, Plant, PlantState
from thermalsoar.envs.pointmass_batch import PointMassBatch
from thermalsoar.envs.pointmass_dynamics import DYNAMICS


class PointMassPlant(Plant):
    """Point-mass glider of paper Eq. 2 in a drifting thermal.

    Args:
        glider: mass and geometry (``nominal_glider()`` or ``vulture_glider()``).
        step_s: RK4 step, s. 0.1 s keeps the still-air steady states exact to 1e-6 and
            the turn dynamics (periods of several seconds) well resolved. With
            ``tolerance``: the first adaptive step.
        dynamics: "air" (air-relative state and attitude) or "paper" (ground-relative,
            the paper's published simulator); see :mod:`~thermalsoar.envs.pointmass_dynamics`.
            The plant's default is the physical "air"; the env's is "paper", its
            learning problem (``EnvConfig.dynamics``).
            In "paper" the initial condition's speed, flight path and heading are those
            of the ground velocity, as the paper's reset sets them.
        tolerance: None for fixed RK4 steps, or the error tolerance of adaptive
            Dormand-Prince steps (:class:`~thermalsoar.envs.pointmass_batch.PointMassBatch`).
    """

    name = "pointmass"

    def __init__(
        self,
        glider: GliderParams | None = None,
        step_s: float = 0.1,
        dynamics: str = "air",
        tolerance: float | None = None,
    ) -> None:
        if dynamics not in DYNAMICS:
            raise ConfigError(f"dynamics must be one of {list(DYNAMICS)}, got {dynamics!r}")
        self.glider = glider if glider is not None else vulture_glider()
        self.tolerance = tolerance
        self._batch = PointMassBatch(self.glider, 1, dynamics=dynamics, step_s=step_s, tolerance=tolerance)
        self.step_s = self._batch.step_s
        self.dynamics = dynamics
        self._state: PlantState | None = None
        self._ready = False

    @property
    def integrated_state(self) -> tuple[float, float, float, float, float, float]:
        """(north, east, height, V, gamma, chi) as integrated: chi and gamma unwrapped,
        and V, gamma, chi air-relative ("air") or ground-relative ("paper")."""
        return tuple(float(v) for v in self._batch._x[0])  # type: ignore[return-value]

    def reset(self, initial: InitialCondition, atmosphere: Atmosphere) -> PlantState:
        if self._batch.state is not None and atmosphere.config != self._batch._config:
            self._batch = PointMassBatch(
                self.glider, 1, dynamics=self.dynamics, step_s=self.step_s, tolerance=self.tolerance
            )
        self._batch.reset(0, initial, atmosphere)
        self._ready = True
        self._state = self._batch.state.row(0)
        return self._state

    def set_commands(self, bank_rad: float, alpha_rad: float, sideslip_rad: float = 0.0) -> None:
        bank, alpha, beta = self.finite_commands(bank_rad, alpha_rad, sideslip_rad)
        self._batch.set_commands([bank], [alpha], [beta])

    def advance(self, duration_s: float) -> PlantState:
        if not self._ready:
            raise RuntimeError("reset() the plant before advancing it")
        before = self._state
        if before is None:  # _ready is only set by reset(), which sets _state too
            raise RuntimeError("reset() the plant before advancing it")
        state = self._batch.advance(duration_s)
        if state.diverged[0]:
            self._ready = False
            raise PlantDivergedError(
                f"point-mass state left its domain (non-finite, or in 'air' slower than 0.5 m/s) within "
                f"{duration_s:g} s of t = {before.time_s:.2f} s (V = {before.airspeed_mps:.3g} m/s, "
                f"h = {before.height_m:.3g} m)"
            )
        self._state = state.row(0)
        return self._state
