"""Training checkpoints: written atomically, read with ``torch.load(weights_only=True)`` only.

A checkpoint is a plain dict of tensors, numbers, strings and lists (model/optimizer/scheduler state,
epoch, best score, the run's settings), so it loads with the restricted unpickler and a file from an
untrusted source cannot run code. ``module.`` prefixes left by DistributedDataParallel are removed
on save so that weights load into a bare model.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path
from typing import Any

import torch
from torch import nn

__all__ = ["save_checkpoint", "load_checkpoint", "load_encoder_weights", "bare_state_dict"]


def bare_state_dict(model: nn.Module) -> dict[str, torch.Tensor]:
    """The state dict of ``model`` (unwrapped from DDP if needed), tensors moved to the CPU."""
    inner = model.module if hasattr(model, "module") else model
    return {k: v.detach().cpu() for k, v in inner.state_dict().items()}


def _default_permissions(path: str | Path) -> None:
    """Give a mkstemp file (created 0600) the mode a plain ``open`` would: 0666 minus the umask."""
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(path, 0o666 & ~umask)


def save_checkpoint(payload: dict[str, Any], path: Path) -> None:
    """Write ``payload`` to ``path`` through a temporary file in the same folder and a rename."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=path.name, suffix=".tmp", dir=path.parent)
    os.close(fd)
    try:
        torch.save(payload, tmp)
        _default_permissions(tmp)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def load_checkpoint(path: Path) -> dict[str, Any]:
    """Load a checkpoint dict with the restricted (weights-only) unpickler; clear errors otherwise."""
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"checkpoint not found: {path}")
    try:
        payload = torch.load(path, map_location="cpu", weights_only=True)
    except Exception as error:  # torch raises UnpicklingError, RuntimeError, EOFError, ...
        raise ValueError(f"{path} is not a readable weights-only checkpoint: {error}") from None
    if not isinstance(payload, dict) or "model" not in payload:
        raise ValueError(f"{path} is not a hybridtrav checkpoint (no 'model' entry)")
    return payload


def load_encoder_weights(model: nn.Module, path: Path) -> int:
    """Copy the ``encoder.*`` weights of checkpoint ``path`` into ``model``; return how many loaded.

    The encoder head (``encoder.output_conv``) is skipped when its shape differs (a classification
    pretraining or another class count). Every other encoder tensor must be present and match.
    """
    state = load_checkpoint(path)["model"]
    target = model.state_dict()
    loaded = 0
    for key, value in target.items():
        if not key.startswith("encoder."):
            continue
        source = state.get(key)
        if key.startswith("encoder.output_conv.") and (
            source is None or source.shape != value.shape
        ):
            continue
        if source is None:
            raise KeyError(f"encoder weights {path} lack {key!r}")
        if source.shape != value.shape:
            raise ValueError(
                f"encoder weights {path}: {key} has shape {tuple(source.shape)}, need {tuple(value.shape)}"
            )
        value.copy_(source)
        loaded += 1
    return loaded
