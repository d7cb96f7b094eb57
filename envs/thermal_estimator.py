"""An extended Kalman filter that locates a thermal from the climb along the track.

The estimator of the rule-based soaring controller (:mod:`thermalsoar.envs.ardusoar`),
after the design of ArduPilot's soaring controller (Tabor, Guilliard and Kolobov,
"ArduSoar", 2018): the thermal is modelled as a Gaussian bump of rising air,

    netto(r) = W exp(-r^2 / R^2),

with strength W (m/s), radius R (m) and centre (x, y), north and east *of the centre
relative to the aircraft* (m). Only the netto climb rate (the air's vertical motion, see
:func:`thermalsoar.envs.ardusoar.netto_mps`) is measured, at the aircraft, so a single
sample says nothing about direction: the centre becomes observable as the aircraft
circles and samples the bump from different sides.

Frame: the air mass. The aircraft's own motion through the air moves the centre
relative to it (:meth:`ThermalEKF.predict` takes the aircraft's displacement relative to
the air, ground displacement minus wind estimate times time), so a thermal that drifts
with the wind stays put in the filter and the drift needs no state of its own. The
state's random walk (``q_*``) lets the estimate follow a thermal that does not quite
drift with the wind, grows or decays.

The model's R is not the paper's R (where the updraft changes sign): the paper's
profile exp(-q)(1 - q) is close to exp(-r^2 / R_g^2) with R_g about 0.6 R inside the
updraft, which is what the estimate of R settles to.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from thermalsoar.envs.errors import ConfigError
from thermalsoar.envs.validation import check_number, check_pair

W, RADIUS, X, Y = range(4)


@dataclass(frozen=True)
class EKFParams:
    """Noise and bounds of the thermal filter (all validated, ConfigError naming the field).

    Attributes:
        initial_radius_m: R at the start (a small thermal's updraft radius).
        initial_std: standard deviations of (W m/s, R m, x m, y m) at the start.
        process_std: random walk per second of (W, R, x, y): how fast the filter lets the
            thermal change or move against the air.
        measurement_std_mps: noise of one netto sample (vario noise, gusts, the
            model's misfit to the real profile).
        radius_bounds_m: R is kept within these.
        strength_bounds_mps: W is kept within these.
    """

    initial_radius_m: float = 50.0
    initial_std: tuple[float, float, float, float] = (1.0, 20.0, 30.0, 30.0)
    process_std: tuple[float, float, float, float] = (0.02, 0.3, 0.5, 0.5)
    measurement_std_mps: float = 0.3
    radius_bounds_m: tuple[float, float] = (15.0, 250.0)
    strength_bounds_mps: tuple[float, float] = (-2.0, 15.0)

    def __post_init__(self) -> None:
        check_number("initial_radius_m", self.initial_radius_m, 1.0, 1000.0)
        for name in ("initial_std", "process_std"):
            values = tuple(getattr(self, name))
            if len(values) != 4:
                raise ConfigError(f"{name} must be four numbers (W, R, x, y), got {values!r}")
            for i, v in enumerate(values):
                check_number(f"{name}[{i}]", v, 0.0, 1e4)
            object.__setattr__(self, name, tuple(float(v) for v in values))
        check_number("measurement_std_mps", self.measurement_std_mps, 1e-3, 10.0)
        object.__setattr__(self, "radius_bounds_m", check_pair("radius_bounds_m", self.radius_bounds_m, 1.0, 5000.0))
        object.__setattr__(
            self, "strength_bounds_mps", check_pair("strength_bounds_mps", self.strength_bounds_mps, -20.0, 50.0)
        )


class ThermalEKF:
    """State (W, R, x, y) with covariance; :meth:`reset`, then :meth:`predict` /
    :meth:`update` as the aircraft flies."""

    def __init__(self, params: EKFParams | None = None) -> None:
        self.params = params if params is not None else EKFParams()
        self.x = np.zeros(4)
        self.P = np.eye(4)
        self._q = np.array(self.params.process_std) ** 2

    def reset(self, strength_mps: float, centre_ne_m: tuple[float, float]) -> None:
        """Start on a new thermal: strength and the centre relative to the aircraft."""
        p = self.params
        self.x = np.array([float(strength_mps), p.initial_radius_m, float(centre_ne_m[0]), float(centre_ne_m[1])])
        self.P = np.diag(np.array(p.initial_std) ** 2)
        self._clamp()

    # -- the filter ------------------------------------------------------------------------------
    def predict(self, moved_ne_m: tuple[float, float], dt_s: float) -> None:
        """The aircraft moved by ``moved_ne_m`` relative to the air in ``dt_s`` seconds."""
        self.x[X] -= moved_ne_m[0]
        self.x[Y] -= moved_ne_m[1]
        self.P += np.diag(self._q * max(dt_s, 0.0))

    def expected(self, x: np.ndarray | None = None) -> tuple[float, np.ndarray]:
        """The model's netto at the aircraft and its gradient with respect to the state."""
        w, radius, cx, cy = self.x if x is None else x
        r2 = cx * cx + cy * cy
        inv = 1.0 / (radius * radius)
        e = math.exp(-r2 * inv)
        z = w * e
        h = np.array([e, 2.0 * z * r2 * inv / radius, -2.0 * z * cx * inv, -2.0 * z * cy * inv])
        return z, h

    def update(self, netto_mps: float) -> float:
        """One measurement of netto at the aircraft; returns the innovation."""
        z, h = self.expected()
        s = float(h @ self.P @ h) + self.params.measurement_std_mps**2
        k = self.P @ h / s
        innovation = float(netto_mps) - z
        self.x = self.x + k * innovation
        ikh = np.eye(4) - np.outer(k, h)  # Joseph form: stays symmetric and positive
        self.P = ikh @ self.P @ ikh.T + np.outer(k, k) * self.params.measurement_std_mps**2
        self._clamp()
        return innovation

    def _clamp(self) -> None:
        p = self.params
        self.x[W] = min(max(self.x[W], p.strength_bounds_mps[0]), p.strength_bounds_mps[1])
        self.x[RADIUS] = min(max(self.x[RADIUS], p.radius_bounds_m[0]), p.radius_bounds_m[1])

    # -- the estimate ----------------------------------------------------------------------------
    @property
    def strength_mps(self) -> float:
        return float(self.x[W])

    @property
    def radius_m(self) -> float:
        return float(self.x[RADIUS])

    @property
    def centre_ne_m(self) -> tuple[float, float]:
        """The centre's offset from the aircraft, north and east, m."""
        return float(self.x[X]), float(self.x[Y])

    def netto_at_mps(self, distance_m: float) -> float:
        """The model's netto at a distance from the estimated centre."""
        return self.strength_mps * math.exp(-((distance_m / self.radius_m) ** 2))
