"""Strict JSON out: what the commands write parses in every JSON reader.

Python's ``json`` writes ``NaN`` and ``Infinity`` for non-finite floats, which are not
JSON: strict parsers (browsers' ``JSON.parse``, jq, most languages' libraries) reject the
whole file. A number that is missing or undefined (the standard error of one episode, a
bank not estimated) is written as ``null`` instead, and numpy scalars and arrays as the
numbers and lists they hold.
"""

from __future__ import annotations

import json
import math
from typing import Any

import numpy as np


def plain(value: Any) -> Any:
    """``value`` with non-finite floats as None, tuples and arrays as lists, numpy
    scalars as Python numbers (recursively through mappings and sequences)."""
    if isinstance(value, dict):
        return {str(k) if not isinstance(k, str) else k: plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [plain(v) for v in value]
    if isinstance(value, np.ndarray):
        return [plain(v) for v in value.tolist()]
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def dumps(value: Any, **kwargs: Any) -> str:
    """``json.dumps`` of :func:`plain` ``(value)``, refusing anything still not JSON."""
    return json.dumps(plain(value), allow_nan=False, **kwargs)
