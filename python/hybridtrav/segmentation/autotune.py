"""Pick the fastest way to run an exported segmenter on this machine: time the candidates at load.

Which variant is fastest depends on the CPU: freezing plus ``optimize_for_inference`` (oneDNN
layouts) and bfloat16 win on CPUs with AVX512-BF16/AMX, but on an AVX2-only CPU the same
optimisation made ERFNet a third slower than the module as loaded. So nothing is assumed: every
candidate that builds here is run on a dummy image of the real input size, at each thread count,
round-robin (one call of each per round, so that a burst of load from other processes hits all
alike), and each is compared with the baseline by the median of its per-round time ratios (a
burst hits both calls of a round; medians taken apart would let it decide); the lowest wins. The
plain module as loaded (fp32) is the baseline and is kept unless another variant beats it by more
than ``noise`` (5 %): a variant that is not clearly faster is not worth its risk.

The candidates themselves and the per-device choice are in :mod:`hybridtrav.segmentation.variants`.

A candidate that fails to build or to run is logged and left out; the plain module is always
there, so tuning never fails because of a variant.
"""

from __future__ import annotations

import logging
import os
import statistics
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np
import torch

__all__ = [
    "Candidate",
    "TuneReport",
    "VariantRejected",
    "thread_counts",
    "autotune",
    "paired_ratio",
]

log = logging.getLogger(__name__)

Runner = Callable[..., torch.Tensor]  # (image uint8 HxWx3, out_h, out_w) -> mask


class VariantRejected(RuntimeError):
    """A candidate built, but must not be used (e.g. int8 masks disagree with fp32)."""


@dataclass(frozen=True)
class Candidate:
    """A named way to build a runnable module; ``build`` may raise (then the candidate is skipped)."""

    name: str
    build: Callable[[], Runner]
    precision: str = "fp32"
    notes: dict[str, str] = field(default_factory=dict)  # filled by ``build`` (e.g. agreement)


@dataclass
class TuneReport:
    """What was timed and what was chosen. ``medians`` maps ``"name@threads"`` to seconds."""

    chosen: str
    threads: int
    precision: str
    medians: dict[str, float] = field(default_factory=dict)
    skipped: dict[str, str] = field(default_factory=dict)
    notes: dict[str, str] = field(default_factory=dict)
    pruned: list[str] = field(default_factory=list)

    def key(self) -> str:
        return f"{self.chosen}@{self.threads}"

    def summary(self) -> str:
        timed = ", ".join(f"{k} {v * 1000:.1f} ms" for k, v in sorted(self.medians.items()))
        skipped = "; ".join(f"{k}: {v}" for k, v in self.skipped.items())
        return f"chose {self.key()} ({self.precision}); timed {timed}" + (
            f"; skipped {skipped}" if skipped else ""
        )


def thread_counts(limit: int | None = None) -> list[int]:
    """1, 2, 4, ... and the usable core count (capped at ``limit``): the counts worth timing."""
    try:
        available = len(os.sched_getaffinity(0))
    except AttributeError:
        available = os.cpu_count() or 1
    top = max(1, min(available, limit)) if limit else available
    counts = {top}
    n = 1
    while n < top:
        counts.add(n)
        n *= 2
    return sorted(counts)


def autotune(
    candidates: Sequence[Candidate],
    image_size: tuple[int, int],
    threads: Sequence[int] = (1,),
    rounds: int = 5,
    warmup: int = 2,
    noise: float = 0.05,
    device: torch.device | str = "cpu",
    timer: Callable[[], float] = time.perf_counter,
    prune: float = 3.0,
) -> tuple[Runner, TuneReport]:
    """Build every candidate, time it at every thread count, return the winner and a report.

    The first candidate is the baseline (``plain`` / ``cuda-fp32``): it must build, and it is
    chosen unless another is faster by more than ``noise``. ``image_size`` is (width, height) of
    the dummy uint8 input. Thread counts at which the baseline is more than ``prune`` times
    slower than at its best are not tried for any variant (on a loaded 2-core machine two
    threads were 10x slower than one), and after the first round, variants that slow are not
    timed again; the baseline's fastest always stays. Leaves torch's thread count at the
    chosen value.
    """
    if not candidates:
        raise ValueError("autotune needs at least one candidate")
    if rounds < 1 or warmup < 0 or noise < 0 or prune <= 1:
        raise ValueError(
            f"bad tuning settings: rounds={rounds}, warmup={warmup}, noise={noise}, prune={prune}"
        )
    device = torch.device(device)
    if device.type != "cpu":
        threads = [torch.get_num_threads()]
    width, height = int(image_size[0]), int(image_size[1])
    dummy = torch.from_numpy(
        np.random.default_rng(0).integers(0, 256, (height, width, 3), dtype=np.uint8)
    ).to(device)
    sync = torch.cuda.synchronize if device.type == "cuda" else (lambda: None)
    clock = _Clock(dummy, timer, sync)
    built, report = _build_all(candidates, clock, list(threads), warmup, prune)
    times: dict[tuple[str, int], list[float]] = {key: [] for key in built}
    baseline = candidates[0].name
    active = list(built)
    for r in range(rounds):
        for key in active:
            times[key].append(clock.time(built[key], key[1]))
        if r == 0:
            active = _prune(times, baseline, prune)
    medians = {key: statistics.median(times[key]) for key in active}
    report.medians = {f"{name}@{n}": t for (name, n), t in medians.items()}
    report.pruned += sorted(f"{name}@{n}" for name, n in set(built) - set(active))
    base_best = min((k for k in medians if k[0] == baseline), key=medians.__getitem__)
    relative = {key: paired_ratio(times[key], times[base_best]) for key in active}
    best = min(relative, key=relative.__getitem__)
    if relative[best] * (1.0 + noise) >= 1.0:
        best = base_best
    report.chosen, report.threads = best
    report.precision = next(c.precision for c in candidates if c.name == best[0])
    torch.set_num_threads(best[1])
    log.info("segmenter inference: %s", report.summary())
    return built[best], report


def paired_ratio(a: Sequence[float], b: Sequence[float]) -> float:
    """Median over rounds of a[r] / b[r]. Both were timed in the same round, so a burst of load
    from other processes that spans a round cancels; medians taken apart do not cancel it (a burst
    that starts mid-round makes whichever variant runs after it look slower). Also the benchmarks'
    paired figures (bench_segmentation, bench_risk)."""
    if len(a) != len(b) or not a:
        raise ValueError(f"paired timings need equal, non-empty lists, got {len(a)} and {len(b)}")
    return float(statistics.median(x / y for x, y in zip(a, b)))


def _prune(
    times: dict[tuple[str, int], list[float]], baseline: str, factor: float
) -> list[tuple[str, int]]:
    """The keys still worth timing after one round: within ``factor`` of the fastest, or the
    baseline's fastest."""
    first = {key: t[0] for key, t in times.items()}
    fastest = min(first.values())
    base_best = min((k for k in first if k[0] == baseline), key=first.__getitem__)
    return [k for k, t in first.items() if t <= factor * fastest or k == base_best]


@dataclass
class _Clock:
    """Times one call of a runner on the dummy image (device work included)."""

    dummy: torch.Tensor
    timer: Callable[[], float]
    sync: Callable[[], None]

    def time(self, runner: Runner, threads: int) -> float:
        torch.set_num_threads(threads)  # outside the timed region
        with torch.inference_mode():
            start = self.timer()
            runner(self.dummy, 0, 0)
            self.sync()
            return self.timer() - start


def _useful_threads(runner: Runner, clock: _Clock, threads: list[int], factor: float) -> list[int]:
    """The thread counts at which the baseline runs within ``factor`` of its fastest (best of 2
    after one untimed call each): on a loaded machine all cores can be many times slower than
    one, and timing every variant there would make loading take minutes."""
    if len(threads) == 1:
        return threads
    best: dict[int, float] = {}
    for n in threads:
        clock.time(runner, n)
        best[n] = min(clock.time(runner, n) for _ in range(2))
    fastest = min(best.values())
    return [n for n in threads if best[n] <= factor * fastest]


def _build_all(
    candidates: Sequence[Candidate],
    clock: _Clock,
    threads: list[int],
    warmup: int,
    prune: float,
) -> tuple[dict[tuple[str, int], Runner], TuneReport]:
    """Build and warm up each candidate; a failure of any but the baseline is logged and skipped.

    The baseline is built first and picks the thread counts worth timing for all."""
    report = TuneReport(chosen=candidates[0].name, threads=threads[0], precision="fp32")
    built: dict[tuple[str, int], Runner] = {}
    for i, candidate in enumerate(candidates):
        try:
            runner = candidate.build()
            # The profiling executor specialises in the first runs; this also proves it runs here.
            for _ in range(max(1, warmup)):
                clock.time(runner, threads[0])
            if i == 0:
                all_threads, threads = threads, _useful_threads(runner, clock, threads, prune)
                report.pruned = [f"{candidate.name}@{n}" for n in all_threads if n not in threads]
            for n in threads[1:]:
                clock.time(runner, n)
        except Exception as error:  # noqa: BLE001 - any failure of a variant means "not this one"
            report.notes.update({f"{candidate.name} {k}": v for k, v in candidate.notes.items()})
            if i == 0:
                raise
            first = next((line for line in str(error).splitlines() if line.strip()), "")
            reason = f"{type(error).__name__}: {first.strip()}"
            report.skipped[candidate.name] = reason
            log.warning(
                "segmenter variant %r left out (%s); using the others", candidate.name, reason
            )
            continue
        report.notes.update({f"{candidate.name} {k}": v for k, v in candidate.notes.items()})
        for n in threads:
            built[(candidate.name, n)] = runner
    return built, report
