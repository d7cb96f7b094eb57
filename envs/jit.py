"""Optional compilation of the physics kernels with numba.

The atmosphere's and the point-mass glider's formulas are written once, as plain
scalar Python on floats and tuples. :func:`jit` compiles them with numba when it is
installed (the single plant and the batched plant then run the same machine code, and
a batch of N gliders costs a few microseconds per glider-second); without numba they
run as ordinary Python, slower but identical in meaning. ``THERMALSOAR_NO_JIT=1``
turns compilation off, for debugging.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from typing import Any, TypeVar

F = TypeVar("F", bound=Callable[..., Any])

try:  # pragma: no cover - depends on the environment
    if os.environ.get("THERMALSOAR_NO_JIT", "") not in ("", "0"):
        raise ImportError("compilation turned off by THERMALSOAR_NO_JIT")
    import numba

    HAVE_NUMBA = True
except ImportError:  # pragma: no cover
    numba = None  # type: ignore[assignment]  # the optional module, absent
    HAVE_NUMBA = False


def jit(fn: F) -> F:
    """Compile ``fn`` in nopython mode (cached on disk) when numba is available.

    ``error_model="numpy"``: a division by zero gives inf/NaN, which the plants detect
    as divergence, instead of raising inside compiled code.
    """
    if not HAVE_NUMBA:
        return fn
    return numba.njit(cache=True, error_model="numpy")(fn)  # type: ignore[return-value]
