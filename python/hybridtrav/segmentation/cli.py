"""The ``hybridtrav train``, ``evaluate`` and ``export-model`` commands (registered in hybridtrav.cli.app)."""

from __future__ import annotations

from pathlib import Path
from typing import List, Optional

import typer

__all__ = ["train_command", "evaluate_command", "export_model_command"]


def train_command(
    data_root: Path = typer.Argument(
        ...,
        help="RELLIS-3D root (with train.lst/val.lst) or a RELLIS-layout folder; an image folder for --stage pretrain.",
    ),
    out_dir: Path = typer.Option(
        Path("runs/erfnet"), "--out", help="Output folder (log, checkpoints)."
    ),
    model: str = typer.Option("erfnet", help="erfnet or gscnn."),
    stage: str = typer.Option("both", help="both, encoder, decoder or pretrain (ERFNet)."),
    train_split: str = typer.Option(
        "train", help="Split name (<root>/<name>.lst), a .lst path, or 'all' (scan)."
    ),
    val_split: str = typer.Option("val", help="Validation split, as --train-split."),
    width: int = typer.Option(640, help="Network input width (multiple of 8)."),
    height: int = typer.Option(400, help="Network input height (multiple of 8)."),
    epochs: int = typer.Option(150, help="Epochs per stage."),
    batch_size: int = typer.Option(2, help="Batch size per process."),
    lr: float = typer.Option(5e-4, help="Adam learning rate."),
    weight_decay: float = typer.Option(2e-4, help="Adam weight decay."),
    patience: int = typer.Option(5, help="Epochs without mIoU gain before the lr is halved."),
    encoder_weights: Optional[Path] = typer.Option(
        None, help="Encoder checkpoint to start from (stage one or pretrain)."
    ),
    resume: bool = typer.Option(False, help="Resume each stage from its last.pt."),
    workers: int = typer.Option(2, help="DataLoader worker processes."),
    device: str = typer.Option(
        "auto", help="auto, cpu, cuda or cuda:N (torchrun sets the GPU per process)."
    ),
    max_batches: Optional[int] = typer.Option(None, help="Cap batches per epoch (quick runs)."),
    seed: int = typer.Option(0, help="Random seed."),
    progress: bool = typer.Option(True, help="Show progress bars."),
    photometric: bool = typer.Option(
        False, help="Add photometric jitter (brightness, contrast, colour, gamma, noise, blur)."
    ),
    init_model: Optional[Path] = typer.Option(
        None, help="Exported model to fine-tune, e.g. the shipped one (ERFNet: --stage decoder)."
    ),
    class_weight_c: Optional[float] = typer.Option(
        None,
        help="c of the class weights 1/ln(c + share) for every stage (default: ERFNet's 1.2 "
        "encoder / 1.10 decoder; ENet's 1.02 weighs rare classes up to ~50x).",
    ),
    precision: str = typer.Option(
        "auto", help="fp32, bf16 (autocast; needs native bf16) or auto (bf16 where the device has it)."
    ),
) -> None:
    """Train ERFNet (two stages) or Gated-SCNN with the paper's recipe; torchrun runs it on several GPUs."""
    from hybridtrav.segmentation.train import train
    from hybridtrav.segmentation.train_config import TrainConfig

    try:
        cfg = TrainConfig(
            data_root=data_root,
            out_dir=out_dir,
            model=model,
            stage=stage,
            train_split=train_split,
            val_split=val_split,
            width=width,
            height=height,
            epochs=epochs,
            batch_size=batch_size,
            lr=lr,
            weight_decay=weight_decay,
            plateau_patience=patience,
            encoder_weights=encoder_weights,
            resume=resume,
            num_workers=workers,
            device=device,
            max_batches=max_batches,
            seed=seed,
            progress=progress,
            photometric=photometric,
            init_model=init_model,
            class_weight_c=class_weight_c,
            precision=precision,
        )
        results = train(cfg)
    except (ValueError, FileNotFoundError, KeyError) as error:
        typer.echo(f"[ERROR] {error}", err=True)
        raise typer.Exit(code=2)
    for name, path in results.items():
        typer.echo(f"{name}: best weights {path}")


def evaluate_command(
    models: List[str] = typer.Argument(
        ..., help="Exported model files (.pt from export-model), or 'oracle'."
    ),
    data_root: Path = typer.Option(
        ..., "--data-root", help="RELLIS-3D root or RELLIS-layout folder."
    ),
    split: str = typer.Option("test", help="Split name, .lst path or 'all'."),
    precision: str = typer.Option("auto", help="CPU precision: auto, bf16 or fp32."),
    device: str = typer.Option("cpu", help="cpu or cuda[:N]."),
    threads: Optional[int] = typer.Option(
        None, help="Torch CPU threads (default: all usable cores)."
    ),
    limit: Optional[int] = typer.Option(None, help="Evaluate only the first N images."),
    output: Optional[Path] = typer.Option(None, "--json", help="Also write the results as JSON."),
) -> None:
    """Per-class IoU (Table I form, mIoU over 18 and over 19) and forward time (Table II form)."""
    from rich.console import Console

    from hybridtrav.segmentation.dataset import load_split
    from hybridtrav.segmentation.evaluate import (
        evaluate_segmenter,
        iou_table,
        reports_to_json,
        time_table,
    )
    from hybridtrav.segmentation.segmenter import OracleSegmenter, TorchScriptSegmenter

    try:
        pairs = load_split(data_root, split)[: limit or None]
        reports = []
        for name in models:
            if name == "oracle":
                segmenter, oracle = OracleSegmenter([p.label for p in pairs]), True
            else:
                segmenter, oracle = TorchScriptSegmenter(name, device, precision, threads), False
            label = "oracle" if oracle else f"{segmenter.model_name} ({Path(name).name})"
            reports.append(evaluate_segmenter(segmenter, pairs, label, key_by_stem=oracle))
    except (ValueError, FileNotFoundError, KeyError, TypeError) as error:
        typer.echo(f"[ERROR] {error}", err=True)
        raise typer.Exit(code=2)
    console = Console()
    console.print(iou_table(reports))
    console.print(time_table(reports))
    if output is not None:
        reports_to_json(reports, output)


def export_model_command(
    checkpoint: Path = typer.Argument(
        ..., help="Training checkpoint (e.g. runs/erfnet/decoder/best.pt)."
    ),
    output: Path = typer.Argument(..., help="TorchScript file to write."),
    width: Optional[int] = typer.Option(None, help="Network input width (default: as trained)."),
    height: Optional[int] = typer.Option(None, help="Network input height (default: as trained)."),
) -> None:
    """Write one self-contained TorchScript file: network + preprocessing + class metadata."""
    from hybridtrav.segmentation.export import export_model

    try:
        path = export_model(checkpoint, output, width, height)
    except (ValueError, FileNotFoundError, KeyError) as error:
        typer.echo(f"[ERROR] {error}", err=True)
        raise typer.Exit(code=2)
    typer.echo(f"wrote {path}")
