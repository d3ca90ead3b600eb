"""Optional stage zero: pretrain the ERFNet encoder as an image classifier (``--stage pretrain``).

As in ERFNet's ImageNet pretraining, the encoder is followed by a 2x2 max-pool, a global average
pool and a linear layer, trained with SGD (lr 0.1, momentum 0.9, weight decay 1e-4; the learning
rate is held for 15 epochs and then multiplied by 0.95 per epoch, and weight decay drops to 0).
The run's --lr/--weight-decay (segmentation settings) are not used here. ``data_root`` is an image
folder; if it holds ``train/`` and ``val/`` sub-folders (the ImageNet layout) the weights with the
best validation top-1 accuracy are kept, otherwise those of the last epoch. The result,
``<out_dir>/pretrain/best.pt``, holds ``encoder.*`` tensors for ``--encoder-weights``.
"""

from __future__ import annotations

import logging
from pathlib import Path

import torch
from torch import nn
from torch.nn import functional as F
from torch.utils.data import DataLoader, DistributedSampler

from hybridtrav.segmentation.checkpoint import bare_state_dict, save_checkpoint
from hybridtrav.segmentation.distributed import DistContext, all_reduce_sum
from hybridtrav.segmentation.erfnet import ERFNetEncoder
from hybridtrav.segmentation.imagefolder import ImageFolderDataset
from hybridtrav.segmentation.train_config import TrainConfig
from hybridtrav.semantics.ontology import NUM_TRAIN_CLASSES

__all__ = ["EncoderClassifier", "pretrain_encoder"]

CROP = 224


class EncoderClassifier(nn.Module):
    """ERFNet encoder + max-pool 2 + global average pool + linear classifier."""

    def __init__(self, num_classes: int) -> None:
        super().__init__()
        self.encoder = ERFNetEncoder(NUM_TRAIN_CLASSES)
        self.encoder.output_conv.requires_grad_(False)  # the segmentation head is not trained here
        self.classifier = nn.Linear(128, num_classes)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        features = F.max_pool2d(self.encoder(x), 2)
        return self.classifier(features.mean(dim=(2, 3)))


def pretrain_encoder(cfg: TrainConfig, ctx: DistContext, log: logging.Logger) -> Path:
    """Train the classifier; return the path of the saved encoder weights."""
    split = (cfg.data_root / "train").is_dir() and (cfg.data_root / "val").is_dir()
    train_set = ImageFolderDataset(
        cfg.data_root / "train" if split else cfg.data_root, CROP, augment=True, seed=cfg.seed
    )
    val_set = ImageFolderDataset(cfg.data_root / "val", CROP) if split else None
    sampler = DistributedSampler(train_set, ctx.world_size, ctx.rank, shuffle=True, seed=cfg.seed)
    loader = DataLoader(
        train_set,
        cfg.batch_size,
        sampler=sampler,
        num_workers=cfg.num_workers,
        drop_last=len(train_set) > cfg.batch_size,
    )
    model = EncoderClassifier(len(train_set.classes)).to(ctx.device)
    if ctx.distributed:
        model = nn.parallel.DistributedDataParallel(
            model, device_ids=[ctx.device.index] if ctx.device.type == "cuda" else None
        )
    params = [p for p in model.parameters() if p.requires_grad]
    optimizer = torch.optim.SGD(params, lr=0.1, momentum=0.9, weight_decay=1e-4)
    best_path, best = cfg.out_dir / "pretrain" / "best.pt", -1.0
    log.info(
        "pretraining the encoder on %d images of %d classes", len(train_set), len(train_set.classes)
    )
    for epoch in range(cfg.epochs):
        if epoch >= 15:
            for group in optimizer.param_groups:
                group["lr"], group["weight_decay"] = 0.1 * 0.95 ** (epoch - 15), 0.0
        model.train()
        sampler.set_epoch(epoch)
        train_set.set_epoch(epoch)
        total = 0.0
        for batch, (images, labels) in enumerate(loader):
            if cfg.max_batches is not None and batch >= cfg.max_batches:
                break
            loss = F.cross_entropy(model(images.to(ctx.device)), labels.to(ctx.device))
            optimizer.zero_grad(set_to_none=True)
            loss.backward()
            optimizer.step()
            total += float(loss.detach())
        accuracy = -1.0
        if val_set is not None:
            model.eval()
            hits = torch.zeros(2, dtype=torch.float64, device=ctx.device)
            with torch.no_grad():
                for images, labels in DataLoader(val_set, cfg.batch_size):
                    hits += torch.tensor(
                        [
                            (model(images.to(ctx.device)).argmax(1).cpu() == labels).sum().item(),
                            len(labels),
                        ],
                        dtype=torch.float64,
                        device=ctx.device,
                    )
            accuracy = float(hits[0] / hits[1])  # every rank scores the whole val set: no reduce
        log.info(
            "pretrain epoch %d/%d: loss %.4f, val top-1 %.4f",
            epoch + 1,
            cfg.epochs,
            total / max(1, len(loader)),
            accuracy,
        )
        if ctx.is_main and (accuracy >= best or val_set is None):
            best = accuracy
            state = {k: v for k, v in bare_state_dict(model).items() if k.startswith("encoder.")}
            save_checkpoint(
                {
                    "model": state,
                    "epoch": epoch,
                    "top1": accuracy,
                    "model_name": "erfnet-encoder",
                    "classes": train_set.classes,
                },
                best_path,
            )
    all_reduce_sum(torch.zeros(1, device=ctx.device), ctx)  # a last collective: rank 0 has written
    return best_path
