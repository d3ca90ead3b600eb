"""One training stage: the epoch loop, validation mIoU, LR plateau halving, checkpoints.

``run_stage`` resumes from ``<out_dir>/<stage>/last.pt`` when ``cfg.resume`` is set (model,
optimizer, scheduler, epoch and best score), keeps ``best.pt`` by validation mIoU over the 18 real
classes, and writes only on rank 0. Losses: class-weighted cross-entropy (ignore id 0) for ERFNet,
the dual-task loss for Gated-SCNN; in the encoder stage the labels are downscaled to 1/8.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass
from pathlib import Path

import torch
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn
from torch import nn
from torch.nn import functional as F
from torch.utils.data import DataLoader

from hybridtrav.semantics.ontology import IGNORE_TRAIN_ID, NUM_TRAIN_CLASSES
from hybridtrav.segmentation.checkpoint import (
    bare_state_dict,
    load_checkpoint,
    load_encoder_weights,
    save_checkpoint,
)
from hybridtrav.segmentation.distributed import DistContext, all_reduce_sum
from hybridtrav.segmentation.export import load_exported_weights
from hybridtrav.segmentation.gscnn_loss import DualTaskLoss
from hybridtrav.segmentation.metrics import confusion_matrix, iou_from_confusion
from hybridtrav.segmentation.train_config import TrainConfig, build_model
from hybridtrav.segmentation.train_precision import forward_context, to_input_layout
from hybridtrav.segmentation.transforms import downscale_label

__all__ = ["StageSpec", "run_stage", "validate"]


@dataclass(frozen=True)
class StageSpec:
    """A stage: its name (output sub-folder), encoder-only flag, class-weight constant, init weights."""

    name: str
    encoder_only: bool
    c: float
    init_encoder: Path | None


def _progress(enabled: bool) -> Progress:
    return Progress(
        TextColumn("{task.description}"),
        BarColumn(),
        MofNCompleteColumn(),
        TextColumn("{task.fields[info]}"),
        TimeRemainingColumn(),
        disable=not enabled,
        transient=True,
    )


def _logits(output: torch.Tensor | tuple[torch.Tensor, torch.Tensor]) -> torch.Tensor:
    return output[0] if isinstance(output, tuple) else output


def _float(output: torch.Tensor | tuple[torch.Tensor, ...]) -> torch.Tensor | tuple[torch.Tensor, ...]:
    """The network's output in float32 (the loss is computed in fp32 whatever the forward ran in)."""
    return tuple(o.float() for o in output) if isinstance(output, tuple) else output.float()


@torch.no_grad()
def validate(
    model: nn.Module, loader: DataLoader, ctx: DistContext, encoder_only: bool
) -> torch.Tensor:
    """Confusion matrix (summed over processes) of ``model`` on ``loader``."""
    model.eval()
    conf = torch.zeros(NUM_TRAIN_CLASSES, NUM_TRAIN_CLASSES, dtype=torch.int64, device=ctx.device)
    for images, labels in loader:
        images, labels = images.to(ctx.device), labels.to(ctx.device)
        if encoder_only:
            labels = downscale_label(labels)
        prediction = _logits(model(images)).argmax(dim=1)
        conf += confusion_matrix(labels, prediction).to(ctx.device)
    return all_reduce_sum(conf, ctx).cpu()


def _prepare_model(
    cfg: TrainConfig, ctx: DistContext, spec: StageSpec, log: logging.Logger
) -> nn.Module:
    model = build_model(cfg.model, NUM_TRAIN_CLASSES, encoder_only=spec.encoder_only)
    if spec.init_encoder is not None:
        count = load_encoder_weights(model, spec.init_encoder)
        log.info("stage %s: %d encoder tensors loaded from %s", spec.name, count, spec.init_encoder)
    if cfg.init_model is not None and not spec.encoder_only:
        count = load_exported_weights(model, cfg.init_model, cfg.model)
        log.info("stage %s: %d tensors loaded from %s", spec.name, count, cfg.init_model)
    if cfg.model == "erfnet":
        # Parameters a stage never uses get no gradient: freeze them so DDP and Adam skip them.
        unused = model.decoder if spec.encoder_only else model.encoder.output_conv
        for p in unused.parameters():
            p.requires_grad_(False)
    model.to(ctx.device)
    if ctx.distributed:
        if ctx.device.type == "cuda":
            model = nn.SyncBatchNorm.convert_sync_batchnorm(model)
        model = nn.parallel.DistributedDataParallel(
            model, device_ids=[ctx.device.index] if ctx.device.type == "cuda" else None
        )
    return model


def run_stage(
    cfg: TrainConfig,
    ctx: DistContext,
    spec: StageSpec,
    class_weights: torch.Tensor,
    train_loader: DataLoader,
    val_loader: DataLoader,
    log: logging.Logger,
    precision: str,
) -> Path:
    """Train one stage for ``cfg.epochs`` epochs; return the path of its best weights.

    ``precision``: ``fp32`` or ``bf16``, ``cfg.precision`` as ``train_precision.resolve_precision``
    resolved it for the device (``train`` does, once, before reading any data)."""
    stage_dir = cfg.out_dir / spec.name
    last_path, best_path = stage_dir / "last.pt", stage_dir / "best.pt"
    model = _prepare_model(cfg, ctx, spec, log)
    params = [p for p in model.parameters() if p.requires_grad]
    optimizer = torch.optim.Adam(
        params, lr=cfg.lr, betas=(0.9, 0.999), eps=1e-8, weight_decay=cfg.weight_decay
    )
    scheduler = torch.optim.lr_scheduler.ReduceLROnPlateau(
        optimizer, mode="max", factor=0.5, patience=cfg.plateau_patience
    )
    weights = class_weights.to(ctx.device, torch.float32)
    dual_loss = DualTaskLoss(weights).to(ctx.device) if cfg.model == "gscnn" else None
    log.info("stage %s: training precision %s (asked: %s)", spec.name, precision, cfg.precision)
    start_epoch, best = 0, -math.inf
    if cfg.resume and last_path.is_file():
        state = load_checkpoint(last_path)
        (model.module if ctx.distributed else model).load_state_dict(state["model"])
        optimizer.load_state_dict(state["optimizer"])
        scheduler.load_state_dict(state["scheduler"])
        start_epoch, best = int(state["epoch"]) + 1, float(state["best_miou"])
        log.info(
            "stage %s: resumed from %s at epoch %d (best mIoU %.4f)",
            spec.name,
            last_path,
            start_epoch,
            best,
        )
    sampler = train_loader.sampler
    for epoch in range(start_epoch, cfg.epochs):
        model.train()
        sampler.set_epoch(epoch)
        train_loader.dataset.set_epoch(epoch)
        total, batches = 0.0, 0
        n_batches = (
            len(train_loader)
            if cfg.max_batches is None
            else min(cfg.max_batches, len(train_loader))
        )
        with _progress(cfg.progress and ctx.is_main) as bar:
            task = bar.add_task(f"{spec.name} {epoch + 1}/{cfg.epochs}", total=n_batches, info="")
            for images, labels in train_loader:
                if batches >= n_batches:
                    break
                images, labels = (
                    images.to(ctx.device, non_blocking=True),
                    labels.to(ctx.device, non_blocking=True),
                )
                if spec.encoder_only:
                    labels = downscale_label(labels)
                with forward_context(precision, ctx.device):
                    output = model(to_input_layout(images, precision))
                if precision != "fp32":
                    output = _float(output)
                if dual_loss is not None:
                    loss, _ = dual_loss(output[0], output[1], labels)
                else:
                    loss = F.cross_entropy(
                        output, labels, weight=weights, ignore_index=IGNORE_TRAIN_ID
                    )
                if not torch.isfinite(loss):  # a batch whose pixels are all void: nothing to learn
                    batches += 1
                    continue
                optimizer.zero_grad(set_to_none=True)
                loss.backward()
                optimizer.step()
                total += float(loss.detach())
                batches += 1
                bar.update(task, advance=1, info=f"loss {total / batches:.4f}")
        result = iou_from_confusion(validate(model, val_loader, ctx, spec.encoder_only))
        score = result.miou_18 if math.isfinite(result.miou_18) else 0.0
        scheduler.step(score)
        improved = score > best
        best = max(best, score)
        log.info(
            "stage %s epoch %d/%d: train loss %.4f, val mIoU(18) %.4f, mIoU(19) %.4f, acc %.4f, lr %.2e%s",
            spec.name,
            epoch + 1,
            cfg.epochs,
            total / max(batches, 1),
            score,
            result.miou_19,
            result.pixel_accuracy,
            optimizer.param_groups[0]["lr"],
            " (best)" if improved else "",
        )
        if ctx.is_main:
            weights_only = bare_state_dict(model)
            meta = {
                "model_name": cfg.model,
                "num_classes": NUM_TRAIN_CLASSES,
                "encoder_only": spec.encoder_only,
                "width": cfg.width,
                "height": cfg.height,
                "stage": spec.name,
                "precision": precision,  # what the stage ran in ("auto" resolved)
            }
            if improved:
                save_checkpoint(
                    {"model": weights_only, "epoch": epoch, "miou": score, **meta}, best_path
                )
            save_checkpoint(
                {
                    "model": weights_only,
                    "optimizer": optimizer.state_dict(),
                    "scheduler": scheduler.state_dict(),
                    "epoch": epoch,
                    "best_miou": best,
                    "config": cfg.to_record(),
                    **meta,
                },
                last_path,
            )
    if ctx.distributed:
        torch.distributed.barrier()
    return best_path
