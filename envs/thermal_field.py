"""A field of thermals: several drifting thermals that grow, mature, decay and are replaced.

The paper flies one thermal, always there; a glider that has to *find* lift needs
several, not all alike and not forever. A field is a square of side ``size_m`` that
repeats itself in north and east (a periodic tiling, so the density holds wherever the
glider flies and a finite set of thermals describes an endless field), holding
``count = round(density_per_km2 * area)`` thermals at once:

- positions uniform in the square, at least ``min_spacing_m`` apart (distances measured
  across the tiling's edges too), drawn by rejection;
- each thermal its own w*, uniform in ``w_star_mps``, and the paper's profile (Eq. 3-4)
  scaled by its life-cycle envelope s(t)::

      s(t) = clip(min((t - t_b) / T_grow, (t_end - t) / T_decay), 0, 1),
      t_end = t_b + T_grow + T_mature + T_decay

  (growth from nothing, a plateau, decay back to nothing; T_mature uniform in
  ``mature_s``);
- when a thermal has decayed, a new one is born in its slot at that instant, elsewhere
  (at least ``min_spacing_m`` from every living thermal), so the density holds and the
  updraft stays continuous in time.

Every thermal of the field drifts as the single thermal does (the same X(t) of
:mod:`thermalsoar.envs.atmosphere`: with the wind, anchored or at its own speed, and the
same lean; a "mountain" thermal leans by u / (0.4576 w*) with its own w*). Positions
are those of the centre lines' bases at t = 0 relative to the field's origin (the
thermal config's ``centre_start_ne_m``).

Slot 0 starts as the reference thermal: at the origin, with the config's w*, at the start
of its mature phase, so that an episode's start "d metres from the thermal" keeps its
meaning; the other slots start at random ages, so that at t = 0 some thermals are
growing and some decaying. Later generations of slot 0 are drawn like the others.

The schedule is drawn lazily, in time order, from the field's own generator (seeded
once from the env's), so it is the same however and whenever it is asked for.
Thermals are passed to the compiled kernels as rows of :data:`ROW` (one row per thermal
instance overlapping a time window; rows not alive at a time contribute nothing), so the
point-mass plants, single and batched, and the JSBSim plant fly the same air.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from thermalsoar.envs.errors import ConfigError
from thermalsoar.envs.jit import jit
from thermalsoar.envs.thermal_shape import core_profile, radial_shape
from thermalsoar.envs.validation import check_number, check_pair

#: most thermals a field may hold at once
FIELD_MAX_THERMALS = 32
#: columns of a thermal row: base position at t = 0 (m), w*, lean (m per m), birth time
#: and the three phase durations (s)
ROW = ("north_m", "east_m", "w_star_mps", "lean_m_per_m", "birth_s", "growth_s", "mature_s", "decay_s")
N_COLS = len(ROW)
NORTH, EAST, W_STAR, LEAN, BIRTH, GROWTH, MATURE, DECAY = range(N_COLS)
#: tries of the rejection draw of a position before the farthest candidate is taken
_PLACEMENT_TRIES = 200
#: largest disc coverage count * pi (s/2)^2 / size^2 accepted (random sequential
#: packing jams near 0.55; below 0.4 a new position is found in a few tries)
_MAX_COVERAGE = 0.4


@dataclass(frozen=True)
class FieldConfig:
    """How a field of thermals is laid out and lives (option names are the env's).

    Attributes:
        density_per_km2: thermals per square kilometre (``field_density_per_km2``).
        size_m: side of the repeating square (``field_size_m``).
        min_spacing_m: least distance between living thermals (``field_min_spacing_m``).
        w_star_mps: (low, high) of each thermal's w* (``field_w_star_mps``).
        growth_s: time from birth to full strength (``field_growth_s``).
        mature_s: (low, high) of the time at full strength (``field_mature_s``).
        decay_s: time from full strength to nothing (``field_decay_s``).
    """

    density_per_km2: float = 1.0
    size_m: float = 3000.0
    min_spacing_m: float = 300.0
    w_star_mps: tuple[float, float] = (3.0, 7.0)
    growth_s: float = 120.0
    mature_s: tuple[float, float] = (300.0, 900.0)
    decay_s: float = 180.0

    def __post_init__(self) -> None:
        check_number("field_density_per_km2", self.density_per_km2, 0.0, 100.0, low_open=True)
        check_number("field_size_m", self.size_m, 200.0, 100000.0)
        count = self.count
        if not 1 <= count <= FIELD_MAX_THERMALS:
            raise ConfigError(
                f"field_density_per_km2 x field_size_m^2 must give 1 to {FIELD_MAX_THERMALS} thermals, got "
                f"{self.density_per_km2} per km^2 on ({self.size_m} m)^2 = {count}"
            )
        check_number("field_min_spacing_m", self.min_spacing_m, 0.0, self.size_m / 2.0)
        coverage = count * math.pi * (0.5 * self.min_spacing_m) ** 2 / self.size_m**2
        if coverage > _MAX_COVERAGE:
            largest = 2.0 * self.size_m * math.sqrt(_MAX_COVERAGE / (math.pi * count))
            raise ConfigError(
                f"field_min_spacing_m must be at most {largest:.0f} m for {count} thermals on "
                f"({self.size_m} m)^2, got {self.min_spacing_m}"
            )
        object.__setattr__(self, "w_star_mps", check_pair("field_w_star_mps", self.w_star_mps, 0.1, 30.0))
        check_number("field_growth_s", self.growth_s, 1.0, 3600.0)
        object.__setattr__(self, "mature_s", check_pair("field_mature_s", self.mature_s, 0.0, 36000.0))
        check_number("field_decay_s", self.decay_s, 1.0, 3600.0)

    @property
    def count(self) -> int:
        """Thermals alive at once."""
        return round(self.density_per_km2 * (self.size_m / 1000.0) ** 2)


# -- compiled per-point formulas ------------------------------------------------------------
@jit
def envelope(t, birth, growth, mature, decay):
    """The life-cycle factor s(t) in [0, 1] and its time derivative (per second)."""
    a = (t - birth) / growth
    b = (birth + growth + mature + decay - t) / decay
    if a <= 0.0 or b <= 0.0:
        return 0.0, 0.0
    if a < b:
        if a < 1.0:
            return a, 1.0 / growth
        return 1.0, 0.0
    if b < 1.0:
        return b, -1.0 / decay
    return 1.0, 0.0


@jit
def wrap(x, size):
    """x folded into [-size/2, size/2): the offset to the nearest copy of a tiled point."""
    return x - size * math.floor(x / size + 0.5)


@jit
def field_updraft(
    rows,
    m,
    size,
    z_star,
    drift_m,
    drift_rate_mps,
    t,
    north_m,
    east_m,
    height_m,
    air_north_mps,
    air_east_mps,
    air_up_mps,
    u_mps,
):
    """Updraft of the field's rows at one point and its rate along the point's path.

    ``rows`` (at least m rows of :data:`ROW`); ``u_mps`` is the horizontal wind at the
    point (the path's ground velocity is the air velocity plus the wind). Returns (w,
    dw/dt), the rate including each thermal's growth or decay; (0, 0) at and below the
    ground.
    """
    if height_m <= 0.0:
        return 0.0, 0.0
    core1, radius, dcore1_dz, dr_dz = core_profile(height_m / z_star, z_star)
    inv_r2 = 1.0 / (radius * radius)
    w_sum = 0.0
    rate_h = 0.0  # the horizontal-motion and explicit-time parts of dw/dt
    rate_z = 0.0  # d/dz of the sum at the point, moving centre lines included (times climb)
    ground_n = air_north_mps + u_mps - drift_rate_mps
    for j in range(m):
        s, ds = envelope(t, rows[j, BIRTH], rows[j, GROWTH], rows[j, MATURE], rows[j, DECAY])
        if s == 0.0 and ds == 0.0:
            continue
        lean = rows[j, LEAN]
        dn = wrap(north_m - (rows[j, NORTH] + drift_m + lean * height_m), size)
        de = wrap(east_m - rows[j, EAST], size)
        q = (dn * dn + de * de) * inv_r2
        if q > 60.0:
            continue
        shape, slope = radial_shape(q)
        w_star = rows[j, W_STAR]
        ws = w_star * s
        w_sum += ws * core1 * shape
        fac = ws * core1 * slope * inv_r2  # dw/dr = 2 r fac
        dw_dz = ws * dcore1_dz * shape - 2.0 * q * fac * radius * dr_dz
        rate_h += 2.0 * fac * (dn * ground_n + de * air_east_mps) + w_star * ds * core1 * shape
        rate_z += dw_dz - 2.0 * fac * dn * lean
    climb = air_up_mps + w_sum
    return w_sum, rate_h + rate_z * climb


@jit
def nearest_row(rows, m, size, drift_m, t, north_m, east_m, height_m):
    """(index, dn, de) of the living row whose nearest copy is nearest to the point, with
    (dn, de) the point minus that copy's centre line; the nearest of all rows if none lives."""
    best, best_any = -1, -1
    d2_best, d2_any = math.inf, math.inf
    dn_best = de_best = dn_any = de_any = 0.0
    for j in range(m):
        dn = wrap(north_m - (rows[j, NORTH] + drift_m + rows[j, LEAN] * height_m), size)
        de = wrap(east_m - rows[j, EAST], size)
        d2 = dn * dn + de * de
        if d2 < d2_any:
            best_any, d2_any, dn_any, de_any = j, d2, dn, de
        s, _ = envelope(t, rows[j, BIRTH], rows[j, GROWTH], rows[j, MATURE], rows[j, DECAY])
        if s > 0.0 and d2 < d2_best:
            best, d2_best, dn_best, de_best = j, d2, dn, de
    if best < 0:
        return best_any, dn_any, de_any
    return best, dn_best, de_best


@jit
def nearest_rows_batch(fld, nfld, size, drift_m, t, north_m, east_m, height_m, out):
    """:func:`nearest_row` for every glider of a batch: out[i] = (centre north, centre
    east, distance, row index) of glider i's nearest living thermal (the copy nearest to it)."""
    for i in range(fld.shape[0]):
        j, dn, de = nearest_row(fld[i], nfld[i], size, drift_m[i], t[i], north_m[i], east_m[i], height_m[i])
        out[i, 0] = north_m[i] - dn
        out[i, 1] = east_m[i] - de
        out[i, 2] = math.sqrt(dn * dn + de * de)
        out[i, 3] = j


# -- the schedule -----------------------------------------------------------------------------
class ThermalField:
    """The thermals of one episode's field, drawn lazily in time order.

    Args:
        config: the field's layout and life cycle.
        reference_w_star_mps: w* of slot 0's first thermal (the episode's reference).
        seed: seed of the field's own generator (drawn once from the env's).
    """

    def __init__(self, config: FieldConfig, reference_w_star_mps: float, seed: int) -> None:
        self.config = config
        self._rng = np.random.default_rng(seed)
        n = config.count
        #: every thermal instance so far (rows without lean: that is the atmosphere's)
        self._rows = np.zeros((max(4 * n, 8), N_COLS))
        self._slot_of: list[int] = []
        self._living = [-1] * n  # the instance living in each slot now (-1: none yet)
        self._ends = np.zeros(n)
        for k in range(n):
            if k == 0:
                pos = (0.0, 0.0)
                w_star = float(reference_w_star_mps)
                mature = self._draw_mature()
                birth = -config.growth_s
            else:
                pos = self._draw_position(exclude=k)
                w_star = float(self._rng.uniform(*config.w_star_mps))
                mature = self._draw_mature()
                life = config.growth_s + mature + config.decay_s
                birth = -float(self._rng.uniform(0.0, life))
            self._add(k, pos, w_star, birth, mature)

    # -- drawing ---------------------------------------------------------------------------
    def _draw_mature(self) -> float:
        return float(self._rng.uniform(*self.config.mature_s))

    def _draw_position(self, exclude: int) -> tuple[float, float]:
        """A position at least min_spacing_m from every living thermal but slot
        ``exclude``'s (the best of the tries if none is far enough)."""
        cfg = self.config
        others = [i for k, i in enumerate(self._living) if k != exclude and i >= 0]
        placed = self._rows[others, :2]
        best, best_d = (0.0, 0.0), -1.0
        half = 0.5 * cfg.size_m
        for _ in range(_PLACEMENT_TRIES):
            p = self._rng.uniform(-half, half, size=2)
            if placed.shape[0] == 0:
                return float(p[0]), float(p[1])
            d = placed - p
            d -= cfg.size_m * np.floor(d / cfg.size_m + 0.5)
            nearest = float(np.sqrt((d * d).sum(axis=1)).min())
            if nearest >= cfg.min_spacing_m:
                return float(p[0]), float(p[1])
            if nearest > best_d:
                best, best_d = (float(p[0]), float(p[1])), nearest
        return best

    def _add(self, slot: int, pos: tuple[float, float], w_star: float, birth: float, mature: float) -> None:
        i = len(self._slot_of)
        if i >= self._rows.shape[0]:
            self._rows = np.concatenate([self._rows, np.zeros_like(self._rows)])
        cfg = self.config
        self._rows[i] = (pos[0], pos[1], w_star, 0.0, birth, cfg.growth_s, mature, cfg.decay_s)
        self._slot_of.append(slot)
        self._living[slot] = i
        self._ends[slot] = birth + cfg.growth_s + mature + cfg.decay_s

    def ensure(self, until_s: float) -> None:
        """Draw every replacement due by ``until_s``, earliest first."""
        while True:
            slot = int(np.argmin(self._ends))
            t = float(self._ends[slot])
            if t > until_s:
                return
            pos = self._draw_position(exclude=slot)
            w_star = float(self._rng.uniform(*self.config.w_star_mps))
            self._add(slot, pos, w_star, t, self._draw_mature())

    # -- queries ---------------------------------------------------------------------------
    def rows(self, t0_s: float, t1_s: float) -> tuple[np.ndarray, np.ndarray]:
        """(rows, instance ids) of the thermals alive at some time in [t0, t1] (a copy;
        the lean column is 0, for the atmosphere to fill)."""
        self.ensure(t1_s)
        n = len(self._slot_of)
        r = self._rows[:n]
        end = r[:, BIRTH] + r[:, GROWTH] + r[:, MATURE] + r[:, DECAY]
        ids = np.flatnonzero((r[:, BIRTH] < t1_s) & (end > t0_s))
        return r[ids].copy(), ids

    def instances(self) -> np.ndarray:
        """Every thermal instance drawn so far (rows, lean 0), in order of drawing."""
        return self._rows[: len(self._slot_of)].copy()

    def slot_of(self, instance: int) -> int:
        """Which slot an instance lives in."""
        return self._slot_of[instance]
