"""Warnings that repeat (a stream of stale inputs, say) logged the first time, then at most once a period."""

from __future__ import annotations

import logging
import time


class ThrottledWarnings:
    """Warnings by kind: the first one, then at most one every ``period`` seconds, with the count."""

    def __init__(self, log: logging.Logger, period: float = 5.0) -> None:
        self.log, self.period, self._last = log, period, {}

    def warn(self, kind: str, count: int, message: str) -> None:
        now = time.monotonic()
        if now - self._last.get(kind, -float("inf")) >= self.period:
            self._last[kind] = now
            self.log.warning("%s (%s: %d so far)", message, kind, count)
