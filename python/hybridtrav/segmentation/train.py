"""The segmentation trainer: the paper's recipe, ERFNet's two stages, resumable, torchrun-ready.

Each stage trains with Adam (lr 5e-4, weight decay 2e-4), batch 2, and halves the learning rate
when the validation mIoU (over the 18 real classes) has not improved for ``plateau_patience``
epochs (ReduceLROnPlateau, mode max, factor 0.5); the weights with the best validation mIoU are
kept. The loss is cross-entropy with ERFNet class weights 1/ln(c + p) (c = 1.2 for the encoder
stage, 1.10 otherwise) and the void/ignore id excluded; Gated-SCNN uses its dual-task loss. Files
under ``out_dir``: ``train.log``, ``pixel_counts.json``, and per stage ``<stage>/last.pt``
(resumable) and ``<stage>/best.pt`` (weights), all written by rank 0 only.
"""

from __future__ import annotations

import json
import logging
from pathlib import Path

import numpy as np
import torch
from torch.utils.data import DataLoader, DistributedSampler

from hybridtrav.semantics.ontology import IGNORE_TRAIN_ID, NUM_TRAIN_CLASSES
from hybridtrav.segmentation.class_weights import (
    DECODER_C,
    ENCODER_C,
    count_pixels,
    erfnet_class_weights,
)
from hybridtrav.segmentation.dataset import RellisImageDataset, load_split
from hybridtrav.segmentation.distributed import DistContext, setup_distributed, teardown_distributed
from hybridtrav.segmentation.train_config import TrainConfig
from hybridtrav.segmentation.train_loop import StageSpec, run_stage
from hybridtrav.segmentation.train_precision import resolve_precision

__all__ = ["train", "pixel_counts"]

log = logging.getLogger("hybridtrav.segmentation.train")


def _setup_logging(cfg: TrainConfig, ctx: DistContext) -> None:
    """Log to the console and, on rank 0, to ``out_dir/train.log``."""
    log.setLevel(logging.INFO)
    log.propagate = False
    for handler in list(log.handlers):
        log.removeHandler(handler)
        handler.close()
    if not ctx.is_main:
        log.addHandler(logging.NullHandler())
        return
    cfg.out_dir.mkdir(parents=True, exist_ok=True)
    fmt = logging.Formatter("%(asctime)s %(levelname)s %(message)s")
    for handler in (logging.FileHandler(cfg.out_dir / "train.log"), logging.StreamHandler()):
        handler.setFormatter(fmt)
        log.addHandler(handler)


def pixel_counts(dataset: RellisImageDataset, cache: Path | None = None) -> np.ndarray:
    """Per-train-id pixel counts over the (resized, unaugmented) training labels, cached as JSON."""
    if cache is not None and cache.is_file():
        record = json.loads(cache.read_text())
        if record.get("pairs") == len(dataset) and record.get("size") == list(dataset.size):
            return np.asarray(record["counts"], dtype=np.int64)
    counts = count_pixels(dataset.load_train_ids(i) for i in range(len(dataset)))
    if cache is not None:
        tmp = cache.with_suffix(".tmp")
        tmp.write_text(
            json.dumps(
                {"pairs": len(dataset), "size": list(dataset.size), "counts": counts.tolist()}
            )
        )
        tmp.replace(cache)
    return counts


def _loaders(
    cfg: TrainConfig, ctx: DistContext
) -> tuple[DataLoader, DataLoader, RellisImageDataset]:
    size = (cfg.width, cfg.height)
    train_set = RellisImageDataset(
        load_split(cfg.data_root, cfg.train_split),
        size,
        augment=True,
        seed=cfg.seed,
        photometric=cfg.photometric,
    )
    val_set = RellisImageDataset(load_split(cfg.data_root, cfg.val_split), size, augment=False)
    # DistributedSampler also in one process: a seeded shuffle that set_epoch makes repeatable.
    train_sampler = DistributedSampler(
        train_set, ctx.world_size, ctx.rank, shuffle=True, seed=cfg.seed
    )
    val_sampler = DistributedSampler(val_set, ctx.world_size, ctx.rank, shuffle=False)
    common = dict(
        num_workers=cfg.num_workers,
        pin_memory=ctx.device.type == "cuda",
        persistent_workers=cfg.num_workers > 0,
    )
    # Drop a last short batch (BatchNorm on one image is poor) unless it is the only one.
    per_rank = len(train_sampler)
    train_loader = DataLoader(
        train_set,
        cfg.batch_size,
        sampler=train_sampler,
        drop_last=per_rank > cfg.batch_size,
        **common,
    )
    val_loader = DataLoader(val_set, cfg.batch_size, sampler=val_sampler, **common)
    return train_loader, val_loader, train_set


def _class_weights(cfg: TrainConfig, ctx: DistContext, train_set: RellisImageDataset) -> np.ndarray:
    """Pixel counts computed on rank 0 and broadcast, so all ranks use identical weights."""
    counts = torch.zeros(NUM_TRAIN_CLASSES, dtype=torch.float64)
    if ctx.is_main:
        counts = torch.as_tensor(
            pixel_counts(train_set, cfg.out_dir / "pixel_counts.json"), dtype=torch.float64
        )
    if ctx.distributed:
        import torch.distributed as dist

        counts = counts.to(ctx.device)
        dist.broadcast(counts, src=0)
    return counts.cpu().numpy()


def train(cfg: TrainConfig) -> dict[str, Path]:
    """Run the configured stages; return each stage's best-weights file (``{"decoder": ...}``)."""
    ctx = setup_distributed(cfg.device)
    _setup_logging(cfg, ctx)
    torch.manual_seed(cfg.seed)
    try:
        # Before the data scan: an impossible precision fails at once.
        precision = resolve_precision(cfg.precision, ctx.device)
        if cfg.stage == "pretrain":
            from hybridtrav.segmentation.pretrain import pretrain_encoder

            if cfg.precision == "bf16":
                raise ValueError("--stage pretrain runs in fp32; precision 'bf16' is for the segmentation stages")

            return {"pretrain": pretrain_encoder(cfg, ctx, log)}
        train_loader, val_loader, train_set = _loaders(cfg, ctx)
        counts = _class_weights(cfg, ctx, train_set)
        log.info(
            "run %s on %s (world size %d): %s",
            cfg.model,
            ctx.device,
            ctx.world_size,
            cfg.to_record(),
        )
        log.info("training pixels per train id: %s", counts.astype(np.int64).tolist())
        stages: list[StageSpec] = []
        if cfg.model == "gscnn":
            stages.append(StageSpec("gscnn", encoder_only=False, c=DECODER_C, init_encoder=None))
        else:
            if cfg.stage in ("both", "encoder"):
                stages.append(
                    StageSpec(
                        "encoder", encoder_only=True, c=ENCODER_C, init_encoder=cfg.encoder_weights
                    )
                )
            if cfg.stage in ("both", "decoder"):
                init = (
                    cfg.out_dir / "encoder" / "best.pt"
                    if cfg.stage == "both"
                    else cfg.encoder_weights
                )
                stages.append(
                    StageSpec("decoder", encoder_only=False, c=DECODER_C, init_encoder=init)
                )
        results: dict[str, Path] = {}
        for spec in stages:
            c = cfg.class_weight_c if cfg.class_weight_c is not None else spec.c
            weights = torch.as_tensor(erfnet_class_weights(counts, c, IGNORE_TRAIN_ID))
            log.info(
                "stage %s: class weights (c=%.2f) %s",
                spec.name,
                c,
                [round(float(w), 3) for w in weights],
            )
            results[spec.name] = run_stage(
                cfg, ctx, spec, weights, train_loader, val_loader, log, precision=precision
            )
        return results
    finally:
        teardown_distributed(ctx)
