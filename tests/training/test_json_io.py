"""Strict JSON out (training/json_io.py): no NaN or Infinity in any file a command writes."""

from __future__ import annotations

import json
import math

import numpy as np

from thermalsoar.training.cli import main
from thermalsoar.training.json_io import dumps


def _strict(text: str):
    def refuse(name: str):
        raise AssertionError(f"not JSON: {name}")

    return json.loads(text, parse_constant=refuse)


def test_non_finite_numbers_become_null():
    text = dumps({"a": math.nan, "b": [np.float64(np.inf), 1.5], "c": (np.int64(2), -math.inf), 3.0: "x"})
    assert _strict(text) == {"a": None, "b": [None, 1.5], "c": [2, None], "3.0": "x"}


def test_a_compare_report_with_nan_radius_is_strict_json(tmp_path, capsys):
    """issue 23 item 13: report.json held NaN (the circling radius of a straight flight)."""
    assert (
        main(
            ["compare", "--plants", "air", "--duration-s", "5", "--bank-deg", "0", "--no-view", "--out", str(tmp_path)]
        )
        == 0
    )
    capsys.readouterr()
    report = _strict((tmp_path / "report.json").read_text())
    assert report["summaries"]["pointmass-air"]["mean_circling_radius_m"] is None
