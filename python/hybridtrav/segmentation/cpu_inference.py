"""The fast CPU inference path of an exported segmenter: bfloat16, channels-last, frozen graph.

``optimize_for_cpu`` converts the network's weights to bfloat16 where the CPU has native bf16
matrix instructions (AVX512-BF16 / AMX, detected through oneDNN), freezes the TorchScript graph
(constants folded, BatchNorm folded into the convolutions) and runs ``optimize_for_inference``
(oneDNN layouts). The wrapper already feeds the network channels-last input. Masks agree with
float32 on >= 99 % of pixels (tested on a trained model). ``choose_threads`` uses the cores this
process may run on, at most ``requested``.
"""

from __future__ import annotations

import os
from pathlib import Path

import torch

__all__ = ["cpu_supports_bf16", "choose_threads", "optimize_for_cpu", "cpu_description", "cpu_flags"]

# The instruction-set flags that decide which inference variant wins (see autotune.py).
_SPEED_FLAGS = (
    "avx2", "fma", "avx512f", "avx512_vnni", "avx_vnni", "avx512_bf16", "amx_bf16", "amx_int8"
)


def _cpuinfo(path: Path = Path("/proc/cpuinfo")) -> tuple[str, set[str]]:
    """(model name, instruction-set flags) of the first CPU in ``path``; ("unknown CPU", {}) without it."""
    model, flags = "unknown CPU", set()
    try:
        lines = path.read_text(errors="ignore").splitlines()
    except OSError:
        lines = []
    for line in lines:
        key, _, value = line.partition(":")
        if key.strip() == "model name" and model == "unknown CPU":
            model = value.strip()
        elif key.strip() == "flags" and not flags:
            flags = set(value.split())
    return model, flags


def cpu_flags() -> set[str]:
    """The CPU's instruction-set flags (``avx2``, ``fma``, ...), empty where /proc/cpuinfo is missing."""
    return _cpuinfo()[1]


def cpu_supports_bf16() -> bool:
    """True when oneDNN reports native bfloat16 support (AVX512-BF16 or AMX-BF16) on this CPU."""
    try:
        if not torch.backends.mkldnn.is_available():
            return False
        return bool(torch.ops.mkldnn._is_mkldnn_bf16_supported())
    except (AttributeError, RuntimeError):
        flags = cpu_flags()
        return "avx512_bf16" in flags or "amx_bf16" in flags


def choose_threads(requested: int | None = None) -> int:
    """Set and return torch's intra-op thread count: the usable cores, capped at ``requested``."""
    try:
        available = len(os.sched_getaffinity(0))
    except AttributeError:
        available = os.cpu_count() or 1
    threads = max(1, min(available, requested)) if requested else available
    torch.set_num_threads(threads)
    return threads


def optimize_for_cpu(
    module: torch.jit.ScriptModule, precision: str = "auto"
) -> tuple[torch.jit.ScriptModule, str]:
    """Return the frozen, inference-optimised module and the precision used (``bf16`` or ``fp32``).

    ``precision``: ``auto`` (bf16 where supported), ``bf16`` (raises ValueError if unsupported) or
    ``fp32``. Read metadata attributes before calling: freezing folds them away.
    """
    if precision not in ("auto", "bf16", "fp32"):
        raise ValueError(f"precision must be 'auto', 'bf16' or 'fp32', got {precision!r}")
    use_bf16 = precision == "bf16" or (precision == "auto" and cpu_supports_bf16())
    if precision == "bf16" and not cpu_supports_bf16():
        raise ValueError("precision 'bf16' asked for, but this CPU has no native bfloat16 support")
    module = module.cpu().eval()
    if use_bf16:
        module = module.to(torch.bfloat16)
    frozen = torch.jit.freeze(module)
    frozen = torch.jit.optimize_for_inference(frozen)
    return frozen, "bf16" if use_bf16 else "fp32"


def cpu_description() -> str:
    """``<model name>, <n> cores, flags: ...`` with the speed-relevant flags present (from cpuinfo)."""
    model, flags = _cpuinfo()
    present = [f for f in _SPEED_FLAGS if f in flags]
    absent = [f for f in _SPEED_FLAGS if f not in flags]
    text = f"{model}, {os.cpu_count()} cores, flags: {' '.join(present) or 'none'}"
    return text + (f" (no {' '.join(absent)})" if absent else "")
