"""``thermalsoar track`` for a movement ecologist: the per-thermal table, GeoJSON, overview, page."""

from __future__ import annotations

import csv
import datetime as dt
import json
import math

import numpy as np
import pytest

from thermalsoar.envs.units import DEFAULT_ORIGIN
from thermalsoar.training.analysis.replay import Flight, fly_flight, write_igc
from thermalsoar.training.analysis.track_export import utc_text, wind_from_deg
from thermalsoar.training.cli import main


@pytest.fixture(scope="module")
def circles():
    """400 s of constant-bank circles drifting with a 3 m/s wind towards +north."""
    flight, _ = fly_flight(
        "circling", 3.0, 400.0, env_options={"dynamics": "air", "glider": "vulture", "start_distance_m": (10.0, 20.0)}
    )
    return flight


def test_wind_direction_is_where_it_blows_from():
    assert wind_from_deg(3.0, 0.0) == pytest.approx(180.0)  # drifting north: a southerly
    assert wind_from_deg(0.0, -2.0) == pytest.approx(90.0)  # drifting west: an easterly
    assert wind_from_deg(-1.0, -1.0) == pytest.approx(45.0)
    assert math.isnan(wind_from_deg(0.0, 0.0))


def test_utc_times_carry_the_date_across_midnight():
    assert utc_text(86390.0, dt.date(2009, 11, 6), 20.0) == "2009-11-07T00:00:10Z"
    assert utc_text(3600.0, None, 61.0) == "01:01:01Z"
    assert utc_text(math.nan, None, 5.0) == ""


def test_track_writes_table_geojson_overview_and_page(circles, tmp_path, capsys):
    igc = write_igc(circles, tmp_path / "circles.igc")
    out = tmp_path / "out"
    assert main(["track", str(igc), "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    (row,) = list(csv.DictReader((out / "circles_thermals.csv").open()))
    assert row["start_utc"].endswith("T12:00:00Z")  # replay's default start, 2024-06-21 12:00 UTC
    assert float(row["wind_from_deg"]) == pytest.approx(180.0, abs=8.0)  # the 3 m/s wind towards +north
    assert float(row["gain_m"]) == float(row["exit_height_m"]) - float(row["entry_height_m"])
    assert float(row["entry_height_m"]) == pytest.approx(circles.height_m[0] + DEFAULT_ORIGIN[2], abs=1.0)
    lat, lon = float(row["lat_deg"]), float(row["lon_deg"])
    assert lat == pytest.approx(DEFAULT_ORIGIN[0], abs=0.01) and lon == pytest.approx(DEFAULT_ORIGIN[1], abs=0.01)
    assert f"{lat:.5f} {lon:.5f}" in printed
    features = json.loads((out / "circles.geojson").read_text())["features"]
    assert [f["geometry"]["type"] for f in features] == ["LineString", "Point"]
    assert len(features[0]["geometry"]["coordinates"]) == 401
    assert features[1]["geometry"]["coordinates"][:2] == [lon, lat]  # GeoJSON: longitude first
    assert features[1]["properties"]["climb_mps"] == pytest.approx(float(row["climb_mps"]))
    assert (out / "circles_overview.png").stat().st_size > 10_000
    page = (out / "circles_view.html").read_text()
    assert '"thermals":[{"start_s":' in page
    assert main(["track", str(igc), "--out", str(tmp_path / "quiet"), "--no-view"]) == 0
    assert not (tmp_path / "quiet" / "circles_view.html").exists()


def test_the_gap_message_names_the_option(circles, tmp_path, capsys):
    every = slice(None, None, 4)
    sparse = Flight(
        circles.time_s[every], circles.north_m[every], circles.east_m[every], circles.height_m[every], name="sparse"
    )
    igc = write_igc(sparse, tmp_path / "sparse.igc")
    assert main(["track", str(igc), "--out", str(tmp_path / "out"), "--no-view"]) == 0
    printed = capsys.readouterr().out
    assert "not estimated" in printed and "--max-gap-s" in printed
    (row,) = list(csv.DictReader((tmp_path / "out" / "sparse_thermals.csv").open()))
    assert np.isnan(float(row["bank_deg"])) and float(row["climb_mps"]) > 0.0
