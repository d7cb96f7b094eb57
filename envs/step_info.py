"""The batched env's infos: the scalar env's info dicts, filled on first use.

Building a dict per env and step would cost the batched env
(:class:`~thermalsoar.envs.vec_env.BatchedSoaringTask`) as much as flying the gliders, so
its infos are :class:`StepInfo` dicts filled from a private copy of the step's numbers (a
:class:`Frame`) the first time they are read (``info.get("episode")`` of a key they will
never have costs nothing); a finished episode's info holds ``episode_summary`` and its
termination (and, in the SB3 view, ``terminal_observation``) from the start. The
gymnasium view reads every env's info at once instead, as arrays
(:meth:`Frame.columns`), through the same :func:`step_info`.
"""

from __future__ import annotations

import copy
from typing import Any, TypedDict, cast

import numpy as np

from thermalsoar.envs.config import REWARD_TERMS


class SoaringInfo(TypedDict, total=False):
    """The info of a step (a reset's has no ``reward_terms``) of both envs: SI units, frames
    in the names (NED; ne: north and east), what :func:`step_info` writes."""

    time_s: float
    position_ned_m: tuple[float, float, float]
    ground_velocity_ned_mps: tuple[float, float, float]
    heading_rad: float
    wind_estimate_ne_mps: tuple[float, float]  # the wind a real aircraft's estimator would report
    relative_position_ne_m: tuple[float, float]  # from the (nearest) thermal's centre at the glider's height
    distance_to_centre_m: float
    height_m: float
    climb_mps: float
    airspeed_mps: float  # V of the observation: ground speed in "paper", air speed otherwise
    bank_rad: float
    alpha_rad: float
    commands_rad: tuple[float, float, float]  # bank, AoA, sideslip commanded
    wind_ned_mps: tuple[float, float, float]
    wind_mps: float  # the episode's mean horizontal wind u
    termination: str | None  # why the episode ended (envs.task.TERMINATIONS), None while flying
    reward_terms: dict[str, float]  # each term of the step's reward; they sum to it
    episode_summary: dict[str, Any]  # the finished episode's figures (its last step only)


#: the keys an info is filled with on first use (the scalar env's, plus SB3's
#: TimeLimit.truncated in the SB3 view: a step frame's ``extra``); a finished episode's
#: info also has episode_summary (and in the SB3 view terminal_observation) from the start
LAZY_INFO_KEYS = frozenset((*SoaringInfo.__annotations__, "TimeLimit.truncated")) - {"episode_summary"}


class Frame:
    """The info values of some envs at one step or reset: a private copy (one column per
    env), so that later steps cannot change what an unread info will say."""

    __slots__ = ("extra", "step", "values")

    def __init__(self, values: np.ndarray, step: bool, extra: dict[str, Any] | None = None) -> None:
        self.values = values
        self.step = step  # a step's info (reward terms), not a reset's
        self.extra = extra or {}  # keys a view adds to each of its infos (SB3's TimeLimit.truncated)

    def info(self, j: int) -> dict[str, Any]:
        """The scalar env's info of column j."""
        info = _info_of(self.values[:, j].tolist(), self.step)
        info.update(self.extra)
        return info

    def columns(self) -> dict[str, Any]:
        """Every env's info in gymnasium's vector form: a key's values as an array (floats
        as float64, tuples and None as object arrays, dicts as nested such dicts), with its
        ``_key`` mask, equal to what ``VectorEnv._add_info`` builds from the N dicts."""
        n = self.values.shape[1]
        info = _info_of([row.copy() for row in self.values], self.step)  # own arrays: callers mutate them
        info.update(self.extra)
        return _columns(info, n)


def _info_of(values: Any, step: bool) -> dict[str, Any]:
    """:func:`step_info` of one env's column (floats) or of every env's rows (arrays)."""
    (t, n, e, h, cn, ce, d, climb, v, bank, alpha, cb, ca, cs, wn, we, wd, wind, vn, ve, heading, *terms) = values
    # SoaringInfo's keys; for every env's rows its values are arrays, not floats
    return cast(
        "dict[str, Any]",
        step_info(
            t,
            (n, e, h),
            (cn, ce),
            d,
            climb,
            v,
            bank,
            alpha,
            (cb, ca, cs),
            (wn, we, wd),
            wind,
            (vn, ve),
            heading,
            dict(zip(REWARD_TERMS, terms)) if step else None,
            None,
        ),
    )


def _columns(info: dict[str, Any], n: int) -> dict[str, Any]:
    """Gymnasium's vector form of an info whose values are every env's (arrays, tuples of
    arrays, nested dicts; a scalar is every env's), all n envs having every key."""
    out: dict[str, Any] = {}
    for key, value in info.items():
        if isinstance(value, dict):
            out[key] = _columns(value, n)
        elif isinstance(value, np.ndarray):
            out[key] = value
        elif isinstance(value, tuple):  # of arrays: one tuple of floats per env
            out[key] = np.fromiter(zip(*(part.tolist() for part in value)), dtype=object, count=n)
        elif type(value) in (int, float, bool):
            out[key] = np.full(n, value, dtype=type(value))
        else:
            out[key] = np.full(n, value, dtype=object)
        out[f"_{key}"] = np.ones(n, dtype=np.bool_)
    return out


def step_info(
    time_s: float,
    position_neh_m: tuple[float, float, float],
    centre_ne_m: tuple[float, float],
    distance_m: float,
    climb_mps: float,
    airspeed_mps: float,
    bank_rad: float,
    alpha_rad: float,
    commands_rad: tuple[float, float, float],
    wind_ned_mps: tuple[float, float, float],
    wind_mps: float,
    ground_velocity_ne_mps: tuple[float, float],
    heading_rad: float,
    reward_terms: dict[str, float] | None,
    termination: str | None,
) -> SoaringInfo:
    """A step's (or a reset's, without ``reward_terms``) info dict, written once for both envs:
    the scalar env builds it from its state, the batched env from a column of its frame."""
    n, e, h = position_neh_m
    cn, ce = centre_ne_m
    wn, we, wd = wind_ned_mps
    vn, ve = ground_velocity_ne_mps
    info: SoaringInfo = {
        "time_s": time_s,
        "position_ned_m": (n, e, -h),
        "ground_velocity_ned_mps": (vn, ve, -climb_mps),
        "heading_rad": heading_rad,
        "wind_estimate_ne_mps": (wn, we),
        "relative_position_ne_m": (n - cn, e - ce),
        "distance_to_centre_m": distance_m,
        "height_m": h,
        "climb_mps": climb_mps,
        "airspeed_mps": airspeed_mps,
        "bank_rad": bank_rad,
        "alpha_rad": alpha_rad,
        "commands_rad": commands_rad,
        "wind_ned_mps": wind_ned_mps,
        "wind_mps": wind_mps,
        "termination": termination,
    }
    if reward_terms is not None:
        info["reward_terms"] = reward_terms
    return info


class StepInfo(dict):
    """An env's info, filled from its frame on first use (keys already set are kept).

    It is a real ``dict`` (``isinstance``, ``json``, ``pickle``, ``copy`` and ``{**info}``
    all see the filled contents); asking it for a key it will never be filled with
    (SB3's ``info.get("episode")``) answers from what it holds, without filling it.
    """

    __slots__ = ("_frame", "_j")  # two slots, not a tuple: one GC-tracked object per env, not two
    _frame: Frame | None  # annotations only (no class attributes): the slots' types
    _j: int

    def _fill(self) -> None:
        frame = self._frame
        if frame is not None:
            self._frame = None
            for key, value in frame.info(self._j).items():
                dict.setdefault(self, key, value)

    def get(self, key: Any, default: Any = None) -> Any:
        if self._frame is not None and key not in LAZY_INFO_KEYS:
            return dict.get(self, key, default)
        self._fill()
        return dict.get(self, key, default)

    def __contains__(self, key: object) -> bool:
        if self._frame is not None and key not in LAZY_INFO_KEYS:
            return dict.__contains__(self, key)
        self._fill()
        return dict.__contains__(self, key)

    def __eq__(self, other: object) -> bool:  # dict's C comparison reads both raw tables
        self._fill()
        if isinstance(other, StepInfo):
            other._fill()
        return dict.__eq__(self, other)

    def __ne__(self, other: object) -> bool:
        equal = self.__eq__(other)
        return equal if equal is NotImplemented else not equal

    __hash__ = None

    def __reduce_ex__(self, protocol: Any) -> Any:  # pickles (and deep-copies) as a plain dict
        self._fill()
        return dict, (dict.copy(self),)

    def __copy__(self) -> dict[str, Any]:
        self._fill()
        return dict.copy(self)

    def __deepcopy__(self, memo: dict[int, Any]) -> dict[str, Any]:
        self._fill()
        return copy.deepcopy(dict.copy(self), memo)


def _filling(name: str) -> Any:
    base = getattr(dict, name)

    def method(self: StepInfo, *args: Any, **kwargs: Any) -> Any:
        self._fill()
        return base(self, *args, **kwargs)

    method.__name__ = name
    method.__doc__ = base.__doc__
    return method


for _name in (
    "__getitem__",
    "__setitem__",
    "__delitem__",
    "__iter__",
    "__reversed__",
    "__len__",
    "__repr__",
    "__or__",
    "__ror__",
    "__ior__",
    "keys",
    "values",
    "items",
    "copy",
    "pop",
    "popitem",
    "setdefault",
    "update",
    "clear",
):
    setattr(StepInfo, _name, _filling(_name))


def lazy_infos(frame: Frame, n: int) -> list[StepInfo]:
    out = [StepInfo() for _ in range(n)]
    for j, info in enumerate(out):
        info._frame = frame
        info._j = j
    return out
