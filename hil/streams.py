"""Watching the telemetry rates the bridge asked for, and asking again when they drop.

ArduPilot keeps one set of stream rates per link, and any ground station on that link
can change it: MAVProxy, for one, asks for every stream at 4 Hz when it connects and
again every 15 s. Behind a router the bridge shares the link, so its 10 Hz request
can be overridden at any time without a word to it. :class:`StreamWatch` counts the
arrivals of each telemetry message over a window of vehicle time; when one falls below
a fraction of the asked rate it says so, and the bridge re-asserts its request (without
waiting for acks, so the control loop and its failsafe timing never stall). A request
that does not bring the rate back (a radio that cannot carry it) is repeated less and
less often, up to :data:`MAX_RETRY_S` apart.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from thermalsoar.hil.telemetry import TelemetryCache

MAX_RETRY_S = 30.0  # vehicle seconds between re-requests that keep failing
PAUSE_PERIODS = 5.0  # telemetry periods without any message that count as a pause, not a low rate


@dataclass(frozen=True)
class StreamEvent:
    """A change the bridge logs: ``low`` (re-request now) or ``restored``."""

    kind: str
    rates_hz: dict[str, float]
    text: str


class StreamWatch:
    """Per-message arrival rates against the rate asked for.

    Args:
        rate_hz: the rate asked for, Hz of vehicle time.
        names: the messages to watch.
        time_scale: vehicle seconds per wall second (the SITL speed-up).
        window_s: vehicle seconds the rate is measured over.
        min_fraction: a rate below ``min_fraction * rate_hz`` counts as dropped.
        retry_s: vehicle seconds before the first repeat of a request that did not help;
            doubled after each one that did not either.
    """

    def __init__(
        self,
        rate_hz: float,
        names: tuple[str, ...],
        time_scale: float = 1.0,
        window_s: float = 2.0,
        min_fraction: float = 0.7,
        retry_s: float = 2.0,
    ) -> None:
        self.rate_hz = rate_hz
        self.names = names
        self.scale = time_scale
        self.window_s = window_s
        self.min_fraction = min_fraction
        self.retry_s = retry_s
        self.low = False
        self.requests = 0  # re-requests made
        self._hold_until = -math.inf
        self._next_retry = -math.inf
        self._retry = retry_s

    def _wall(self, vehicle_s: float) -> float:
        return vehicle_s / self.scale

    def requested(self, now_s: float) -> None:
        """A request went out at ``now_s`` (bridge clock): measure only after a full window."""
        self._hold_until = now_s + self._wall(self.window_s)

    def rates(self, cache: TelemetryCache, now_s: float) -> dict[str, float]:
        """Arrivals per vehicle second of each message over the last window."""
        window = self._wall(self.window_s)
        return {n: cache.arrivals_within(n, now_s, window) / self.window_s for n in self.names}

    def check(self, cache: TelemetryCache, now_s: float) -> StreamEvent | None:
        """The event to act on now, if any (``low``: re-request and call :meth:`requested`).

        Nothing is judged while no telemetry has arrived for :data:`PAUSE_PERIODS` periods of
        the asked rate: a vehicle that has gone silent (or a link that is down) is the
        failsafes' business, and a re-request would go nowhere."""
        if now_s < self._hold_until:
            return None
        newest = cache.newest_arrival_s()
        if not math.isnan(newest) and now_s - newest > self._wall(PAUSE_PERIODS / self.rate_hz):
            return None
        rates = self.rates(cache, now_s)
        slow = {n: r for n, r in rates.items() if r < self.min_fraction * self.rate_hz}
        if slow:
            if now_s < self._next_retry:
                return None
            if self.low:  # the last request did not help: wait longer next time
                self._retry = min(2.0 * self._retry, MAX_RETRY_S)
            self.low = True
            self.requests += 1
            self._next_retry = now_s + self._wall(self._retry)
            listed = ", ".join(f"{n} {r:.1f}" for n, r in slow.items())
            return StreamEvent(
                "low", rates, f"telemetry below the {self.rate_hz:g} Hz asked for ({listed} Hz): re-requested"
            )
        if self.low:
            self.low = False
            self._retry = self.retry_s
            self._next_retry = -math.inf
            slowest = min(rates.values())
            return StreamEvent("restored", rates, f"telemetry back at {slowest:.1f} Hz or more")
        return None
