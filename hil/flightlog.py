"""The bridge's decision log: one CSV row per decision and per health change.

Each decision row holds everything needed to check the bridge offline against the
env: the sensor sample the observation was built from, whether the observation memory
was reset at that row, the observation itself, the commands held before the decision
(the scripted controllers read them), the action and the new commands, and the Euler
target sent: ``roll_target_rad``/``pitch_target_rad`` within the vehicle's limits,
``wanted_*`` what the commands asked for before them, ``clipped`` whether they differ,
``roll_limit_rad`` the roll limit planned to, ``alpha_min_rad``/``alpha_max_rad`` the
AoA range the pitch limits leave at that roll and flight path, and ``roll_now_rad``/
``pitch_now_rad`` the Euler attitude measured then (ATTITUDE). Other rows (``kind`` =
"failsafe", "resume", "waiting", "streams", "limits", "time_scale", "stop") carry the
reason. Every row is
flushed as it is written, so a bridge killed outright (SIGKILL, power loss of the
companion) leaves every decision it made on disk. The raw MAVLink traffic goes to a
.tlog beside it (see :class:`thermalsoar.hil.mav.TlogWriter`).
"""

from __future__ import annotations

import csv
import math
import time
from pathlib import Path
from typing import Any

import numpy as np

from thermalsoar.envs.observation import SensorSample
from thermalsoar.hil.limits import PlannedTarget

SAMPLE_FIELDS = (
    "airspeed_mps",
    "climb_mps",
    "bank_rad",
    "alpha_rad",
    "heading_rad",
    "wind_north_mps",
    "wind_east_mps",
)
_HEAD = (
    "kind",
    "wall_time_s",
    "mono_s",
    "vehicle_time_s",
    "mode",
    "healthy",
    "reason",
    "step",
    "obs_reset",
    *SAMPLE_FIELDS,
    "height_m",
    "gamma_rad",
    "prev_bank_rad",
    "prev_alpha_rad",
    "prev_sideslip_rad",
)
_TAIL = (
    "cmd_bank_rad",
    "cmd_alpha_rad",
    "cmd_sideslip_rad",
    "roll_target_rad",
    "pitch_target_rad",
    "latency_ms",
    "wanted_roll_rad",
    "wanted_pitch_rad",
    "roll_limit_rad",
    "alpha_min_rad",
    "alpha_max_rad",
    "clipped",
    "roll_now_rad",
    "pitch_now_rad",
)


class DecisionLog:
    """CSV writer with a fixed column layout for a given observation and action size."""

    def __init__(self, path: str | Path, n_obs: int, n_actions: int) -> None:
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self.n_obs, self.n_actions = n_obs, n_actions
        self.columns = (*_HEAD, *(f"action_{i}" for i in range(n_actions)), *_TAIL, *(f"obs_{i}" for i in range(n_obs)))
        self._file = open(self.path, "w", newline="")  # noqa: SIM115 - closed in close()
        self._writer = csv.DictWriter(self._file, fieldnames=self.columns, restval="")
        self._writer.writeheader()

    def decision(
        self,
        *,
        mono_s: float,
        vehicle_time_s: float,
        mode: str,
        step: int,
        obs_reset: bool,
        sample: SensorSample,
        height_m: float,
        gamma_rad: float,
        prev_commands: tuple[float, float, float],
        action: np.ndarray,
        commands: tuple[float, float, float],
        latency_ms: float,
        observation: np.ndarray,
        planned: PlannedTarget | None = None,
        roll_target_rad: float = math.nan,
        pitch_target_rad: float = math.nan,
    ) -> None:
        """One decision row; the target is ``planned`` (or, without the limits' view,
        ``roll_target_rad``/``pitch_target_rad``)."""
        clipped = planned is not None and planned.clipped
        if planned is None:
            planned = PlannedTarget(
                roll_target_rad, pitch_target_rad, roll_target_rad, pitch_target_rad, math.nan, math.nan, math.nan
            )
        row: dict[str, Any] = {
            "kind": "decision",
            "wall_time_s": f"{time.time():.6f}",
            "mono_s": f"{mono_s:.6f}",
            "vehicle_time_s": vehicle_time_s,
            "mode": mode,
            "healthy": 1,
            "reason": "",
            "step": step,
            "obs_reset": int(obs_reset),
            "height_m": height_m,
            "gamma_rad": gamma_rad,
            "prev_bank_rad": prev_commands[0],
            "prev_alpha_rad": prev_commands[1],
            "prev_sideslip_rad": prev_commands[2],
            "cmd_bank_rad": commands[0],
            "cmd_alpha_rad": commands[1],
            "cmd_sideslip_rad": commands[2],
            "roll_target_rad": planned.roll_rad,
            "pitch_target_rad": planned.pitch_rad,
            "latency_ms": f"{latency_ms:.3f}",
            "wanted_roll_rad": planned.wanted_roll_rad,
            "wanted_pitch_rad": planned.wanted_pitch_rad,
            "roll_limit_rad": planned.roll_limit_rad,
            "alpha_min_rad": planned.alpha_min_rad,
            "alpha_max_rad": planned.alpha_max_rad,
            "clipped": int(clipped),
            "roll_now_rad": planned.roll_now_rad,
            "pitch_now_rad": planned.pitch_now_rad,
        }
        for name in SAMPLE_FIELDS:
            row[name] = repr(float(getattr(sample, name)))
        for i, a in enumerate(np.asarray(action, dtype=float).reshape(-1)):
            row[f"action_{i}"] = repr(float(a))
        for i, o in enumerate(np.asarray(observation, dtype=np.float32).reshape(-1)):
            row[f"obs_{i}"] = repr(float(o))
        self._writer.writerow(row)
        self._file.flush()  # a killed bridge loses no decision

    def event(self, *, kind: str, mono_s: float, vehicle_time_s: float, mode: str, healthy: bool, reason: str) -> None:
        self._writer.writerow(
            {
                "kind": kind,
                "wall_time_s": f"{time.time():.6f}",
                "mono_s": f"{mono_s:.6f}",
                "vehicle_time_s": vehicle_time_s,
                "mode": mode,
                "healthy": int(healthy),
                "reason": reason,
            }
        )
        self._file.flush()

    def close(self) -> None:
        if not self._file.closed:
            self._file.close()


def read_log(path: str | Path) -> list[dict[str, Any]]:
    """All rows of a decision log; numeric columns as floats (empty -> NaN)."""
    rows = []
    with open(path, newline="") as f:
        for raw in csv.DictReader(f):
            row: dict[str, Any] = {}
            for k, v in raw.items():
                if k in ("kind", "mode", "reason"):
                    row[k] = v
                else:
                    row[k] = float(v) if v not in ("", None) else math.nan
            rows.append(row)
    return rows


def decision_arrays(rows: list[dict[str, Any]]) -> dict[str, np.ndarray]:
    """Decision rows as arrays: obs (N, n_obs) float32, action (N, k), prev (N, 3), sample fields."""
    dec = [r for r in rows if r["kind"] == "decision"]
    n_obs = sum(1 for k in (dec[0] if dec else {}) if k.startswith("obs_") and k != "obs_reset")
    n_act = sum(1 for k in (dec[0] if dec else {}) if k.startswith("action_"))
    out: dict[str, np.ndarray] = {
        "obs": np.array([[r[f"obs_{i}"] for i in range(n_obs)] for r in dec], dtype=np.float32),
        "action": np.array([[r[f"action_{i}"] for i in range(n_act)] for r in dec], dtype=float),
        "prev_commands": np.array(
            [[r["prev_bank_rad"], r["prev_alpha_rad"], r["prev_sideslip_rad"]] for r in dec], dtype=float
        ),
        "obs_reset": np.array([bool(r["obs_reset"]) for r in dec]),
    }
    for name in (
        *SAMPLE_FIELDS,
        "vehicle_time_s",
        "height_m",
        "latency_ms",
        "mono_s",
        "cmd_bank_rad",
        "cmd_alpha_rad",
        "roll_target_rad",
        "pitch_target_rad",
        "wanted_roll_rad",
        "wanted_pitch_rad",
        "roll_limit_rad",
        "alpha_min_rad",
        "alpha_max_rad",
        "clipped",
        "roll_now_rad",
        "pitch_now_rad",
    ):
        out[name] = np.array([r.get(name, math.nan) for r in dec], dtype=float)  # older logs lack some
    return out


def sample_from_row(arrays: dict[str, np.ndarray], i: int) -> SensorSample:
    """The logged sensor sample of decision ``i``."""
    return SensorSample(**{name: float(arrays[name][i]) for name in SAMPLE_FIELDS})
