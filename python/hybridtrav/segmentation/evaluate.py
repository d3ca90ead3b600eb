"""Evaluation in the form of the paper's tables: per-class IoU (Table I) and forward time (Table II).

Every test image is decoded, then timed from the loaded image to the finished mask (resize,
network, argmax, upsampling to the label's resolution, raw ids: everything ``Segmenter.segment``
does), and the mask is compared with the ground truth at the label's native resolution (1920x1200
for RELLIS-3D). IoU is per train id; the mean is stated both over the 18 real classes (void, with
dirt merged into it, ignored) and the RELLIS-3D README way, divided by 19 (see ``metrics``).
"""

from __future__ import annotations

import json
import math
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from PIL import Image
from rich.progress import Progress
from rich.table import Table

from hybridtrav.segmentation.dataset import ImageLabelPair
from hybridtrav.segmentation.metrics import TRAIN_CLASS_NAMES, IoUResult, iou_from_confusion
from hybridtrav.segmentation.segmenter import Segmenter
from hybridtrav.semantics.ontology import NUM_TRAIN_CLASSES, raw_to_train

__all__ = ["EvaluationReport", "evaluate_segmenter", "iou_table", "time_table", "reports_to_json"]


@dataclass
class EvaluationReport:
    """Result of one segmenter over one split: confusion matrix, IoUs and per-image times (s)."""

    name: str
    confusion: np.ndarray
    iou: IoUResult
    times: list[float] = field(default_factory=list)
    precision: str = ""
    threads: int = 0
    input_size: tuple[int, int] | None = None

    @property
    def mean_time(self) -> float:
        return float(np.mean(self.times)) if self.times else float("nan")


def evaluate_segmenter(
    segmenter: Segmenter,
    pairs: list[ImageLabelPair],
    name: str,
    progress: bool = True,
    key_by_stem: bool = False,
) -> EvaluationReport:
    """Segment every image of ``pairs``, accumulate the confusion matrix and time each call.

    Two untimed runs on the first image come first (graph specialisation, caches), so the mean is
    that of the steady state a robot sees.
    """
    if not pairs:
        raise ValueError("evaluate_segmenter needs at least one image/label pair")
    if not key_by_stem:
        first = np.array(Image.open(pairs[0].image).convert("RGB"))
        size = Image.open(pairs[0].label).size
        for _ in range(2):
            segmenter.segment(first, size)
    conf = np.zeros((NUM_TRAIN_CLASSES, NUM_TRAIN_CLASSES), dtype=np.int64)
    times: list[float] = []
    with Progress(disable=not progress, transient=True) as bar:
        task = bar.add_task(f"evaluating {name}", total=len(pairs))
        for pair in pairs:
            image = np.array(Image.open(pair.image).convert("RGB"))
            truth = raw_to_train(np.asarray(Image.open(pair.label))).astype(np.int64)
            kwargs = {"key": pair.label.stem} if key_by_stem else {}
            start = time.perf_counter()
            mask = segmenter.segment(image, (truth.shape[1], truth.shape[0]), **kwargs)
            times.append(time.perf_counter() - start)
            pred = raw_to_train(mask).astype(np.int64)
            keep = truth != 0  # void (and dirt) pixels are not scored
            conf += np.bincount(
                truth[keep] * NUM_TRAIN_CLASSES + pred[keep], minlength=NUM_TRAIN_CLASSES**2
            ).reshape(NUM_TRAIN_CLASSES, NUM_TRAIN_CLASSES)
            bar.advance(task)
    return EvaluationReport(
        name=name,
        confusion=conf,
        iou=iou_from_confusion(conf),
        times=times,
        precision=getattr(segmenter, "precision", "-"),
        threads=getattr(segmenter, "num_threads", 0),
        input_size=getattr(segmenter, "input_size", None),
    )


def _pct(value: float) -> str:
    return "n/a" if not math.isfinite(value) else f"{100 * value:.2f}"


def iou_table(reports: list[EvaluationReport]) -> Table:
    """Table I: IoU (%) per class (rows, ontology names) for each model (columns), then the means."""
    table = Table(title="Per-class IoU (%) (Table I form)")
    table.add_column("class")
    for report in reports:
        table.add_column(report.name, justify="right")
    for train_id in range(1, NUM_TRAIN_CLASSES):
        table.add_row(TRAIN_CLASS_NAMES[train_id], *[_pct(r.iou.iou[train_id]) for r in reports])
    table.add_section()
    table.add_row("mIoU over 18 classes (void ignored)", *[_pct(r.iou.miou_18) for r in reports])
    table.add_row("mIoU / 19 (RELLIS-3D README)", *[_pct(r.iou.miou_19) for r in reports])
    table.add_row("classes present (of 18)", *[str(r.iou.defined_classes) for r in reports])
    table.add_row("pixel accuracy", *[_pct(r.iou.pixel_accuracy) for r in reports])
    return table


def time_table(reports: list[EvaluationReport]) -> Table:
    """Table II: mean time from loaded image to mask per model, over the evaluated images."""
    table = Table(title="Forward-pass time, loaded image -> mask (Table II form)")
    for column in (
        "model",
        "network input",
        "precision",
        "threads",
        "images",
        "mean time (s)",
        "median (s)",
    ):
        table.add_column(column, justify="right" if column != "model" else "left")
    for r in reports:
        size = f"{r.input_size[0]}x{r.input_size[1]}" if r.input_size else "-"
        median = f"{np.median(r.times):.4f}" if r.times else "n/a"
        table.add_row(
            r.name,
            size,
            r.precision,
            str(r.threads),
            str(len(r.times)),
            f"{r.mean_time:.4f}",
            median,
        )
    return table


def reports_to_json(reports: list[EvaluationReport], path: Path) -> None:
    """Write the reports (IoUs by class name, both means, times) as JSON, atomically."""
    record = []
    for r in reports:
        record.append(
            {
                "name": r.name,
                "precision": r.precision,
                "threads": r.threads,
                "iou": {
                    TRAIN_CLASS_NAMES[t]: (
                        None if not math.isfinite(r.iou.iou[t]) else float(r.iou.iou[t])
                    )
                    for t in range(1, NUM_TRAIN_CLASSES)
                },
                "miou_18": r.iou.miou_18,
                "miou_19_readme": r.iou.miou_19,
                "pixel_accuracy": r.iou.pixel_accuracy,
                "mean_time_s": r.mean_time,
                "times_s": r.times,
                "confusion": r.confusion.tolist(),
            }
        )
    tmp = Path(path).with_suffix(".tmp")
    tmp.write_text(json.dumps(record, indent=1, allow_nan=True))
    tmp.replace(path)
