"""What a command shows while it works: the library's log lines, and the progress of a run with its ETA.

On a terminal the progress is a rich bar; elsewhere (a pipe, a log file, a CI job) it is plain lines,
one at the first frame, one at the last and one at most every ``PLAIN_INTERVAL`` seconds between,
so a long run on a pipe is never silent. The library's INFO and WARNING messages (the chosen bag
topics, the model being loaded, frames without clouds) go to stderr as one line each.
"""

from __future__ import annotations

import logging
import sys
import time
from contextlib import contextmanager
from typing import Callable, Iterator, Optional

import typer

PLAIN_INTERVAL = 10.0  # seconds between plain progress lines


class _EchoHandler(logging.Handler):
    """One line per record on the current stderr (looked up at each record, as the test runner swaps it)."""

    def emit(self, record: logging.LogRecord) -> None:
        prefix = "" if record.levelno < logging.WARNING else f"[{record.levelname}] "
        typer.echo(prefix + record.getMessage(), err=True)


@contextmanager
def library_messages(level: int = logging.INFO) -> Iterator[None]:
    """Show hybridtrav's log records of ``level`` and above on stderr for the duration of a command."""
    logger = logging.getLogger("hybridtrav")
    handler, previous = _EchoHandler(level), logger.level
    logger.addHandler(handler)
    logger.setLevel(min(level, previous) if previous else level)
    try:
        yield
    finally:
        logger.removeHandler(handler)
        logger.setLevel(previous)


def _duration(seconds: float) -> str:
    seconds = int(round(seconds))
    if seconds < 60:
        return f"{seconds} s"
    if seconds < 3600:
        return f"{seconds // 60} min {seconds % 60:02d} s"
    return f"{seconds // 3600} h {seconds % 3600 // 60:02d} min"


class PlainProgress:
    """Progress as plain lines: ``frame 120/6000 (2.0 %), 8.3 frames/s, ETA 11 min 48 s``."""

    def __init__(self, label: str, interval: float = PLAIN_INTERVAL, clock: Callable[[], float] = time.monotonic):
        self.label, self.interval, self.clock = label, interval, clock
        self.total: Optional[int] = None
        self.started = self.last_line = 0.0

    def start(self, total: Optional[int]) -> None:
        self.total, self.started = total, self.clock()
        typer.echo(f"{self.label}: {total if total is not None else 'an unknown number of'} frames to process",
                   err=True)

    def frame(self, count: int) -> None:
        now = self.clock()
        if not (count == 1 or count == self.total or now - self.last_line >= self.interval):
            return
        self.last_line = now
        rate = count / max(now - self.started, 1e-9)
        if self.total:
            eta = "done" if count >= self.total else f"ETA {_duration((self.total - count) / rate)}"
            typer.echo(f"{self.label}: frame {count}/{self.total} ({100 * count / self.total:.1f} %), "
                       f"{rate:.1f} frames/s, {eta}", err=True)
        else:
            typer.echo(f"{self.label}: frame {count}, {rate:.1f} frames/s", err=True)


@contextmanager
def replay_with_progress(label: str = "hybridtrav"):
    """``pipeline.runner.replay`` with progress on stderr (a bar on a terminal, plain lines elsewhere)."""
    from hybridtrav.pipeline.runner import replay

    if not sys.stderr.isatty():
        plain = PlainProgress(label)

        def run_plain(*args, **kwargs):
            return replay(*args, on_start=plain.start, on_frame=lambda count, _result: plain.frame(count), **kwargs)

        yield run_plain
        return
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn

    progress = Progress(TextColumn(label), BarColumn(), MofNCompleteColumn(), TimeRemainingColumn())
    task = progress.add_task(label, total=None)

    def run(*args, **kwargs):
        return replay(*args, on_start=lambda total: progress.update(task, total=total),
                      on_frame=lambda count, _result: progress.update(task, completed=count), **kwargs)

    with progress:
        yield run
