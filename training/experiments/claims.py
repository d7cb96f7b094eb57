"""Measured quantities with their standard errors, and the tests that decide a claim.

A claim is tested on the evaluation episodes of the variants it names. Each variant was
trained with K seeds; a quantity (eta, climb rate, time within 80 m, episode length) is
first averaged over a seed's episodes, then over seeds, and its standard error is the
spread of the seed means (the variation that matters: another training run). With one
seed there is no such spread, so the error is that of the episodes, and two variants are
compared episode by episode: every variant meets the same seeded starts, so paired
differences remove the spread of the starts.

"Significantly greater" is a one-sided test at the 5 % level: across seeds (both variants
with >= 2 seeds) Welch's t-test on the seed means, which does not assume equal spreads;
with one seed a paired t-test over the shared episodes. The table states t, its degrees
of freedom and the p-value beside the difference. Where the errors are combined from
several estimates (pooled claims, trends), "significant" is more than two standard errors.
A claim whose variants were not run (``--variants``) is "not measured" (``held`` None).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

#: quantity name -> (what it is, how it is read from an evaluation episode row)
METRICS: dict[str, tuple[str, Callable[[Mapping[str, Any], float], float]]] = {
    "eta": ("eta", lambda r, T: float(r["eta"])),
    "climb": ("climb rate (m/s)", lambda r, T: float(r["mean_climb_mps"])),
    "in_thermal": ("time within 80 m", lambda r, T: float(r["time_in_thermal_frac"])),
    "length": ("episode length (fraction of the episode)", lambda r, T: float(r["duration_s"]) / T),
}
SIGNIFICANT_SE = 2.0
#: one-sided significance level of the "greater" tests
ALPHA = 0.05


@dataclass(frozen=True)
class Estimate:
    mean: float
    se: float
    seeds: int
    episodes: int

    def __str__(self) -> str:
        se = "n/a" if not math.isfinite(self.se) else f"{self.se:.3f}"
        return f"{self.mean:+.3f} ± {se}"


@dataclass(frozen=True)
class Verdict:
    #: True: held; False: did not hold; None: not measured (a variant is missing)
    held: bool | None
    measured: str


MISSING = Verdict(None, "not measured (variant not run)")


@dataclass(frozen=True)
class TTest:
    """A one-sided t-test of "a > b": the difference, its standard error, t, the degrees of
    freedom and the p-value (NaN where there is no spread to test against)."""

    difference: float
    se: float
    t: float
    df: float
    p: float

    def __str__(self) -> str:
        if not math.isfinite(self.p):
            return f"difference {self.difference:+.3f} (no spread to test)"
        return (
            f"difference {self.difference:+.3f} ± {self.se:.3f}, t = {self.t:.2f} (df {self.df:.1f}), p = {self.p:.3g}"
        )


def _t_sf(t: float, df: float) -> float:
    """P(T > t) for Student's t with ``df`` degrees of freedom."""
    from scipy import stats

    return float(stats.t.sf(t, df))


def welch(a: Sequence[float], b: Sequence[float]) -> TTest:
    """Welch's t-test of mean(a) > mean(b) (unequal variances; Welch-Satterthwaite df)."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    if len(a) < 2 or len(b) < 2:
        raise ValueError("Welch's test needs at least two values on each side")
    va, vb = a.var(ddof=1) / len(a), b.var(ddof=1) / len(b)
    d, se = float(a.mean() - b.mean()), math.sqrt(va + vb)
    if se == 0.0:
        return TTest(d, 0.0, math.nan, math.nan, math.nan)
    df = (va + vb) ** 2 / (va**2 / (len(a) - 1) + vb**2 / (len(b) - 1))
    t = d / se
    return TTest(d, se, t, df, _t_sf(t, df))


def paired(d: Sequence[float]) -> TTest:
    """The paired t-test of mean(d) > 0 over paired differences ``d``."""
    d = np.asarray(d, float)
    if len(d) < 2:
        return TTest(float(d.mean()) if len(d) else math.nan, math.inf, math.nan, math.nan, math.nan)
    se = float(d.std(ddof=1) / math.sqrt(len(d)))
    if se == 0.0:
        return TTest(float(d.mean()), 0.0, math.nan, math.nan, math.nan)
    t = float(d.mean()) / se
    return TTest(float(d.mean()), se, t, float(len(d) - 1), _t_sf(t, len(d) - 1))


def _se(values: np.ndarray) -> float:
    return float(np.std(values, ddof=1) / math.sqrt(len(values))) if len(values) > 1 else math.inf


class Measured:
    """The evaluation episodes of an experiment's jobs, as the claims read them.

    ``jobs``: variant name -> list of job results (:mod:`.job`), one per seed.
    """

    def __init__(self, jobs: Mapping[str, Sequence[Mapping[str, Any]]], labels: Mapping[str, str] | None = None):
        self.jobs = {k: list(v) for k, v in jobs.items() if v}
        self.labels = dict(labels or {})

    def label(self, variant: str) -> str:
        return self.labels.get(variant, variant)

    def has(self, *variants: str) -> bool:
        return all(v in self.jobs for v in variants)

    def present(self, variants: Sequence[str]) -> list[str]:
        """The ``variants`` that were run, in order: for claims over a sweep of which a
        subset (``--variants``) still tests the claim, with the variants named in the text."""
        return [v for v in variants if v in self.jobs]

    def _per_episode(self, job: Mapping[str, Any], metric: str, winds: Iterable[float] | None) -> dict:
        """(wind, index) -> value, for one job's episodes at ``winds`` (all when None)."""
        read = METRICS[metric][1]
        T = float(job.get("episode_s", 200.0))
        keep = None if winds is None else {float(u) for u in winds}
        return {
            (float(r["wind_mps"]), int(r["index"])): read(r, T)
            for r in job["evaluation"]["episodes"]
            if keep is None or float(r["wind_mps"]) in keep
        }

    def value(self, variant: str, metric: str, winds: Iterable[float] | None = None) -> Estimate:
        winds = None if winds is None else list(winds)
        per_seed = [np.array(list(self._per_episode(j, metric, winds).values())) for j in self.jobs[variant]]
        per_seed = [v for v in per_seed if len(v)]
        if not per_seed:
            return Estimate(math.nan, math.inf, 0, 0)
        means = np.array([v.mean() for v in per_seed])
        se = _se(means) if len(means) > 1 else _se(per_seed[0])
        return Estimate(float(means.mean()), se, len(means), int(sum(len(v) for v in per_seed)))

    def seed_means(self, variant: str, metric: str, winds: Iterable[float] | None = None) -> list[float]:
        """The variant's per-seed means of the metric (the values the across-seed test uses)."""
        winds = None if winds is None else list(winds)
        out = []
        for j in self.jobs[variant]:
            v = list(self._per_episode(j, metric, winds).values())
            if v:
                out.append(float(np.mean(v)))
        return out

    def test(self, a: str, b: str, metric: str, winds: Iterable[float] | None = None) -> TTest:
        """The one-sided test of a > b: Welch's over seed means (both >= 2 seeds), else a
        paired t-test over the first seeds' shared episodes."""
        winds = None if winds is None else list(winds)
        ma, mb = self.seed_means(a, metric, winds), self.seed_means(b, metric, winds)
        if len(ma) >= 2 and len(mb) >= 2:
            return welch(ma, mb)
        pa = self._per_episode(self.jobs[a][0], metric, winds)
        pb = self._per_episode(self.jobs[b][0], metric, winds)
        common = sorted(set(pa) & set(pb))
        return paired([pa[k] - pb[k] for k in common])

    def difference(self, a: str, b: str, metric: str, winds: Iterable[float] | None = None) -> Estimate:
        """a - b: over seed means (both with >= 2 seeds), else paired by episode."""
        winds = None if winds is None else list(winds)
        ea, eb = self.value(a, metric, winds), self.value(b, metric, winds)
        if ea.seeds >= 2 and eb.seeds >= 2:
            return Estimate(
                ea.mean - eb.mean, math.hypot(ea.se, eb.se), min(ea.seeds, eb.seeds), min(ea.episodes, eb.episodes)
            )
        pa = self._per_episode(self.jobs[a][0], metric, winds)
        pb = self._per_episode(self.jobs[b][0], metric, winds)
        common = sorted(set(pa) & set(pb))
        if not common:
            return Estimate(math.nan, math.inf, 0, 0)
        d = np.array([pa[k] - pb[k] for k in common])
        return Estimate(float(d.mean()), _se(d), 1, len(d))


# -- tests of claims -------------------------------------------------------------------------------
def _where(winds: Iterable[float] | None) -> str:
    return "" if winds is None else f" at u = {', '.join(f'{u:g}' for u in winds)}"


def greater(m: Measured, a: str, b: str, metric: str = "eta", winds: Sequence[float] | None = None) -> Verdict:
    """a's metric significantly above b's."""
    if not m.has(a, b):
        return MISSING
    test = m.test(a, b, metric, winds)
    name = METRICS[metric][0]
    text = (
        f"{name}{_where(winds)}: {m.label(a)} {m.value(a, metric, winds)}, {m.label(b)} "
        f"{m.value(b, metric, winds)}; {test}"
    )
    held = test.difference > 0 and (test.p < ALPHA if math.isfinite(test.p) else test.se == 0.0)
    return Verdict(bool(held), text)


def not_greater(m: Measured, a: str, b: str, metric: str = "eta", winds: Sequence[float] | None = None) -> Verdict:
    """a's metric not significantly above b's."""
    v = greater(m, a, b, metric, winds)
    return v if v.held is None else Verdict(not v.held, v.measured)


def each(
    m: Measured, variants: Sequence[str], metric: str, op: str, threshold: float, winds: Sequence[float] | None = None
) -> Verdict:
    """Every variant's mean metric ``op`` (one of "<", ">", "<=", ">=") the threshold."""
    if not variants or not m.has(*variants):
        return MISSING
    compare = {"<": np.less, ">": np.greater, "<=": np.less_equal, ">=": np.greater_equal}[op]
    values = {v: m.value(v, metric, winds) for v in variants}
    held = all(bool(compare(e.mean, threshold)) for e in values.values())
    text = f"{METRICS[metric][0]}{_where(winds)} (needed {op} {threshold:g}): " + ", ".join(
        f"{m.label(v)} {e}" for v, e in values.items()
    )
    return Verdict(held, text)


def pooled_greater(
    m: Measured, high: Sequence[str], low: Sequence[str], metric: str = "eta", winds: Sequence[float] | None = None
) -> Verdict:
    """The mean over the ``high`` variants significantly above the mean over ``low``
    (each variant's estimate weighted equally; errors added in quadrature)."""
    if not high or not low or not m.has(*high, *low):
        return MISSING
    eh = [m.value(v, metric, winds) for v in high]
    el = [m.value(v, metric, winds) for v in low]
    mh, ml = np.mean([e.mean for e in eh]), np.mean([e.mean for e in el])
    sh = math.sqrt(sum(e.se**2 for e in eh)) / len(eh)
    sl = math.sqrt(sum(e.se**2 for e in el)) / len(el)
    d, se = float(mh - ml), math.hypot(sh, sl)
    text = (
        f"{METRICS[metric][0]}{_where(winds)}: mean over {', '.join(m.label(v) for v in high)} {mh:+.3f}, "
        f"over {', '.join(m.label(v) for v in low)} {ml:+.3f}; difference {d:+.3f} ± {se:.3f}"
    )
    return Verdict(bool(d > SIGNIFICANT_SE * se), text)


def lowest(
    m: Measured,
    target: str,
    among: Sequence[str],
    metric: str = "climb",
    winds: Sequence[float] | None = None,
    highest: bool = False,
) -> Verdict:
    """``target`` has the lowest (``highest``: the highest) mean metric of ``among``."""
    if not m.has(target, *among):
        return MISSING
    values = {v: m.value(v, metric, winds).mean for v in among}
    pick = max(values, key=values.get) if highest else min(values, key=values.get)
    text = f"{METRICS[metric][0]}{_where(winds)}: " + ", ".join(f"{m.label(v)} {x:+.3f}" for v, x in values.items())
    return Verdict(pick == target, text)


def decreasing(
    m: Measured, variants: Sequence[str], metric: str = "climb", winds: Sequence[float] | None = None
) -> Verdict:
    """The metric falls along ``variants`` (no step up by more than two standard errors)."""
    if not m.has(*variants):
        return MISSING
    values = [m.value(v, metric, winds) for v in variants]
    held = all(b.mean <= a.mean + SIGNIFICANT_SE * math.hypot(a.se, b.se) for a, b in itertools.pairwise(values))
    text = f"{METRICS[metric][0]}{_where(winds)}: " + " -> ".join(f"{e.mean:+.3f}" for e in values)
    return Verdict(held, text)


def both(*verdicts: Verdict) -> Verdict:
    """All of the verdicts (not measured if any is not)."""
    if any(v.held is None for v in verdicts):
        return MISSING
    return Verdict(all(v.held for v in verdicts), "; ".join(v.measured for v in verdicts))
