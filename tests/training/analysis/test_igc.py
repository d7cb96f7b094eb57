"""The IGC writer (training/analysis/igc.py) writes only what the reader, and so `track`, accepts."""

from __future__ import annotations

import datetime as dt

import numpy as np
import pytest

from thermalsoar.envs.errors import TrackError
from thermalsoar.training.analysis.igc import b_record, igc_text, read_igc_fixes, wrap_longitude


def test_a_flight_across_the_antimeridian_is_written_west_of_it(tmp_path):
    """issue 23 item 13: the writer emitted longitude 180.001 E, which `track` rejects."""
    assert wrap_longitude(180.001) == pytest.approx(-179.999)
    assert wrap_longitude(-180.0) == -180.0 and wrap_longitude(540.5) == pytest.approx(-179.5)
    t = np.arange(12.0)
    lon = 179.9995 + 0.0002 * t  # from 179.9995 E to 180.0017 E
    text = igc_text(dt.datetime(2024, 6, 21, 12, tzinfo=dt.timezone.utc), t, np.full(12, 10.0), lon, np.full(12, 500.0))
    (tmp_path / "f.igc").write_text(text)
    fixes = read_igc_fixes(tmp_path / "f.igc")
    assert len(fixes.lon_deg) == 12
    assert fixes.lon_deg[0] == pytest.approx(179.9995, abs=2e-5) and fixes.lon_deg[-1] < -179.99


@pytest.mark.parametrize("altitude", [30000.0, -1500.0, float("nan")])
def test_an_altitude_igc_cannot_hold_is_refused_not_clamped(altitude):
    """issue 23 item 13: 30 km was written as 99999 m without a word."""
    with pytest.raises(TrackError, match=r"altitude must be in \[-1000, 20000\] m"):
        b_record(0.0, 10.0, 10.0, altitude, 500.0)
    assert b_record(0.0, 10.0, 10.0, 19999.6, -999.6).endswith("A20000-1000")
