"""Small-glider aerodynamics of Beeler, Moerder and Cox (NASA TM-2003-212665).

This is the model of the paper's Supplementary Note 1. Geometry follows from span b and
aspect ratio AR::

    S = b^2/AR,  c = 1.03 b/AR,  l_t = 0.28 b,  AR_v = AR/2,  V_H = 0.4,  V_V = 0.02
    S_T = V_H c S / l_t,  S_V = V_V b S / l_t
    S_F = 0.01553571429 b^2 + 0.01950357142 b - 0.01030412685

and the coefficients (a0 = 0.1 per degree = 5.73 per radian, alpha0 = -2.5 deg,
e = 0.95)::

    C_L = C_La (alpha - alpha0),  C_La = a0 / (1 + a0/(pi e AR))
    C_C = C_Cb beta,              C_Cb = a0 / (1 + a0/(pi e AR_v)) S_V/S
    C_D = C_D0 + 0.05 (C_L - 0.4)^2 + (C_L^2 + C_C^2 S/S_V) / (pi e AR)
    C_D0 = 0.008 S_F/S + 0.01 (S_T + S_V)/S + 0.002 + 0.01

The lift-curve slopes use a0 per radian inside the finite-wing correction; that reading
reproduces the paper's figures (straight glide at alpha = 6 deg: V = 16.4 m/s,
v_z = -0.755 m/s for the nominal glider), the per-degree reading does not.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from thermalsoar.envs.errors import ConfigError
from thermalsoar.envs.jit import jit
from thermalsoar.envs.validation import check_number

RHO_KGPM3 = 1.225
G_MPS2 = 9.81

_A0_PER_RAD = 0.1 * 180.0 / math.pi
_ALPHA0_RAD = math.radians(-2.5)
_OSWALD_E = 0.95


@dataclass(frozen=True)
class GliderParams:
    """Mass and geometry of a point-mass glider; derived areas and slopes are filled in.

    Attributes:
        name: preset name, used in reports.
        mass_kg: total mass.
        span_m: wing span b.
        aspect_ratio: AR = b^2 / S.
    """

    name: str
    mass_kg: float
    span_m: float
    aspect_ratio: float
    wing_area_m2: float = field(init=False)
    chord_m: float = field(init=False)
    tail_area_m2: float = field(init=False)
    fin_area_m2: float = field(init=False)
    fuselage_area_m2: float = field(init=False)
    cl_alpha_per_rad: float = field(init=False)
    cc_beta_per_rad: float = field(init=False)
    cd0: float = field(init=False)

    def __post_init__(self) -> None:
        for name, low, high in (
            ("mass_kg", 0.05, 1000.0),
            ("span_m", 0.1, 30.0),
            ("aspect_ratio", 2.0, 40.0),
        ):
            check_number(name, getattr(self, name), low, high)
        b, ar = float(self.span_m), float(self.aspect_ratio)
        s = b * b / ar
        c = 1.03 * b / ar
        l_t = 0.28 * b
        s_t = 0.4 * c * s / l_t
        s_v = 0.02 * b * s / l_t
        s_f = 0.01553571429 * b * b + 0.01950357142 * b - 0.01030412685
        pe = math.pi * _OSWALD_E
        values = {
            "wing_area_m2": s,
            "chord_m": c,
            "tail_area_m2": s_t,
            "fin_area_m2": s_v,
            "fuselage_area_m2": s_f,
            "cl_alpha_per_rad": _A0_PER_RAD / (1.0 + _A0_PER_RAD / (pe * ar)),
            "cc_beta_per_rad": _A0_PER_RAD / (1.0 + _A0_PER_RAD / (pe * ar / 2.0)) * s_v / s,
            "cd0": 0.008 * s_f / s + 0.01 * (s_t + s_v) / s + 0.002 + 0.01,
        }
        for key, value in values.items():
            object.__setattr__(self, key, value)

    def coefficients(self, alpha_rad: float, beta_rad: float = 0.0) -> tuple[float, float, float]:
        """(C_L, C_D, C_C) at an angle of attack and sideslip (floats or arrays)."""
        return coefficients_any(self.kernel_params(), alpha_rad, beta_rad)

    def kernel_params(self) -> tuple[float, float, float, float, float, float]:
        """The glider as the flat float tuple the compiled point-mass kernels take:
        (q S / m per unit q-coefficient and V^2, C_La, C_Cb, C_D0, pi e AR, S / S_V)."""
        return (
            0.5 * RHO_KGPM3 * self.wing_area_m2 / self.mass_kg,
            self.cl_alpha_per_rad,
            self.cc_beta_per_rad,
            self.cd0,
            math.pi * _OSWALD_E * self.aspect_ratio,
            self.wing_area_m2 / self.fin_area_m2,
        )


def coefficients_any(gp, alpha_rad, beta_rad):
    """(C_L, C_D, C_C) from :meth:`GliderParams.kernel_params`, written once for floats,
    arrays and compiled code."""
    cl = gp[1] * (alpha_rad - _ALPHA0_RAD)
    cc = gp[2] * beta_rad
    cd = gp[3] + 0.05 * (cl - 0.4) ** 2 + (cl * cl + cc * cc * gp[5]) / gp[4]
    return cl, cd, cc


coefficients = jit(coefficients_any)  # the compiled scalar form, for the point-mass kernels


def nominal_glider() -> GliderParams:
    """The paper's nominal glider: m = 5 kg, b = 2.5 m, AR = 16 (S = 0.39 m^2)."""
    return GliderParams(name="nominal", mass_kg=5.0, span_m=2.5, aspect_ratio=16.0)


def vulture_glider() -> GliderParams:
    """Vulture-like glider: m = 7.75 kg, S = 0.87 m^2 (paper), b = 2.6 m (griffon
    vultures span about 2.5-2.7 m), so AR = 7.77."""
    span = 2.6
    return GliderParams(name="vulture", mass_kg=7.75, span_m=span, aspect_ratio=span**2 / 0.87)


GLIDER_PRESETS = {"nominal": nominal_glider, "vulture": vulture_glider}


def glider_preset(name: str) -> GliderParams:
    """A preset by name ("nominal" or "vulture")."""
    try:
        return GLIDER_PRESETS[name]()
    except KeyError:
        raise ConfigError(f"glider must be one of {sorted(GLIDER_PRESETS)}, got {name!r}") from None
