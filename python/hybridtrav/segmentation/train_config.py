"""Settings of a training run (the paper's recipe as defaults) and the model factory."""

from __future__ import annotations

from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from torch import nn

__all__ = ["TrainConfig", "build_model", "MODELS", "STAGES"]

MODELS = ("erfnet", "gscnn")
STAGES = ("both", "encoder", "decoder", "pretrain")


@dataclass
class TrainConfig:
    """One run of ``hybridtrav train``; defaults are the paper's recipe (see docs/segmentation.md).

    ``stage``: ``both`` trains the ERFNet encoder (labels at 1/8) and then the full network
    initialised from it; ``encoder`` / ``decoder`` run one of them (``decoder`` takes its encoder
    from ``encoder_weights``, or starts from scratch); ``pretrain`` trains the encoder as an image
    classifier on an image-folder set at ``data_root``. Gated-SCNN has a single stage.
    ``max_batches`` caps batches per epoch (smoke tests and quick demos).
    """

    data_root: Path
    out_dir: Path
    model: str = "erfnet"
    stage: str = "both"
    train_split: str = "train"
    val_split: str = "val"
    width: int = 640
    height: int = 400
    epochs: int = 150
    batch_size: int = 2
    lr: float = 5e-4
    weight_decay: float = 2e-4
    plateau_patience: int = 5
    encoder_weights: Path | None = None
    resume: bool = False
    num_workers: int = 2
    device: str = "auto"
    max_batches: int | None = None
    seed: int = 0
    progress: bool = True
    photometric: bool = False  # photometric jitter on top of the ERFNet augmentation
    init_model: Path | None = None  # an exported model to fine-tune (all weights; decoder stage)
    class_weight_c: float | None = None  # c of w = 1/ln(c + p) for every stage (None: the recipe's)
    precision: str = "auto"  # fp32, bf16 (autocast) or auto: bf16 where native (train_precision.py)

    def __post_init__(self) -> None:
        self.data_root = Path(self.data_root)
        self.out_dir = Path(self.out_dir)
        if self.model not in MODELS:
            raise ValueError(f"model must be one of {MODELS}, got {self.model!r}")
        if self.stage not in STAGES:
            raise ValueError(f"stage must be one of {STAGES}, got {self.stage!r}")
        if self.model == "gscnn" and self.stage not in ("both", "decoder"):
            raise ValueError(
                f"Gated-SCNN trains in a single stage; stage {self.stage!r} is ERFNet-only"
            )
        if self.width % 8 or self.height % 8 or self.width <= 0 or self.height <= 0:
            raise ValueError(
                f"width and height must be positive multiples of 8, got {self.width}x{self.height}"
            )
        for name in ("epochs", "batch_size"):
            if getattr(self, name) < 1:
                raise ValueError(f"{name} must be >= 1, got {getattr(self, name)}")
        from hybridtrav.segmentation.train_precision import PRECISIONS

        if self.precision not in PRECISIONS:
            raise ValueError(f"precision must be one of {PRECISIONS}, got {self.precision!r}")
        if self.class_weight_c is not None and not 1.0 < self.class_weight_c <= 2.0:
            raise ValueError(f"class_weight_c must lie in (1, 2], got {self.class_weight_c}")
        if self.init_model is not None:
            self.init_model = Path(self.init_model)
            if not self.init_model.is_file():
                raise FileNotFoundError(f"init_model not found: {self.init_model}")
            if self.model == "erfnet" and self.stage != "decoder":
                raise ValueError(
                    "init_model fine-tunes the full network: use it with stage 'decoder'"
                )
        if self.encoder_weights is not None:
            self.encoder_weights = Path(self.encoder_weights)
            if not self.encoder_weights.is_file():
                raise FileNotFoundError(f"encoder_weights not found: {self.encoder_weights}")

    def to_record(self) -> dict[str, Any]:
        """The settings as plain values (paths as strings), for checkpoints and logs."""
        return {k: (str(v) if isinstance(v, Path) else v) for k, v in asdict(self).items()}


def build_model(name: str, num_classes: int, encoder_only: bool = False) -> nn.Module:
    """A fresh ``erfnet`` (optionally encoder-only) or ``gscnn`` network."""
    if name == "erfnet":
        from hybridtrav.segmentation.erfnet import ERFNet

        return ERFNet(num_classes, encoder_only=encoder_only)
    if name == "gscnn":
        from hybridtrav.segmentation.gscnn import GSCNN

        return GSCNN(num_classes)
    raise ValueError(f"unknown model {name!r}; choose one of {MODELS}")
