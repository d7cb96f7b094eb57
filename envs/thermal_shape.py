"""The paper's thermal, written once: its core profile over height, its radial shape and
the drift of its base.

Bencatel's combination of Lenschow's core profile and Gedeon's radial shape, as the
paper uses it (Eq. 3-4), per unit of w*::

    w(r, z) / w* = core(z) shape(q),   q = (r / R(z))^2
    core(z)      = (z/z*)^(1/3) (1 - 1.1 z/z*)
    R(z)         = 0.08 (z/z*)^(1/3) (1 - 0.25 z/z*) z*
    shape(q)     = exp(-q) (1 - q)

The centre line's base moves by X(t) (:func:`base_drift_float`, by the drift mode's code
in ``atmosphere.DRIFT_CODES``): with the (gusty) wind, anchored, or at its own speed.

Every updraft of the project comes from these functions: the single thermal's NumPy
queries (:class:`thermalsoar.envs.atmosphere.Atmosphere`), its compiled kernel
(:func:`thermalsoar.envs.atmosphere_kernels.wind_at`) and the field's
(:func:`thermalsoar.envs.thermal_field.field_updraft`). Each is plain arithmetic on
floats or NumPy arrays (``*_any``) and compiled once for the kernels (envs/jit.py).
The JSBSim thermal (aircraft/systems/thermal.xml, thermal_field.xml) states the same
formulas in JSBSim's own language; both files are generated, by
:mod:`thermalsoar.envs.jsbsim_thermal_xml` and :mod:`thermalsoar.envs.jsbsim_field`
(which share the formulas' XML), and tests/aircraft checks them against these.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from thermalsoar.envs.jit import jit

__all__ = [
    "base_drift",
    "base_drift_float",
    "base_drift_rows",
    "core_profile",
    "core_profile_any",
    "radial_shape",
    "radial_shape_any",
]


def core_profile_any(zeta: Any, z_star: Any) -> tuple[Any, Any, Any, Any]:
    """core(z) = w_core / w*, R and their height derivatives at zeta = z/z* > 0 (floats
    or arrays)."""
    c = np.cbrt(zeta)
    core = c * (1.0 - 1.1 * zeta)
    radius = 0.08 * z_star * c * (1.0 - 0.25 * zeta)
    dc_dz = c / (3.0 * zeta * z_star)
    dcore_dz = dc_dz * (1.0 - 1.1 * zeta) - 1.1 * c / z_star
    dradius_dz = 0.08 * z_star * (dc_dz * (1.0 - 0.25 * zeta) - 0.25 * c / z_star)
    return core, radius, dcore_dz, dradius_dz


def radial_shape_any(q: Any) -> tuple[Any, Any]:
    """shape(q) = exp(-q) (1 - q) and slope(q) = exp(-q) (q - 2) at q = (r / R)^2, so that
    w = w_core shape and dw/dr = 2 r w_core slope / R^2 (floats or arrays)."""
    eq = np.exp(-q)
    return eq * (1.0 - q), eq * (q - 2.0)


core_profile = jit(core_profile_any)  # the compiled scalar forms, for the kernels
radial_shape = jit(radial_shape_any)


def base_drift_float(
    t: float, code: int, speed: float, gusty: bool, period: float, seg_u: Any, seg_d: Any, nseg: int
) -> tuple[float, float]:
    """X(t) and dX/dt of the centre line's base along +north, m and m/s, at time t (floats).

    ``code``: the drift mode (0 with the wind, 1 anchored, 2 at its own ``speed``); with the
    wind, ``seg_u[k]`` is the wind of gust segment k (of ``period`` s, ``nseg`` of them
    drawn) and ``seg_d[k]`` the drift at its start; without gusts, ``seg_u[0]`` is the mean
    wind. The single thermal (:meth:`~thermalsoar.envs.atmosphere.Atmosphere.drift_m`), the
    plant's kernel and the batched env all move the base with this function."""
    if code == 1:
        return 0.0, 0.0
    if code == 2:
        return speed * t, speed
    if not gusty:
        return seg_u[0] * t, seg_u[0]
    k = min(max(int(t // period), 0), nseg - 1)
    return seg_d[k] + seg_u[k] * (t - k * period), seg_u[k]


base_drift = jit(base_drift_float)  # compiled, for the kernels


@jit
def base_drift_rows(t, code, speed, gusty, period, seg_u, seg_d, nseg, out):  # pragma: no cover - compiled
    """:func:`base_drift` of many gliders: row i's time, gust flag and schedule (rows of
    ``seg_u``/``seg_d``, ``nseg[i]`` drawn) -> ``out[i] = (X, dX/dt)``."""
    for i in range(t.shape[0]):
        x, rate = base_drift(t[i], code, speed, gusty[i], period, seg_u[i], seg_d[i], nseg[i])
        out[i, 0] = x
        out[i, 1] = rate
