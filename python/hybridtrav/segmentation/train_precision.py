"""Mixed precision for training: bfloat16 autocast where the device computes it natively.

``precision`` of a run (``TrainConfig.precision``, ``train --precision``):

- ``fp32``: everything in float32 (the recipe as it ran on every CPU before; bit-for-bit the old loop);
- ``bf16``: the forward pass under ``torch.autocast(dtype=bfloat16)`` with channels-last input; the
  weights, the optimiser state, the loss and the validation stay float32 (autocast casts per operator),
  so checkpoints and exported models are the same kind of file; ``best.pt`` records the precision the
  stage ran in. Refused where the device has no native bf16 (a CPU without AVX512-BF16/AMX, a GPU
  before Ampere, any other accelerator): emulated bf16 is slower than fp32;
- ``auto``: ``bf16`` where the device has it natively, else ``fp32``.

The encoder pretraining stage (``--stage pretrain``, an image classifier) always runs in fp32; it
refuses an explicit ``bf16``.

Why: on the session-6 Xeon (AMX-BF16, 2 threads) one ERFNet training step (batch 4, 320 x 200) took
0.29-0.31 s in bf16 with channels-last input against 0.57-0.62 s in fp32, interleaved in one process
(bf16 with NCHW input: 0.41 s). Validation stays fp32 so that validation mIoU, which picks the best
epoch, means the same on every machine.
"""

from __future__ import annotations

import contextlib

import torch

__all__ = ["PRECISIONS", "resolve_precision", "forward_context", "to_input_layout"]

PRECISIONS = ("auto", "fp32", "bf16")


def _native_bf16(device: torch.device) -> bool:
    if device.type == "cuda":  # emulated bf16 (pre-Ampere GPUs) does not count
        return bool(torch.cuda.is_available() and torch.cuda.is_bf16_supported(including_emulation=False))
    if device.type != "cpu":
        return False  # other accelerators: not measured, so fp32
    from hybridtrav.segmentation.cpu_inference import cpu_supports_bf16

    return cpu_supports_bf16()


def resolve_precision(requested: str, device: torch.device) -> str:
    """``fp32`` or ``bf16`` for ``requested`` (one of ``PRECISIONS``) on ``device``.

    Raises ValueError for an unknown name or for ``bf16`` on a device without native bf16."""
    if requested not in PRECISIONS:
        raise ValueError(f"precision must be one of {PRECISIONS}, got {requested!r}")
    if requested == "fp32":
        return "fp32"
    native = _native_bf16(device)
    if requested == "bf16" and not native:
        raise ValueError(
            f"precision 'bf16' needs native bfloat16 on {device.type} (AVX512-BF16 or AMX on a CPU, "
            "a bf16-capable GPU); this one has none: use 'fp32' or 'auto'"
        )
    return "bf16" if native else "fp32"  # bf16 (native) or auto


def forward_context(precision: str, device: torch.device) -> contextlib.AbstractContextManager:
    """The context the forward pass runs in: bf16 autocast, or nothing for fp32."""
    if precision == "bf16":
        return torch.autocast(device.type, dtype=torch.bfloat16)
    return contextlib.nullcontext()


def to_input_layout(images: torch.Tensor, precision: str) -> torch.Tensor:
    """Channels-last input for bf16 (the layout oneDNN's bf16 convolutions are fastest in), as is for fp32."""
    if precision == "bf16" and images.dim() == 4:
        return images.contiguous(memory_format=torch.channels_last)
    return images
